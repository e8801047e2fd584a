"""wormsym.app.motion: the motion as arrays, the trajectory table, safe output files,
and the crossing and drift warnings of ``simulate --model``."""

import csv
import json
import os
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from wormsym.app import motion
from wormsym.app.cli import main
from wormsym.model import crawler
from wormsym.model.params import ParameterError
from wormsym.simulate import crawler as runner

ROOT = Path(__file__).resolve().parents[2]
TWO_BLOCK = [
    "--T", "10", "--f-bw", "1", "--f-fw", "1/10", "--f-u", "5", "--L", "28",
    "--T1", "1/3", "--u1", "5", "--v1", "-7", "--Tmin", "2",
]  # fmt: skip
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


def _rows(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], np.array([[float(c) for c in r] for r in rows[1:]])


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


def test_trajectory_rows_at_every_event(tmp_path, capsys):
    out = tmp_path / "t.csv"
    rc, _, err = _cli(["simulate", "--model", "inchworm", "--trajectory", str(out)], capsys)
    assert rc == 0, err
    head, rows = _rows(out)
    assert head == ["t", "x_0", "x_1", "v_0", "v_1", "f_0", "stuck_0", "stuck_1"]
    run = runner.simulate_model(crawler.load_model("inchworm"))
    r = run.result
    events = sorted({float(t) for tr in r.tracks for t in tr.t0} | {float(r.t_end)})
    np.testing.assert_array_equal(rows[:, 0], events)
    for row in rows:
        x, v = r.state_at(Fraction(row[0]))
        np.testing.assert_allclose(row[1:3], [float(c) for c in x], rtol=1e-15)
        np.testing.assert_allclose(row[3:5], [float(c) for c in v], rtol=1e-15, atol=1e-15)
    # the force just after each event: the schedule [1, 4/5], [9, 0], [1, -4/5], [9, 0]
    want = {0.0: 0.8, 1.0: 0.0, 10.0: -0.8, 11.0: 0.0}
    for row in rows[:-1]:
        assert row[5] == want[max(k for k in want if k <= row[0])]
    # stuck flags: block 0 held while block 1 slides first (f_bw holds it), and so on
    for row in rows:
        j = r.tracks[0].index(Fraction(row[0]))
        if row[0] < float(r.t_end):
            assert row[6] == (r.tracks[0].state[j] == 0)


def test_trajectory_resampled_with_dt(tmp_path, capsys):
    out = tmp_path / "t.csv"
    rc, text, err = _cli(
        ["simulate", *TWO_BLOCK, "--trajectory", str(out), "--dt", "1/4", "--json"], capsys
    )
    assert rc == 0, err
    arcs = json.loads(text)["force"]
    head, rows = _rows(out)
    assert len(head) == 8
    np.testing.assert_allclose(rows[:, 0], np.arange(41) * 0.25, rtol=0, atol=1e-12)
    # d at t = 0 is the gait's d0 = 0; f(t) is the design's force: F on [0, T/2), then -F
    assert rows[0, 2] - rows[0, 1] == 0
    for t, f in rows[:-1, [0, 5]]:
        a = next(a for a in arcs if a["start"] <= t % 5 < a["end"])
        assert f == (a["F"] if t < 5 else -a["F"]), t


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--trajectory", "{d}/t.txt"], ".csv, .parquet"),
        (["--trajectory", "{d}/missing/t.csv"], "does not exist"),
        (["--trajectory", "{d}/folder.csv"], "not a regular file"),
        (["--dt", "1"], "--dt needs --trajectory"),
        (["--trajectory", "{d}/t.csv", "--dt", "0"], "--dt must be > 0"),
        (["--trajectory", "{d}/t.csv", "--dt", "1e-9"], "rows"),
        (["--trajectory", "{d}/t.csv", "--plot", "{d}/t.csv"], "the same file"),
        (["--positions", "absolute"], "--positions needs --plot"),
        (["--plot", "{d}/p.jpg"], ".png, .svg, .pdf"),
        (["--animate", "{d}/a.png"], ".html, .gif, .mp4"),
    ],
)
def test_bad_output_options_are_one_line(args, needle, tmp_path, capsys):
    (tmp_path / "folder.csv").mkdir()
    args = [a.format(d=tmp_path) for a in args]
    rc, out, err = _cli(["simulate", "--model", "inchworm", *args], capsys)
    assert rc == 2 and err.count("\n") == 1 and needle in err, err
    assert err.startswith("wormsym simulate: error: ")


def test_parquet_needs_pyarrow(tmp_path, capsys, monkeypatch):
    real = motion.importlib.util.find_spec
    monkeypatch.setattr(
        motion.importlib.util,
        "find_spec",
        lambda name, *a: None if name == "pyarrow" else real(name, *a),
    )
    rc, out, err = _cli(
        ["simulate", "--model", "inchworm", "--trajectory", str(tmp_path / "t.parquet")], capsys
    )
    assert rc == 2 and err.count("\n") == 1 and "pyarrow" in err and out == ""


