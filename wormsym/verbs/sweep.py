"""A verb over a grid of points, from Python: ``sweep(plan(verb, ...), "table.csv")``.

The engine of ``wormsym sweep`` (the command line, :mod:`wormsym.app.sweep`, only parses
its options into these arguments and prints). Every point runs the verb's ``--json``
computation (:class:`~wormsym.verbs.sweep_plan.Verb`: its typed request of
:mod:`wormsym.verbs` and its function) and becomes one row: its inputs, every ``--json``
key (lists and objects as JSON text; a key that is also an input or ``status``/``error``
is prefixed with the verb, ``optimize_status``), ``status`` (``ok`` or ``error``) and
``error`` (the one-line message). One bad point never stops the sweep.

The table (:mod:`wormsym.verbs.sweep_table`) is rewritten atomically after each batch, in
the order of the grid; rows are keyed by their inputs, so a rerun skips the points
already there (an interrupted sweep resumes to the same table), and the serial run,
local processes and Dask (:mod:`wormsym.verbs.sweep_backends`) write the same rows.

Example (a Python user, no command line)::

    from fractions import Fraction as F

    from wormsym.verbs.evaluate import EvaluateRequest, evaluate_json
    from wormsym.verbs.sweep import Verb, plan, sweep

    request = EvaluateRequest(T=10, f_bw=1, f_fw=F(1, 10), f_u=5, T1=F(1, 3), u1=5, v1=-7)
    grid = {"L": "31:33:0.5", "Tmin": [2, F(9, 4)]}  # a range (text) and typed values
    counts = sweep(plan(Verb.of("evaluate", request, evaluate_json), grid), "table.csv")
"""

from __future__ import annotations

import itertools
import math
import os
import sys
import time
from collections.abc import Iterator

from wormsym.model.params import ParameterError
from wormsym.verbs.sweep_backends import PointFn, run_dask, run_processes, run_serial
from wormsym.verbs.sweep_backends import max_workers as max_workers
from wormsym.verbs.sweep_plan import NUMERIC as NUMERIC
from wormsym.verbs.sweep_plan import STATUS, Plan, input_key, row_of, run_point
from wormsym.verbs.sweep_plan import Point as Point
from wormsym.verbs.sweep_plan import ValueRange as ValueRange
from wormsym.verbs.sweep_plan import Verb as Verb
from wormsym.verbs.sweep_plan import number_text as number_text
from wormsym.verbs.sweep_plan import parse_values as parse_values
from wormsym.verbs.sweep_plan import plan as plan
from wormsym.verbs.sweep_plan import read_points_file as read_points_file
from wormsym.verbs.sweep_table import (
    identity,
    identity_difference,
    read_identity,
    read_table,
    write_table,
)

#: this module's own names (the points, the table and the backends are imported from
#: their modules, and documented there, as ``Verb as Verb``: for ``from wormsym.verbs.sweep
#: import Verb, plan, sweep``)
__all__ = ["MAX_UNSAVED", "PROG", "Progress", "sweep"]

PROG = "wormsym sweep"
#: seconds at most between two writes of the table while points complete
MAX_UNSAVED = 30.0


