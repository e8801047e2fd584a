"""wormsym.app.outputs: the motion files of ``simulate`` and ``optimize`` -- their options,
the trajectory table, and their writing through the one writer (wormsym.verbs.outdir)."""

import csv
import json
import os
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from wormsym.app import outputs
from wormsym.app.cli import main
from wormsym.model import crawler
from wormsym.model.params import ParameterError
from wormsym.simulate import crawler as runner
from wormsym.verbs.outdir import write_file

ROOT = Path(__file__).resolve().parents[2]
TWO_BLOCK = [
    "--T", "10", "--f-bw", "1", "--f-fw", "1/10", "--f-u", "5", "--L", "28",
    "--T1", "1/3", "--u1", "5", "--v1", "-7", "--Tmin", "2",
]  # fmt: skip


def _cli(args, capsys):
    rc = main(args)
    out, err = capsys.readouterr()
    return rc, out, err


def _rows(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], np.array([[float(c) for c in r] for r in rows[1:]])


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
    real = outputs.importlib.util.find_spec
    monkeypatch.setattr(
        outputs.importlib.util,
        "find_spec",
        lambda name, *a: None if name == "pyarrow" else real(name, *a),
    )
    rc, out, err = _cli(
        ["simulate", "--model", "inchworm", "--trajectory", str(tmp_path / "t.parquet")], capsys
    )
    assert rc == 2 and err.count("\n") == 1 and "pyarrow" in err and out == ""