@pytest.mark.skipif(
    motion.importlib.util.find_spec("pyarrow") is None, reason="pyarrow is not installed"
)
def test_parquet_equals_csv(tmp_path, capsys):  # pragma: no cover - pyarrow optional
    import pyarrow.parquet as pq

    for ext in ("csv", "parquet"):
        assert (
            main(["simulate", "--model", "inchworm", "--trajectory", str(tmp_path / f"t.{ext}")])
            == 0
        )
    head, rows = _rows(tmp_path / "t.csv")
    table = pq.read_table(tmp_path / "t.parquet")
    assert table.column_names == head
    np.testing.assert_array_equal(np.column_stack([c.to_numpy() for c in table.columns]), rows)


def test_outputs_refuse_symlinks_and_replace_files_atomically(tmp_path, capsys):
    target = tmp_path / "target.csv"
    target.write_text("keep me\n")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    rc, out, err = _cli(["simulate", "--model", "inchworm", "--trajectory", str(link)], capsys)
    assert rc == 2 and "symbolic link" in err and target.read_text() == "keep me\n"
    # an existing regular file is replaced (a new inode: never rewritten in place)
    ino = target.stat().st_ino
    assert main(["simulate", "--model", "inchworm", "--trajectory", str(target)]) == 0
    assert target.read_text().startswith("t,x_0") and target.stat().st_ino != ino
    # a failing writer leaves the old file and no temporary file behind
    before = target.read_text()

    def boom(tmp):
        Path(tmp).write_text("half")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError):
        motion.write_atomic(target, boom)
    assert target.read_text() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.csv", "target.csv"]
    with pytest.raises(ParameterError, match="symbolic link"):
        motion.write_atomic(link, lambda tmp: None)


def test_outputs_of_one_command_are_all_or_nothing(tmp_path, capsys, monkeypatch):
    """--trajectory and --plot written, --animate fails: no output moves, old files stay."""
    from wormsym.app import drawing

    traj, plot, anim = tmp_path / "t.csv", tmp_path / "p.png", tmp_path / "a.gif"
    traj.write_text("old trajectory\n")
    plot.write_bytes(b"old plot")

    def broken(m, tmp):
        Path(tmp).write_bytes(b"half")
        raise OSError(28, "No space left on device", str(anim))

    monkeypatch.setattr(drawing, "animate_motion", broken)
    args = ["simulate", "--model", "inchworm", "--trajectory", str(traj), "--plot", str(plot)]
    rc, out, err = _cli([*args, "--animate", str(anim)], capsys)
    assert rc == 2 and "No space left on device" in err
    assert traj.read_text() == "old trajectory\n" and plot.read_bytes() == b"old plot"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.png", "t.csv"]  # no temporaries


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


def test_simulate_without_pictures_does_not_import_matplotlib(tmp_path):
    out = str(tmp_path / "t.csv")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    for args, want in (
        (["--model", "inchworm", "--trajectory", out], "False"),
        (TWO_BLOCK, "False"),
        (["--model", "inchworm", "--plot", str(tmp_path / "p.png")], "True"),  # control
    ):
        code = (
            "import sys\n"
            "from wormsym.app.cli import main\n"
            f"rc = main(['simulate', *{args!r}])\n"
            "print(rc, 'matplotlib' in sys.modules)\n"
        )
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
        assert r.stdout.split()[-2:] == ["0", want], r.stderr


def test_optimize_trajectory_is_the_returned_gait_over_its_periods(tmp_path, capsys):
    """optimize --trajectory: rows at the events of the returned gait, 3 periods, E = L."""
    out = tmp_path / "opt.csv"
    argv = ["optimize", "--model", "three-piece", "--problem", "energy", "--L", "4", "--fast"]
    assert main([*argv, "--json", "--trajectory", str(out)]) == 0
    j = json.loads(capsys.readouterr().out)
    with open(out, newline="") as fh:
        rows = list(csv.DictReader(fh))
    t = [float(r["t"]) for r in rows]
    assert t[0] == 0 and t[-1] == pytest.approx(3 * j["T"], abs=1e-12)
    for k in range(2):
        d = [float(r[f"x_{k + 1}"]) - float(r[f"x_{k}"]) for r in rows]
        assert min(d) > 0  # no blocks pass through each other
        # every segment break of the gait is an event row
        br = np.cumsum([s[0] for s in j["actuators"][k]["segments"]])
        assert all(np.min(np.abs(np.array(t) - b)) < 1e-9 for b in br)
        forces = {round(float(r[f"f_{k}"]), 9) for r in rows}
        assert forces <= {round(f, 9) for _, f in j["actuators"][k]["segments"]}