class Progress:
    """A progress bar with ETA on stderr: tqdm where installed, else a line every N points."""

    #: seconds at most between two lines of the fallback
    EVERY_S = 10.0

    def __init__(self, total: int, quiet: bool, note: str = "") -> None:
        self.total, self.done, self.quiet = total, 0, quiet or total == 0
        self.t0 = self.shown = time.monotonic()
        self.bar = None
        self.every = max(1, total // 20)
        if not self.quiet:
            try:
                from tqdm import tqdm
            except ImportError:
                print(f"{PROG}: 0/{total} points{note}", file=sys.stderr, flush=True)
                return
            self.bar = tqdm(total=total, desc=PROG, unit="pt", file=sys.stderr)

    def update(self) -> None:
        """One more point done."""
        self.done += 1
        if self.quiet:
            return
        if self.bar is not None:
            self.bar.update(1)
        elif (
            (self.done % self.every == 0 and time.monotonic() - self.shown >= 1)
            or self.done == self.total
            or time.monotonic() - self.shown >= self.EVERY_S
        ):
            self.shown = time.monotonic()
            dt = self.shown - self.t0
            rate = self.done / dt if dt > 0 else math.inf
            eta = (self.total - self.done) / rate if rate > 0 else math.inf
            print(
                f"{PROG}: {self.done}/{self.total} points, {rate:.3g}/s, ETA {eta:.0f} s",
                file=sys.stderr,
                flush=True,
            )

    def close(self) -> None:
        """Close the bar."""
        if self.bar is not None:
            self.bar.close()


def sweep(
    plan_: Plan,
    out: str,
    *,
    backend: str = "processes",
    workers: int | None = None,
    scheduler: str | None = None,
    quiet: bool = True,
    fn: PointFn | None = None,
    batch: int | None = None,
) -> dict[str, int]:
    """Run the points of ``plan_`` not yet in ``out``; write the table after each batch.

    Parameters
    ----------
    plan_ : Plan
        The points (:func:`~wormsym.verbs.sweep_plan.plan`).
    out : str
        The table, ``.csv`` or ``.parquet``; an existing one is resumed.
    backend : {"serial", "processes", "dask"}
        Where the points run (``dask``: ``scheduler``'s cluster, else a LocalCluster of
        ``workers``).
    workers : int, optional
        Processes or Dask workers (default: the number of cores).
    scheduler : str, optional
        A Dask scheduler's address.
    quiet : bool
        No progress on stderr.
    fn : callable, optional
        The function of one point (default
        :func:`~wormsym.verbs.sweep_plan.run_point`; picklable for the pools).
    batch : int, optional
        Rows between two writes (default: about 1/20 of the points, 1 to 100), and no
        more often than ten times the last write took (so rewriting a large table costs at
        most a tenth of the time); the file is also written at least every
        :data:`MAX_UNSAVED` seconds while points complete, and when the sweep stops, also
        on Ctrl-C.

    Returns
    -------
    dict
        ``points``, ``skipped`` (already in ``out``), ``run``, ``ok``, ``error``.
    """
    fn = run_point if fn is None else fn  # looked up here: a test may replace it
    fmt = out.rsplit(".", 1)[-1].lower()
    ident = identity(plan_)
    old_rows = _resumed_rows(plan_, out, fmt, ident) if os.path.exists(out) else []
    done: dict[int, dict] = {}  # point index -> row: the rows already there, then new ones
    extra: list[dict] = []  # rows of the table that are not points of this sweep: kept
    for r in old_rows:
        i = plan_.index_of(tuple(input_key(c, r[c]) for c in plan_.columns))
        if i is None:
            extra.append(r)
        else:
            done[i] = r
    skipped = len(done)
    count = len(plan_.points) - skipped
    tasks = (
        (i, plan_.verb, p.inputs) for i, p in enumerate(plan_.points) if not (skipped and i in done)
    )
    new = ok = 0

    def rows() -> list[dict]:
        return [*extra, *(done[i] for i in sorted(done))]

    n = workers or os.cpu_count() or 1
    if backend == "processes" and (n == 1 or count <= 1):
        backend = "serial"
    runner: Iterator[tuple[int, dict]]
    if backend == "serial":
        runner = run_serial(tasks, fn)
    elif backend == "processes":
        runner = run_processes(tasks, fn, min(n, count), count=count)
    else:
        runner = run_dask(tasks, fn, scheduler, None if scheduler else n, count=count)
    batch = batch or min(100, max(1, count // 20))
    progress = Progress(count, quiet, f" ({skipped} already in {out})" if skipped else "")
    written, last, cost = 0, time.monotonic(), 0.0

    def flush() -> None:
        nonlocal written, last, cost
        t = time.monotonic()
        write_table(out, fmt, plan_, rows(), ident)
        written, last = new, time.monotonic()
        cost = last - t

    try:
        for i, r in runner:
            if i in done:  # never counted twice
                continue
            done[i] = row_of(plan_, plan_.points[i], r)
            new += 1
            ok += done[i][STATUS] == "ok"
            progress.update()
            since = time.monotonic() - last
            # a batch, but no more than a tenth of the time rewriting the file
            if (new - written >= batch and since >= 10 * cost) or since > MAX_UNSAVED:
                flush()
    finally:
        try:
            runner.close()  # Ctrl-C, SIGTERM, an error: the workers stop first, not awaited
        finally:
            progress.close()
            if new > written or not os.path.exists(out):
                flush()  # the rows done, atomically (a second signal leaves the last table)
    return {
        "points": len(plan_.points),
        "skipped": skipped,
        "run": new,
        "ok": ok,
        "error": new - ok,
    }


def _resumed_rows(plan_: Plan, out: str, fmt: str, ident: dict) -> list[dict]:
    """The rows of an existing ``out`` that this sweep may resume, or a ParameterError.

    The table must have been made by the same sweep: the same verb, wormsym version,
    route, constants and other options, the same options gridded and the same input
    columns (:func:`~wormsym.verbs.sweep_table.identity`); a table without an identity
    (an older wormsym's) is refused too. The values of the gridded options may differ:
    the rows of both grids are kept.
    """
    fix = "; use another --out or delete it"
    try:
        old_ident = read_identity(out, fmt)
        cols, rows_ = read_table(out, fmt, plan_.columns)
    except ParameterError:
        raise
    except Exception as exc:
        raise ParameterError(
            f"--out {out!r} exists but is not a sweep table ({type(exc).__name__}: "
            f"{' '.join(str(exc).split())[:200]}){fix}"
        ) from None
    diff = identity_difference(plan_.verb, old_ident, ident)
    if diff is not None:
        raise ParameterError(f"--out {out!r} {diff}{fix}")
    dests = {d for d, _ in plan_.verb.options}
    have = list(itertools.takewhile(lambda c: c in dests, cols))  # the file's inputs
    if rows_ and (tuple(have) != plan_.columns or STATUS not in cols):
        raise ParameterError(
            f"--out {out!r} holds a sweep over ({', '.join(have)}), not over "
            f"({', '.join(plan_.columns)}){fix}"
        )
    return rows_