@pytest.mark.skipif(
    outputs.importlib.util.find_spec("pyarrow") is None, reason="pyarrow is not installed"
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
        write_file(target, boom, "--trajectory")
    assert target.read_text() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.csv", "target.csv"]
    with pytest.raises(ParameterError, match="symbolic link"):
        write_file(link, lambda tmp: None, "--trajectory")


def test_outputs_of_one_command_are_all_or_nothing(tmp_path, capsys, monkeypatch):
    """--trajectory and --plot written, --animate fails: no output moves, old files stay."""
    from wormsym.display import drawing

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


# -- what a row means: f_k and stuck_i hold from the row to the next (issue: trajectory rows) --

#: two blocks whose force breaks are tenths (not doubles): 4.1 = T + 1/10 is a break
TENTHS = """
name = "tenths"
period = 4
[[block]]
mass = 1
f_fw = "1/10"
f_bw = 1
[[block]]
mass = 1
f_fw = "1/10"
f_bw = 1
[[actuator]]
segments = [["1/10", 0], ["1/10", "4/5"], ["18/10", 0], ["1/10", "-4/5"], ["19/10", 0]]
"""


def _dict_rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _file_work(rows, t_from=-np.inf, t_to=np.inf):
    """Each actuator's work from a trajectory file, as a user integrates it.

    ``f_k`` holds from a row to the next, so the work on ``[t_row, t_next]`` is
    ``f_k (d_k(t_next) - d_k(t_row))`` with ``d_k = x_{k+1} - x_k`` (the package's sign:
    ``actuator_work = int f_k (x_{k+1}' - x_k') dt``); rows with ``t_from <= t <= t_to``.
    """
    rows = [r for r in rows if t_from <= float(r["t"]) <= t_to]
    n = sum(1 for c in rows[0] if c.startswith("x_"))
    work = []
    for k in range(n - 1):
        d = [float(r[f"x_{k + 1}"]) - float(r[f"x_{k}"]) for r in rows]
        f = [float(r[f"f_{k}"]) for r in rows]
        work.append(sum(f[j] * (d[j + 1] - d[j]) for j in range(len(rows) - 1)))
    return work


@pytest.mark.parametrize("route", ["double", "rational", "ivp"])
@pytest.mark.parametrize("name, periods", [("paper", 6), ("paper", 20), ("tenths", 6)])
def test_work_integrated_from_the_file_is_the_reported_work(name, periods, route, tmp_path, capsys):
    """Two-block models over many periods: the file's rows give the reported work to 1e-9."""
    model = name
    if name == "tenths":
        model = str(tmp_path / "tenths.toml")
        Path(model).write_text(TENTHS)
    out = tmp_path / "t.csv"
    args = ["simulate", "--model", model, "--periods", str(periods), "--route", route]
    rc, text, err = _cli([*args, "--json", "--trajectory", str(out)], capsys)
    assert rc == 0, err
    rep = json.loads(text)
    rows = _dict_rows(out)
    # the reported period (the last) from its rows, as the JSON gives it
    got = _file_work(rows, rep["t_start"], rep["t_end"])
    assert got == pytest.approx(rep["actuator_work"], rel=1e-9, abs=1e-12)
    # every simulated period: the file against the simulator's every period's work
    run = runner.simulate_model(
        crawler.load_model(model),
        periods=periods,
        route=route,
    )
    total = [float(sum(r.actuator_work[k] for r in run.history)) for k in range(run.result.n - 1)]
    assert _file_work(rows) == pytest.approx(total, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("route", ["double", "ivp"])
def test_work_from_the_two_block_simulate_file(route, tmp_path, capsys):
    out = tmp_path / "t.csv"
    rc, text, err = _cli(
        ["simulate", *TWO_BLOCK, "--route", route, "--json", "--trajectory", str(out)], capsys
    )
    assert rc == 0, err
    want = json.loads(text)["actuator_work"]
    assert _file_work(_dict_rows(out)) == pytest.approx([want], rel=1e-9)


def test_work_from_the_optimize_file(tmp_path, capsys):
    """optimize --problem energy --trajectory: 3 periods of the returned gait (44.08 was 35.31)."""
    from wormsym.simulate import PiecewiseConstant, simulate

    out = tmp_path / "e.csv"
    argv = ["optimize", "--problem", "energy", "--T", "10", "--f-bw", "1", "--f-fw", "1/10"]
    argv += ["--f-u", "5", "--L", "45", "--fast", "--quiet", "--json", "--trajectory", str(out)]
    rc, text, err = _cli(argv, capsys)
    assert rc == 0, err
    j = json.loads(text)
    seg = j["segments"]
    force = PiecewiseConstant(
        np.concatenate([[0.0], np.cumsum([s[0] for s in seg])]).tolist(),
        [s[1] for s in seg],
        periodic=True,
    )
    res = simulate((0.1, 1.0), force, (0.0, 0.0, j["x1_dot0"], j["x2_dot0"]), periods=3)
    rows = _dict_rows(out)
    assert float(rows[-1]["t"]) == pytest.approx(30.0, abs=1e-12)
    assert _file_work(rows) == pytest.approx([res.actuator_work], rel=1e-9)


def _pieces(run, k: int, i: int):
    """The simulator's pieces of every period: (starts, actuator k's force), (starts, block
    i stuck), each on its own pieces."""
    if run.route == "ivp":
        ss = [s for r in run.history for s in r.stretches]
        t0 = np.array([s.t0 for s in ss])
        return (t0, np.array([s.force[k] for s in ss])), (t0, [s.state[i] == 0 for s in ss])
    front = [r.tracks[k + 1] for r in run.history]  # actuator k pushes block k + 1 (fl)
    own = [r.tracks[i] for r in run.history]
    t0 = np.array([float(t) for tr in front for t in tr.t0])
    s0 = np.array([float(t) for tr in own for t in tr.t0])
    return (t0, [c for tr in front for c in tr.fl]), (s0, [s == 0 for tr in own for s in tr.state])


def _holding(t0, vals, t, t_end):
    """The value of the piece holding just after ``t`` (plain loop; at ``t_end``: before)."""
    out = []
    for s in t:
        s = min(s, np.nextafter(t_end, -np.inf))
        out.append(vals[max(m for m in range(len(t0)) if t0[m] <= s)])
    return np.array(out)


@pytest.mark.parametrize("route", ["double", "rational", "ivp"])
@pytest.mark.parametrize("dt", [None, "1/10", "1/20"])
def test_rows_carry_the_force_and_stick_from_the_row_to_the_next(route, dt, tmp_path, capsys):
    """f_k and stuck_i of a row (event or --dt) are the simulator's on (t, next row)."""
    model = tmp_path / "tenths.toml"
    model.write_text(TENTHS)
    out = tmp_path / "t.csv"
    args = ["simulate", "--model", str(model), "--periods", "5", "--route", route]
    rc, _, err = _cli([*args, "--trajectory", str(out), *(["--dt", dt] if dt else [])], capsys)
    assert rc == 0, err
    rows = _dict_rows(out)
    t = np.array([float(r["t"]) for r in rows])
    run = runner.simulate_model(
        crawler.load_model(str(model)),
        periods=5,
        route=route,
    )
    t_end = 5 * 4.0
    for i in (0, 1):
        (t0, f), (s0, stuck) = _pieces(run, 0, i)
        got = np.array([float(r["f_0"]) for r in rows])
        np.testing.assert_array_equal(got, _holding(t0, f, t, t_end).astype(float))
        got = np.array([int(r[f"stuck_{i}"]) for r in rows])
        np.testing.assert_array_equal(got, _holding(s0, stuck, t, t_end).astype(int))
    # at every force break (after the first period too) the row carries the segment that
    # starts there: breaks at j T + (0, 1/10, 2/10, 2, 21/10), forces 0, 4/5, 0, -4/5, 0
    starts = {0: 0.0, 1: 0.8, 2: 0.0, 20: -0.8, 21: 0.0}
    seen = 0
    for r in rows[:-1]:
        tenths = float(r["t"]) * 10
        j = round(tenths)
        if abs(tenths - j) < 1e-9 and j % 40 in starts:
            assert float(r["f_0"]) == starts[j % 40], r["t"]
            seen += 1
    assert seen >= 5 * len(starts) - 1


@pytest.mark.slow  # 13-23 s: the animation's frames and two periods
@pytest.mark.parametrize("route", ["ivp", "closed-form"])
@pytest.mark.parametrize("name", ["capsule", "spring-pair"])
def test_link_models_plot_animate_and_write_their_trajectory(name, route, tmp_path, capsys):
    """Springs, dampers, a frictionless block: --plot, --animate, --trajectory."""
    traj, fig, anim = tmp_path / "t.csv", tmp_path / "p.png", tmp_path / "a.html"
    args = ["simulate", "--model", name, "--route", route, "--periods", "2", "--json"]
    args += ["--trajectory", str(traj), "--plot", str(fig), "--animate", str(anim)]
    rc, text, err = _cli(args, capsys)
    assert rc == 0, err
    rep = json.loads(text)
    assert fig.stat().st_size > 10_000 and "<script" in anim.read_text()
    rows = _dict_rows(traj)
    # the actuators' forces are constant between the rows (events): their work from the
    # file is the reported work, links or not (the links' forces are not in f_k)
    got = _file_work(rows, rep["t_start"], rep["t_end"])
    assert got == pytest.approx(rep["actuator_work"], rel=1e-9, abs=1e-12)
    run = runner.simulate_model(crawler.load_model(name), periods=2, route=route)
    for r in rows[:: max(1, len(rows) // 20)]:
        x, v = run.history[-1 if float(r["t"]) >= rep["t_start"] else 0].state_at(float(r["t"]))
        assert float(r["x_0"]) == pytest.approx(x[0], abs=1e-12)
        assert float(r["v_1"]) == pytest.approx(v[1], abs=1e-12)


@pytest.mark.parametrize("name", ["two-anchor", "smooth-anchor", "isotropic-pair"])
def test_length_models_plot_and_write_their_trajectory(name, tmp_path, capsys):
    """Prescribed strokes: --plot and --trajectory; f_k is the force, an output."""
    traj, fig = tmp_path / "t.csv", tmp_path / "p.png"
    args = ["simulate", "--model", name, "--route", "rational", "--periods", "2", "--json"]
    args += ["--trajectory", str(traj), "--plot", str(fig)]
    rc, text, err = _cli(args, capsys)
    assert rc == 0, err
    rep = json.loads(text)
    assert fig.stat().st_size > 10_000
    rows = _dict_rows(traj)
    run = runner.simulate_model(crawler.load_model(name), periods=2, route="rational")
    r = run.result
    # the file's work (force times the distance's change, row to row) plus the impulses'
    # work where the rates jump is the reported work
    impulses = [sum(i.work[k] for i in r.impulses) for k in range(r.n - 1)]
    got = _file_work(rows, rep["t_start"], rep["t_end"])
    assert [g + float(i) for g, i in zip(got, impulses, strict=True)] == pytest.approx(
        rep["actuator_work"], rel=1e-9, abs=1e-12
    )
    assert (not r.impulses) == (name == "smooth-anchor")  # only corners make impulses
    st = crawler.load_model(name).strokes[0]
    for row in rows[:: max(1, len(rows) // 20)]:  # the shape is the prescribed one
        t = Fraction(row["t"]) % st.period
        j = max(i for i in range(len(st.rates)) if st.times[i] <= t)
        h = t - st.times[j]
        d = st.values[j] + st.rates[j] * h + st.curvatures[j] * h * h / 2
        assert float(row["x_1"]) - float(row["x_0"]) == pytest.approx(float(d), abs=1e-12)


@pytest.mark.slow  # the animation's frames
def test_a_length_model_animates(tmp_path, capsys):
    anim = tmp_path / "a.html"
    rc, _, err = _cli(["simulate", "--model", "two-anchor", "--animate", str(anim)], capsys)
    assert rc == 0, err
    assert "<script" in anim.read_text()
