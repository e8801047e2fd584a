import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.sweeps import FIXED, GRID, SIM_ARGV, rows_of, run_sweep, table_name
from wormsym.app import sweep as app_sweep
from wormsym.app.cli import main, sweep_plan
from wormsym.verbs import sweep, sweep_backends, sweep_table

#: the README's point, with L and Tmin swept: 5 x 4 = 20 points, all gaits


# -- grid parsing ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "args, words",
    [
        (["--L", "1:2"], "START:STOP:STEP"),
        (["--L", "1,x"], "--L"),
        (["--model", "inchworm"], "replaces the gait options"),
        (["--nope", "1"], "no option"),
        (["--L", "1", "--L", "2"], "twice"),
    ],
)
def test_bad_sweeps_are_one_line_exit_2(tmp_path, capsys, args, words):
    verb = "simulate" if "--model" in args else "evaluate"
    rc = main(["sweep", verb, *FIXED, "--Tmin", "2", *args, "--out", str(tmp_path / "o.csv")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1, err
    assert err.startswith("wormsym sweep: error: ") and words in err, err
    assert not (tmp_path / "o.csv").exists()


@pytest.mark.parametrize(
    "model, route, extra",
    [
        ("two-anchor", "rational", ["--periods", "1,2"]),  # length actuators
        ("isotropic-pair", "quasistatic", ["--periods", "1,2"]),
        ("capsule", "closed-form", ["--periods", "1,2"]),  # links, a frictionless mass
        ("spring-pair", "verified", ["--periods", "1", "--digits", "10,20"]),
    ],
)
def test_a_models_simulation_is_swept_on_every_kind(tmp_path, capsys, model, route, extra):
    """``sweep simulate --model``: one row per point, each the point's own
    ``simulate --model --json`` (its X and V, read back from the verb itself)."""
    out = tmp_path / "m.csv"
    argv = ["sweep", "simulate", "--model", model, "--route", route, *extra]
    assert main([*argv, "--out", str(out), "--quiet"]) == 0
    rows = rows_of(out)
    assert len(rows) == 2 and all(r["status"] == "ok" for r in rows), rows
    for r in rows:
        one = ["simulate", "--model", model, "--route", route, "--periods", r["periods"], "--json"]
        if "digits" in r:
            one += ["--digits", r["digits"]]
        capsys.readouterr()
        assert main(one) == 0
        obj = json.loads(capsys.readouterr().out)
        assert float(r["X"]) == obj["X"] and float(r["V"]) == obj["V"]


def test_a_models_sweep_refuses_the_verbs_own_outputs(tmp_path, capsys):
    argv = ["sweep", "simulate", "--model", "capsule", "--periods", "1,2", "--animate", "a.html"]
    assert main([*argv, "--out", str(tmp_path / "o.csv")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--animate is not swept" in err and "a model's" in err


def test_sweep_options_are_checked_before_any_work(tmp_path, capsys):
    base = ["sweep", "evaluate", *FIXED, *GRID]
    for extra, words in [
        ([], "--out FILE is required"),
        (["--out", str(tmp_path / "o.txt")], "suffix"),
        (["--out", str(tmp_path / "o.csv"), "--workers", "0"], "--workers"),
        (["--out", str(tmp_path / "o.csv"), "--dask"], "--dask needs --workers"),
        (
            ["--out", str(tmp_path / "o.csv"), "--plot", str(tmp_path / "p.png"), "--T", "1,2"],
            "one or two swept",
        ),  # fmt: skip
    ]:
        argv = base if "--T" not in extra else ["sweep", "evaluate", *FIXED[2:], *GRID]
        rc = main([*argv, *extra])
        err = capsys.readouterr().err
        assert rc == 2 and words in err and err.count("\n") == 1, (extra, err)
    assert not list(tmp_path.iterdir())


def test_parquet_without_pyarrow_is_one_line(tmp_path, capsys, monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda n, *a: None if n == "pyarrow" else real(n, *a)
    )
    rc = main(["sweep", "evaluate", *FIXED, *GRID, "--out", str(tmp_path / "o.parquet")])
    err = capsys.readouterr().err
    assert rc == 2 and "pyarrow" in err and err.count("\n") == 1


# -- the table ------------------------------------------------------------------------------


def test_one_row_per_point_with_every_json_key(tmp_path, capsys):
    out = run_sweep(tmp_path, "s.csv", "--workers", "1")
    rows = rows_of(out)
    assert len(rows) == 20 and all(r["status"] == "ok" and r["error"] == "" for r in rows)
    assert [r["L"] for r in rows[:5]] == ["31", "31", "31", "31", "31.5"]  # grid order
    assert [r["Tmin"] for r in rows[:4]] == ["2", "2.1", "2.2", "2.25"]
    one = [*FIXED, "--L", rows[5]["L"], "--Tmin", rows[5]["Tmin"], "--json"]
    capsys.readouterr()
    assert main(["evaluate", *one]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert set(obj) <= set(rows[5])
    for k, v in obj.items():  # the cell is the --json value (lists and objects as JSON)
        cell = rows[5][k]
        if isinstance(v, bool):
            assert cell == str(v).lower()
        elif isinstance(v, list | dict):
            assert json.loads(cell) == v
        else:
            assert float(cell) == pytest.approx(v, rel=0, abs=0)


def test_a_bad_point_gets_an_error_row(tmp_path):
    argv = [*FIXED[:6], "--f-u", "1/2,5", *FIXED[8:], "--L", "32.261", "--Tmin", "9/4"]
    rows = rows_of(run_sweep(tmp_path, "s.csv", "--workers", "1", argv=argv))
    assert [r["status"] for r in rows] == ["error", "ok"]
    assert "f_u" in rows[0]["error"] and "\n" not in rows[0]["error"]
    assert rows[0]["P_u"] == "" and rows[1]["P_u"] != ""


def test_serial_equals_two_processes(tmp_path):
    serial = run_sweep(tmp_path, "serial.csv", "--workers", "1")
    procs = run_sweep(tmp_path, "procs.csv", "--workers", "2")
    assert rows_of(serial) == rows_of(procs)
    assert serial.read_bytes() == procs.read_bytes()


def test_an_other_sweep_in_out_is_refused(tmp_path, capsys):
    out = run_sweep(tmp_path, "s.csv", "--workers", "1")
    before = out.read_bytes()
    argv = ["sweep", "evaluate", *FIXED[2:], "--T", "10", *GRID, "--exact", "--out", str(out)]
    assert main(argv) == 2
    assert "was made with --arithmetic float, not --arithmetic rational" in capsys.readouterr().err
    assert out.read_bytes() == before
    # the other way round: a sweep with --exact in --out, this one without
    exact = tmp_path / "exact.csv"
    assert (
        main(["sweep", "evaluate", *FIXED, *GRID, "--exact", "--quiet", "--out", str(exact)]) == 0
    )
    capsys.readouterr()
    assert main(["sweep", "evaluate", *FIXED, *GRID, "--out", str(exact)]) == 2
    assert "was made with --arithmetic rational, not --arithmetic float" in capsys.readouterr().err


# -- a process that dies --------------------------------------------------------------------


# -- Dask -----------------------------------------------------------------------------------


@pytest.mark.slow
def test_dask_scheduler_address(tmp_path):
    pytest.importorskip(
        "distributed", reason="dask.distributed is not installed (pip install 'wormsym[cluster]')"
    )
    from dask.distributed import LocalCluster

    serial = run_sweep(tmp_path, "serial.csv", "--workers", "1")
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        out = run_sweep(tmp_path, "dask.csv", "--scheduler", cluster.scheduler_address)
    assert out.read_bytes() == serial.read_bytes()


# -- the map, the other verbs, the light start -----------------------------------------------


def test_plot_lines_and_heat_map(tmp_path):
    pytest.importorskip("matplotlib")
    one = tmp_path / "one.png"
    run_sweep(tmp_path, "one.csv", "--workers", "1", "--plot", str(one),
           argv=[*FIXED, "--L", "31:33:0.5", "--Tmin", "9/4"])  # fmt: skip
    two = tmp_path / "two.svg"
    run_sweep(tmp_path, "two.csv", "--workers", "1", "--plot", str(two), "--plot-value", "E_min")
    assert one.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"<svg" in two.read_bytes()[:1000]


def test_plot_leaves_the_callers_backend_and_pyplot_alone(tmp_path):
    """A sweep's map is drawn on its own Agg canvas: a notebook's inline backend (here
    ``svg``) survives it, and pyplot is not imported (it once switched to Agg for good, so
    a notebook that ran a sweep showed no figure after it)."""
    pytest.importorskip("matplotlib")
    code = (
        "import sys, matplotlib; matplotlib.use('svg')\n"
        "from wormsym.app.cli import main\n"
        f"argv = {[*FIXED, '--L', '31:33:1', '--Tmin', '9/4']!r}\n"
        f"rc = main(['sweep', 'evaluate', *argv, '--out', {str(tmp_path / 'o.csv')!r}, "
        f"'--quiet', '--workers', '1', '--plot', {str(tmp_path / 'o.png')!r}])\n"
        "print(rc, matplotlib.get_backend(), 'matplotlib.pyplot' in sys.modules)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=120, cwd=Path(__file__).parents[2])  # fmt: skip
    assert r.stdout.split()[-3:] == ["0", "svg", "False"], r.stderr[-2000:]
    assert (tmp_path / "o.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_simulaterun_sweep(tmp_path):
    argv = [*FIXED, "--L", "32.261", "--Tmin", "2,9/4", "--design", "optimal"]
    out = tmp_path / "sim.csv"
    assert main(["sweep", "simulate", *argv, "--out", str(out), "--quiet", "--workers", "1"]) == 0
    rows = rows_of(out)
    assert [r["status"] for r in rows] == ["ok", "ok"] and rows[0]["design"] == "optimal"
    assert json.loads(rows[0]["modes"]) and float(rows[0]["V"]) > 0


def test_optimizerun_sweep(tmp_path):
    argv = ["--problem", "energy", "--fast", "--T", "10", "--f-bw", "1", "--f-fw", "0.1",
            "--f-u", "5", "--L", "20,0"]  # fmt: skip
    out = tmp_path / "opt.csv"
    assert main(["sweep", "optimize", *argv, "--out", str(out), "--quiet", "--workers", "1"]) == 0
    rows = rows_of(out)
    assert [r["status"] for r in rows] == ["ok", "error"] and "L" in rows[1]["error"]
    assert rows[0]["optimize_status"] in ("optimal", "best_found")  # the verb's own status
    assert float(rows[0]["value"]) >= float(rows[0]["bound"]) * (1 - 1e-9)


def test_evaluate_does_not_import_therun_sweep():
    argv = ["evaluate", *FIXED, "--L", "32.261", "--Tmin", "9/4"]
    code = (
        "import contextlib, io, sys\n"
        "from wormsym.app.cli import main, sweep_plan\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    rc = main({argv!r})\n"
        "print(rc, 'wormsym.app.sweep' in sys.modules, 'concurrent.futures' in sys.modules)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["0", "False", "False"]


def test_progress_with_eta_on_stderr_and_quiet(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "tqdm", None)  # the fallback: a line every N points
    argv = ["sweep", "evaluate", *FIXED, *GRID, "--workers", "1"]
    assert main([*argv, "--out", str(tmp_path / "a.csv")]) == 0
    cap = capsys.readouterr()
    assert cap.out.strip() == str(tmp_path / "a.csv")
    lines = cap.err.strip().splitlines()
    assert "20/20 points" in lines[-2] and "ETA" in lines[-2]
    assert (
        lines[-1]
        == f"wormsym sweep: 20 points: 20 run (20 ok, 0 error), 0 already in {tmp_path / 'a.csv'}"
    )
    assert main([*argv, "--out", str(tmp_path / "b.csv"), "--quiet"]) == 0
    assert capsys.readouterr().err == ""


def test_a_bad_points_file_is_one_line(tmp_path, capsys):
    bad = tmp_path / "p.csv"
    for text, words in [
        ("L,nope\n1,2\n", "'nope' is not a numeric option"),
        ("L,Tmin\n30\n", "row 2"),
        ("L,Tmin\n30,x\n", "--Tmin"),
    ]:
        bad.write_text(text)
        rc = main(
            ["sweep", "evaluate", *FIXED, "--points", str(bad), "--out", str(tmp_path / "o.csv")]
        )
        err = capsys.readouterr().err
        assert rc == 2 and words in err and err.count("\n") == 1, (text, err)
    assert not (tmp_path / "o.csv").exists()


def test_sweep_optimize_refuses_the_model_path(tmp_path, capsys):
    rc = main(["sweep", "optimize", "--model", "three-piece", "--out", str(tmp_path / "s.csv")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "--model is not swept" in err


# -- the table's identity ---------------------------------------------------------------------


@pytest.mark.parametrize("fmt", ["csv", "parquet"])
@pytest.mark.parametrize(
    "verb, argv, words",
    [
        ("simulate", SIM_ARGV, "was made by 'evaluate', not 'simulate'"),  # the case
        ("evaluate", [*SIM_ARGV, "--exact"], "with --arithmetic float, not --arithmetic rational"),
        ("evaluate", ["--T", "11", *SIM_ARGV[2:]], "with --T 10.0, not --T 11.0"),
        ("evaluate", [*SIM_ARGV[:-1], "2"], "with --Tmin 2.25, not --Tmin 2.0"),
        ("evaluate", [*SIM_ARGV[:-1], "2,9/4"], "with a grid over (L), not (L, Tmin)"),
        ("evaluate", [*SIM_ARGV[:-4], "--L", "31", *SIM_ARGV[-2:]], "a grid over (L), not ()"),
    ],
)
def test_a_resume_with_any_difference_is_refused(tmp_path, capsys, fmt, verb, argv, words):
    out = tmp_path / table_name(fmt)
    assert (
        main(["sweep", "evaluate", *SIM_ARGV, "--workers", "1", "--quiet", "--out", str(out)]) == 0
    )
    before = out.read_bytes()
    capsys.readouterr()
    rc = main(["sweep", verb, *argv, "--workers", "1", "--quiet", "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1, err
    assert words in err and "use another --out or delete it" in err, err
    assert out.read_bytes() == before
    # the same sweep again resumes: nothing to run
    assert (
        main(["sweep", "evaluate", *SIM_ARGV, "--workers", "1", "--quiet", "--out", str(out)]) == 0
    )
    assert out.read_bytes() == before


# -- bounded before it starts ---------------------------------------------------------------


def _one_line_2(capsys, argv, words):
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and err.startswith("wormsym sweep: error: "), err
    assert words in err, err


def test_points_takes_regular_files_only(tmp_path, capsys):
    fifo = tmp_path / "p.csv"
    os.mkfifo(fifo)  # no writer: opening it for reading would block
    base = ["sweep", "evaluate", *FIXED, "--out", str(tmp_path / "o.csv"), "--points"]
    _one_line_2(capsys, [*base, str(fifo)], "is a FIFO")
    _one_line_2(capsys, [*base, str(tmp_path)], "is a folder")
    _one_line_2(capsys, [*base, "/dev/null"], "is a device")
    _one_line_2(capsys, [*base, str(tmp_path / "none.csv")], "cannot read")
    assert not (tmp_path / "o.csv").exists()


@pytest.mark.parametrize(
    "address, words",
    [
        ("", "give an address"),
        ("nonsense://x", "unknown scheme 'nonsense'"),
        ("tcp://[::1:9", "without its closing ']'"),
        ("tcp://[::1]:9", None),
        ("tcp://host", "no port"),
        ("tcp://host:99999999999999999999", "1..65535"),
        ("tcp://host:0", "1..65535"),
        ("tcp://ho st:8786", "not an address"),
        ("tcp://-x-:8786", "not a host name"),
        ("tcp://[nope]:8786", "not an IPv6 address"),
    ],
)
def test_scheduler_addresses_are_checked(tmp_path, capsys, address, words):
    if words is None:
        assert sweep_backends.check_scheduler(address) == address
        return
    argv = ["sweep", "evaluate", *FIXED, *GRID, "--out", str(tmp_path / "o.csv")]
    _one_line_2(capsys, [*argv, "--scheduler", address], words)
    assert sweep_backends.check_scheduler("127.0.0.1:8786") == "tcp://127.0.0.1:8786"


def test_worker_counts_are_capped_with_one_line(tmp_path, capsys):
    out = tmp_path / "o.csv"
    argv = [*FIXED, "--L", "31,32", "--Tmin", "9/4"]
    assert (
        main(["sweep", "evaluate", *argv, "--workers", "1000", "--quiet", "--out", str(out)]) == 0
    )
    err = capsys.readouterr().err
    assert err == f"wormsym sweep: --workers 1000 capped at {sweep.max_workers()} (the cores " \
        "this process may use)\n"  # fmt: skip
    assert len(rows_of(out)) == 2


def test_output_paths_are_checked_before_any_work(tmp_path, capsys):
    base = ["sweep", "evaluate", *FIXED, *GRID, "--out"]
    _one_line_2(capsys, [*base, str(tmp_path / ("x" * 250 + ".csv"))], "at most 255")
    _one_line_2(capsys, [*base, str(tmp_path / "none" / "o.csv")], "does not exist")
    (tmp_path / "d.csv").mkdir()
    _one_line_2(capsys, [*base, str(tmp_path / "d.csv")], "not a regular file")
    (tmp_path / "s.csv.sweep.json").mkdir()
    _one_line_2(capsys, [*base, str(tmp_path / "s.csv")], "s.csv.sweep.json is a folder, not a")
    if os.geteuid() != 0:  # root reads everything
        unreadable = tmp_path / "u.csv"
        unreadable.write_text("L\n")
        unreadable.chmod(0o200)  # writable (a read-only table is refused by the writer first)
        _one_line_2(capsys, [*base, str(unreadable)], "cannot be read")


def test_a_million_points_start_at_once(tmp_path, capsys, monkeypatch):
    """The grid is made as it runs: the first rows and the progress come before any
    other point is made (here the sweep stops after 150 points)."""
    from tests.guard import cpu_guard

    monkeypatch.setitem(sys.modules, "tqdm", None)
    calls, real = [], sweep.run_point

    def point(verb, argv):
        calls.append(argv)
        if len(calls) > 150:
            raise KeyboardInterrupt
        return real(verb, argv)

    monkeypatch.setattr(sweep, "run_point", point)
    out = tmp_path / "g.csv"
    argv = ["sweep", "evaluate", *FIXED, "--Tmin", "9/4", "--L", "1:1e6:1", "--workers", "1"]
    with cpu_guard(30, "a sweep of 10**6 points up to its 150th"):
        assert main([*argv, "--out", str(out)]) == 130
    err = capsys.readouterr().err.splitlines()
    assert err[0] == "wormsym sweep: 0/1000000 points" and err[-1] == "wormsym sweep: interrupted"
    rows = rows_of(out)
    assert len(rows) == 150 and [r["L"] for r in rows[:3]] == ["1", "2", "3"]
    p = sweep_plan("evaluate", [*FIXED, "--Tmin", "9/4", "--L", "1:1e6:1"])
    assert len(p.points) == 10**6 and dict(p.points[-1].inputs)["L"] == "1000000"
    assert p.index_of(p.points[123456].key) == 123456


# -- signals at any moment ----------------------------------------------------------------------

#: each verb's sweep, long enough to be running when the signal comes
SIGNAL_SWEEPS = {
    "evaluate": [*FIXED, "--Tmin", "9/4", "--L", "20:60:0.01"],
    "simulate": [*FIXED, "--Tmin", "9/4", "--L", "20:60:0.01"],
    "optimize": ["--problem", "speed", "--T", "10", "--f-bw", "1", "--f-fw", "1/10",
                 "--f-u", "5", "--L", "2.5:60:2.5"],
}  # fmt: skip
BACKENDS = {"serial": ["--workers", "1"], "pool": ["--workers", "2"], "dask": ["--dask-local", "2"]}


def _session(sid):
    """The processes of session ``sid`` that still run (not zombies)."""
    out = []
    for name in os.listdir("/proc"):
        if name.isdigit():
            try:
                text = Path(f"/proc/{name}/stat").read_bytes()
            except OSError:
                continue
            fields = text[text.rfind(b")") + 2 :].split()
            if int(fields[3]) == sid and fields[0] != b"Z":
                out.append(int(name))
    return out


def _signal_run(tmp_path, verb, backend, signum, delay):
    """Send ``signum`` to the sweep's process group after ``delay`` s; check the contract."""
    import signal
    import time

    out = tmp_path / f"{verb}-{backend}.csv"
    argv = ["sweep", verb, *SIGNAL_SWEEPS[verb], *BACKENDS[backend], "--quiet", "--out", str(out)]
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).parents[2])}
    cmd = [sys.executable, "-m", "wormsym", *argv]
    pipe = subprocess.PIPE
    p = subprocess.Popen(cmd, start_new_session=True, stdout=pipe, stderr=pipe, text=True, env=env)
    time.sleep(delay)
    os.killpg(p.pid, signum)  # as a terminal's Ctrl-C: the whole group
    try:
        _, err = p.communicate(timeout=60)  # a hang guard only
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
    word, code = ("interrupted", 130) if signum == signal.SIGINT else ("terminated", 143)
    assert p.returncode == code, err[-2000:]
    lines = err.splitlines()
    # "wormsym: W" when the signal came while the command line was still starting (the
    # parser not yet built: on a loaded machine the first delays fall there), else the verb's
    assert lines[-1] in (f"wormsym sweep: {word}", f"wormsym: {word}"), err[-2000:]
    assert all(line.startswith("wormsym") for line in lines), err[-2000:]  # no traceback
    for _ in range(40):  # no process of the sweep left (2 s at most)
        if not _session(p.pid):
            break
        time.sleep(0.05)
    assert not _session(p.pid)
    assert not [f for f in tmp_path.iterdir() if f.name.startswith(".")]  # no temporary file
    if out.exists():  # complete: a valid table with its identity, no point twice
        rows = rows_of(out)
        keys = [r["L"] for r in rows]
        assert len(set(keys)) == len(keys) and Path(str(out) + sweep_table.SIDECAR).exists()
        assert all(r["status"] in ("ok", "error") for r in rows)
        p_ = sweep_plan(verb, SIGNAL_SWEEPS[verb])
        assert all(p_.index_of(tuple(sweep.input_key(c, r[c]) for c in p_.columns)) is not None
                   for r in rows)  # fmt: skip
    return out


def test_sigterm_cancels_a_process_pool_at_once(tmp_path):
    """The issue's case: ``optimize`` on 2 processes, whose points take seconds each."""
    import signal

    _signal_run(tmp_path, "optimize", "pool", signal.SIGTERM, 3.0)


@pytest.mark.slow
@pytest.mark.parametrize("backend", list(BACKENDS))
@pytest.mark.parametrize("verb", list(SIGNAL_SWEEPS))
def test_signals_at_random_times_end_every_sweep_cleanly(tmp_path, verb, backend):
    """SIGINT and SIGTERM to the process group at seeded random times (also while a pool or
    a cluster starts): one line, 130 or 143, no process left, a table that resumes."""
    import random
    import signal

    if backend == "dask":
        pytest.importorskip(
            "distributed",
            reason="dask.distributed is not installed (pip install 'wormsym[cluster]')",
        )
    rng = random.Random(f"{verb}-{backend}")
    for signum in (signal.SIGINT, signal.SIGTERM):
        delay = rng.uniform(0.3, 4.0)
        out = _signal_run(tmp_path, verb, backend, signum, delay)
        if out.exists() and verb == "evaluate":  # resumes without a duplicate
            before = len(rows_of(out))
            p = sweep_plan("evaluate", [*FIXED, "--Tmin", "9/4", "--L", "20:20.5:0.01"])
            counts = sweep.sweep(p, str(out), backend="serial")
            rows = rows_of(out)
            assert len({r["L"] for r in rows}) == len(rows) >= before
            assert counts["skipped"] + counts["run"] == 51
            out.unlink()


@pytest.fixture
def drawn(monkeypatch):
    """The figures ``--plot`` draws, kept as the sweep writes them."""
    figs = []
    real = app_sweep.plot_map

    def keep(*a, **k):
        figs.append(real(*a, **k))
        return figs[-1]

    monkeypatch.setattr(app_sweep, "plot_map", keep)
    return figs


def test_the_map_names_its_quantity_and_problem_and_holds_its_text(tmp_path, drawn):
    pytest.importorskip("matplotlib")
    from wormsym.display.drawing import text_overlaps

    run_sweep(tmp_path, "one.csv", "--workers", "1", "--plot", str(tmp_path / "one.png"),
           argv=[*FIXED, "--L", "31:33:0.5", "--Tmin", "9/4"])  # fmt: skip
    run_sweep(tmp_path, "two.csv", "--workers", "1", "--plot", str(tmp_path / "two.png"))
    one, two = drawn
    (ax,) = one.axes
    assert ax.get_ylabel() == "P_u (energy per distance)" and ax.get_xlabel().startswith("L")
    title = ax.get_title()
    assert "sweep evaluate: P_u over L" in title
    for held in ("T = 10", "f_bw = 1", "f_fw = 0.1", "f_u = 5", "T1 = 1/3", "Tmin = 2.25"):
        assert held in title, (held, title)
    assert text_overlaps(one) == [] and text_overlaps(two) == []
    assert two.axes[1].get_ylabel() == "P_u (energy per distance)"  # the colour bar


def test_the_optimize_map_draws_the_proved_bound_beside_the_value(tmp_path, drawn):
    pytest.importorskip("matplotlib")
    from wormsym.display.drawing import text_overlaps

    argv = ["--problem", "energy", "--fast", "--T", "10", "--f-bw", "1", "--f-fw", "0.1",
            "--f-u", "5", "--L", "20,30"]  # fmt: skip
    out = tmp_path / "opt.csv"
    rc = main(["sweep", "optimize", *argv, "--out", str(out), "--quiet", "--workers", "1",
               "--plot", str(tmp_path / "opt.png")])  # fmt: skip
    assert rc == 0
    rows = sorted(rows_of(out), key=lambda r: float(r["L"]))
    (fig,) = drawn
    (ax,) = fig.axes
    (bound,) = [ln for ln in ax.lines if ln.get_gid() == "bound"]
    assert list(bound.get_xdata()) == [20.0, 30.0]
    assert list(bound.get_ydata()) == [float(r["bound"]) for r in rows]  # the table's column
    assert ax.get_ylabel() == "value: P_u (energy per distance)"
    assert "sweep optimize --problem energy: value over L" in ax.get_title()
    assert [t.get_text() for t in ax.get_legend().get_texts()][1] == "proved lower bound"
    assert text_overlaps(fig) == []
