"""wormsym.display.motion: the motion as arrays (its files: tests/app/test_outputs.py), and the
crossing and drift warnings of ``simulate --model``."""

import json
from fractions import Fraction

import numpy as np
import pytest

from wormsym.app.cli import main
from wormsym.display import motion
from wormsym.model import crawler
from wormsym.simulate import crawler as runner

#: two blocks pulled together first: d_0 goes from 1 to -1.8 and back (periodic, crossing)
CROSSING = """
name = "crossing"
period = 20
[[block]]
mass = 1
f_fw = "1/10"
f_bw = 1
[[block]]
mass = 1
f_fw = "1/10"
f_bw = 1
[[actuator]]
segments = [[1, "-4/5"], [9, 0], [1, "4/5"], [9, 0]]
"""


def _cli(args, capsys):
    rc = main(args)
    out, err = capsys.readouterr()
    return rc, out, err


def test_motion_of_a_model_is_the_simulators_every_period():
    run = runner.simulate_model(crawler.load_model("three-piece"), periods=3)
    m = motion.from_crawler_run(run)
    assert m.n == 3 and m.periods == 3 and m.t_start == 0 and m.t_end == 18
    assert m.report_start == 12
    # every event of every block and period is an event of the motion
    ev = {float(t) for r in run.history for tr in r.tracks for t in tr.t0}
    assert ev <= set(m.events.tolist()) and m.events[-1] == 18
    # the sampler is the exact tracks, at every event (floats of the exact values)
    for r in run.history:
        for t in {float(t) for tr in r.tracks for t in tr.t1}:
            x, v = r.state_at(Fraction(t))
            xs, vs = m.sampler(np.array([t]))
            np.testing.assert_allclose(xs[:, 0], [float(c) for c in x], rtol=1e-14, atol=1e-14)
            np.testing.assert_allclose(vs[:, 0], [float(c) for c in v], rtol=1e-14, atol=1e-14)
    # stick intervals: the simulator's "stuck" modes of all periods, merged
    for i in range(3):
        stuck = [
            (float(q["start"]), float(q["end"]))
            for r in run.history
            for q in r.modes(i)
            if q["state"] == "stuck"
        ]
        covered = sum(b - a for a, b in stuck)
        assert sum(b - a for a, b in m.stick[i]) == pytest.approx(covered, abs=1e-12)
        for a, b in stuck:
            assert any(lo <= a and b <= hi for lo, hi in m.stick[i])
    # the excursions are the report's (the last period)
    rep = run.report()
    for k, e in enumerate(m.excursions):
        assert e["d_min"] == rep["excursion_min"][k] and e["E"] == rep["E"][k]


def test_motion_of_the_two_block_gait(capsys):
    from wormsym.design import EXAMPLE_POINT, simulate_gait

    run = simulate_gait(EXAMPLE_POINT, "optimal")
    m = motion.from_gait_run(run)
    s = run.summary()
    assert m.n == 2 and m.t_start == 0 and m.t_end == pytest.approx(float(EXAMPLE_POINT.T))
    assert m.excursions[0]["E"] == pytest.approx(s["E"], rel=1e-14)
    f = m.force_at(np.array([(a["start"] + a["end"]) / 2 for a in s["force"]]))
    np.testing.assert_allclose(np.abs(f[0]), [a["F"] for a in s["force"]], rtol=1e-14)
    for i in (0, 1):  # stuck exactly where the pieces' regime says so
        want = [(p.t0, p.t1) for p in run.result.pieces if p.regime[i] == 0 and p.t1 > p.t0]
        assert sum(b - a for a, b in m.stick[i]) == pytest.approx(sum(b - a for a, b in want))


def test_crossing_and_drift_are_said_on_stderr_and_flagged_in_the_json(tmp_path, capsys):
    # the built-in three-piece model does both (issue 22: "in silence" before)
    rc, out, err = _cli(["simulate", "--model", "three-piece", "--json"], capsys)
    assert rc == 0
    rep = json.loads(out)
    assert rep["crossing"] == [1] and rep["drift"] == [0, 1] and rep["periodic"] is False
    lines = err.splitlines()
    assert len(lines) == 2 and all(ln.startswith("wormsym simulate: warning: ") for ln in lines)
    assert "pass through each other" in lines[0] and "d_1" in lines[0]
    assert "drift apart period after period" in lines[1]
    # crossing without drift: a periodic motion whose blocks swap order and back
    f = tmp_path / "crossing.toml"
    f.write_text(CROSSING)
    rc, out, err = _cli(["simulate", "--model", str(f), "--json"], capsys)
    rep = json.loads(out)
    assert rc == 0 and rep["periodic"] and rep["crossing"] == [0] and rep["drift"] == []
    assert rep["excursion_min"] == [pytest.approx(-1.8)]
    assert err.count("\n") == 1 and "pass through each other" in err
    # one period of a motion that does not repeat: drift cannot be told (null), no warning
    rc, out, err = _cli(["simulate", "--model", "three-piece", "--periods", "1", "--json"], capsys)
    rep = json.loads(out)
    assert rc == 0 and rep["drift"] is None and not rep["periodic"] and "drift" not in err
    # the paper's worm starts both blocks at 0 and d < 0 for part of the period: said too
    rc, out, err = _cli(["simulate", "--model", "paper", "--json"], capsys)
    assert rc == 0 and json.loads(out)["crossing"] == [0] and "d_0" in err
    # neither: no warning
    rc, out, err = _cli(["simulate", "--model", "inchworm", "--json"], capsys)
    rep = json.loads(out)
    assert rc == 0 and err == "" and rep["crossing"] == [] and rep["drift"] == []


def test_a_settling_transient_is_not_drift():
    m = crawler.load_model("inchworm")
    m = crawler.Crawler(m.name, m.period, m.blocks, m.actuators, m.x0, (0, Fraction(1, 2)))
    run = runner.simulate_model(m, periods=2)
    (xa, _), (xb, _) = run.history[0].initial_state, run.history[0].final_state
    assert (xb[1] - xb[0]) != (xa[1] - xa[0])  # the first period changes d_0 ...
    assert runner.drifting(run.history) == ()  # ... the second does not: no drift
    # the same rule flags a repeated change (three-piece: d_0 grows each period)
    run = runner.simulate_model(crawler.load_model("three-piece"), periods=6)
    assert runner.drifting(run.history) == (0, 1)
    assert runner.drifting(run.history[:1]) == ()  # one period: nothing to compare
