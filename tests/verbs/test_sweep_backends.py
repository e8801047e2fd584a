"""Where a sweep's points run (wormsym.verbs.sweep_backends): processes that die, Dask."""

import os
from pathlib import Path

import pytest

from tests.sweeps import FIXED, GRID, rows_of, run_sweep
from wormsym.app.cli import sweep_plan
from wormsym.verbs import sweep, sweep_backends


def dying_point(verb, argv):
    """Kill the process on L = 32, Tmin = 2.1 the first time (a marker file says so)."""
    marker = Path(os.environ["WORMSYM_TEST_MARKER"])
    if ("L", "32") in argv and ("Tmin", "2.1") in argv and not marker.exists():
        marker.write_text("died")
        os._exit(3)
    return sweep.run_point(verb, argv)


def always_dying_point(verb, argv):
    if ("L", "32") in argv and ("Tmin", "2.1") in argv:
        os._exit(3)
    return sweep.run_point(verb, argv)


def test_a_killed_worker_loses_no_row(tmp_path, monkeypatch):
    serial = run_sweep(tmp_path, "serial.csv", "--workers", "1")
    marker = tmp_path / "marker"
    monkeypatch.setenv("WORMSYM_TEST_MARKER", str(marker))
    p = sweep_plan("evaluate", [*FIXED, *GRID])
    out = tmp_path / "procs.csv"
    counts = sweep.sweep(p, str(out), backend="processes", workers=2, fn=dying_point)
    assert marker.read_text() == "died"  # the worker did die
    assert counts == {"points": 20, "skipped": 0, "run": 20, "ok": 20, "error": 0}
    assert out.read_bytes() == serial.read_bytes()
    # a point that kills its process every time: an error row, every other row complete
    out2 = tmp_path / "procs2.csv"
    sweep.sweep(p, str(out2), backend="processes", workers=2, fn=always_dying_point)
    rows = rows_of(out2)
    bad = [r for r in rows if r["status"] == "error"]
    assert len(rows) == 20 and len(bad) == 1 and "died" in bad[0]["error"]
    assert [r for r in rows if r["status"] == "ok"] == [
        r for r in rows_of(serial) if (r["L"], r["Tmin"]) != ("32", "2.1")
    ]


@pytest.mark.slow
def test_dask_local_cluster_equals_serial(tmp_path, monkeypatch):
    pytest.importorskip(
        "distributed", reason="dask.distributed is not installed (pip install 'wormsym[cluster]')"
    )
    # set first: the workers fork from a server that keeps the environment it started with
    marker = tmp_path / "marker"
    monkeypatch.setenv("WORMSYM_TEST_MARKER", str(marker))
    serial = run_sweep(tmp_path, "serial.csv", "--workers", "1")
    dask = run_sweep(tmp_path, "dask.csv", "--dask-local", "2")
    assert dask.read_bytes() == serial.read_bytes()
    # a Dask worker that dies: the task is retried, no row lost or doubled
    out = tmp_path / "dask2.csv"
    p = sweep_plan("evaluate", [*FIXED, *GRID])
    counts = sweep.sweep(p, str(out), backend="dask", workers=2, fn=dying_point)
    assert marker.exists() and counts["ok"] == 20
    assert out.read_bytes() == serial.read_bytes()


def test_dask_logs_are_held_until_released():
    """A closed cluster's last words ("Batched Comm Closed" at INFO) stay off stderr.

    A clean-clone CI run showed one after ``wormsym sweep: terminated`` (SIGTERM to an
    ``optimize`` sweep on ``--dask-local 2``): ``silence_logs`` had ended with the cluster.
    """
    import io
    import logging

    pytest.importorskip(
        "distributed", reason="dask.distributed is not installed (pip install 'wormsym[cluster]')"
    )
    import distributed  # noqa: F401  (its logging set up, as in a run)

    log = logging.getLogger("distributed.batched")
    stream = io.StringIO()
    handler = logging.StreamHandler(stream)
    root = logging.getLogger("distributed")
    root.addHandler(handler)
    try:
        release = sweep_backends._hold_logs()
        log.warning("held warning")
        log.info("held info")
        log.critical("a critical record passes")
        logging.getLogger("asyncio").addHandler(handler)
        logging.getLogger("asyncio").error("held asyncio error")
        release()
        logging.getLogger("asyncio").error("asyncio after release")
        logging.getLogger("asyncio").removeHandler(handler)
        log.warning("after release")
    finally:
        root.removeHandler(handler)
    text = stream.getvalue()
    assert "held" not in text
    assert "a critical record passes" in text and "after release" in text
    assert "asyncio after release" in text


def test_an_interrupted_start_waits_for_the_last_words(tmp_path, monkeypatch):
    """``_settle`` returns once the held output is quiet, however late its last write.

    A fake clock: the writer (the cluster's loop thread) writes at 0.0 to 1.0 s, then stops;
    on a loaded machine a fixed 0.1 s wait let such writes through after the command's line.
    """
    clock = {"now": 0.0}
    out = (tmp_path / "held").open("wb")
    writes = [0.0, 0.25, 0.5, 0.75, 1.0]

    def sleep(dt):
        clock["now"] += dt
        while writes and writes[0] <= clock["now"]:
            writes.pop(0)
            out.write(b"x")
            out.flush()

    clocks = {"monotonic": staticmethod(lambda: clock["now"]), "sleep": staticmethod(sleep)}
    fake = type("FakeTime", (), clocks)
    monkeypatch.setattr(sweep_backends, "time", fake)
    sweep_backends._settle(out.fileno())
    assert not writes  # every write happened before it returned
    quiet = sweep_backends.SETTLE_QUIET
    assert 1.0 + quiet <= clock["now"] <= 1.0 + quiet + 0.1
    writes[:] = [x / 10 for x in range(100)]  # never quiet: bounded all the same
    clock["now"] = 0.0
    sweep_backends._settle(out.fileno())
    assert sweep_backends.SETTLE_MOST <= clock["now"] <= sweep_backends.SETTLE_MOST + 0.1
    out.close()


def test_chunks_keep_every_worker_busy_and_optimize_points_alone():
    assert (
        sweep_backends._chunk(1000, "evaluate", 2) == 16
        and sweep_backends._chunk(40, "evaluate", 2) == 2
    )
    assert (
        sweep_backends._chunk(3, "evaluate", 2) == 1
        and sweep_backends._chunk(0, "evaluate", 2) == 1
    )
    assert sweep_backends._chunk(1000, "optimize", 2) == 1
