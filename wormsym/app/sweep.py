"""``wormsym sweep VERB [VERB's options] --out FILE``: a verb over a grid of points.

Any numeric option of ``evaluate``, ``simulate`` (the two-block designs) or ``optimize``
takes a range ``START:STOP:STEP`` (the stop included, within a relative tolerance) or a
list ``A,B,C``; the sweep runs the grid of them (the first option outermost), or the rows
of ``--points FILE.csv``. Every point runs the verb's ``--json`` computation in-process
(a :class:`Verb`: the CLI's parser and its own function, ``wormsym.app.cli.evaluate_json``,
``simulate_json`` or ``wormsym.app.optimize_verb.optimize_json``, so the command line and
the sweep share one code path; this module does not import the CLI) and becomes one row:
its inputs, every ``--json`` key (lists and objects as JSON text; a key that is also an
input or ``status``/``error`` is prefixed with the verb, ``optimize_status``), ``status``
(``ok`` or ``error``) and ``error`` (the one-line message). One bad point never stops the
sweep.

The table (``.csv``, or ``.parquet`` with pyarrow) is rewritten atomically (a temporary
file beside it, then ``os.replace``) after each batch, in the order of the grid; rows
are keyed by their inputs, so a rerun skips the points already there (an interrupted sweep
resumes to the same table), and the serial run, local processes and Dask write the same
rows. A process that dies takes no row with it: with local processes, the points lost with
a broken pool are run again one at a time; on Dask, a task is retried twice.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import io
import itertools
import json
import math
import os
import sys
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cache

from wormsym.app.optimize_verb import CONSTANTS
from wormsym.model.params import GAIT_NAMES, ParameterError, parse_number

PROG = "wormsym sweep"
#: the options of each verb that take a range or a list
NUMERIC: dict[str, tuple[str, ...]] = {
    "evaluate": GAIT_NAMES,
    "simulate": (*GAIT_NAMES, "rtol"),
    "optimize": tuple(CONSTANTS),
}
#: options of the verb that a sweep does not take (the verb's own outputs, the N-block path)
REFUSED: dict[str, tuple[str, ...]] = {
    "evaluate": (),
    "simulate": (
        "--model",
        "--periods",
        "--animate",
        "--trajectory",
        "--dt",
        "--positions",
    ),
    "optimize": (
        "--model",
        "--segments",
        "--starts",
        "--seed",
        "--budget",
        "--animate",
        "--trajectory",
        "--dt",
        "--positions",
    ),
}
#: option values of the verb that a sweep does not take: (verb, option) -> values
REFUSED_VALUES: dict[tuple[str, str], tuple[str, ...]] = {("simulate", "--route"): ("float",)}
#: at most this many points in one task of a pool (fast verbs; an ``optimize`` point takes
#: seconds, so one a task: Ctrl-C and a dead worker then cost one point)
CHUNK = {"evaluate": 16, "simulate": 16, "optimize": 1}
#: the ``--json`` key drawn by ``--plot`` unless ``--plot-value`` names another
PLOT_VALUE = {"evaluate": "P_u", "simulate": "V", "optimize": "value"}
#: the columns of the sweep itself, after the verb's keys
STATUS, ERROR = "status", "error"
#: a range's stop is included when the step count misses an integer by at most this
RANGE_RTOL = Fraction(1, 10**9)
#: seconds at most between two writes of the table while points complete
MAX_UNSAVED = 30.0
#: at most this many points in a grid (a typo such as ``0:1e6:1e-3`` is refused before any work)
MAX_POINTS = 10_000_000


# -- the points ---------------------------------------------------------------------------


def number_text(x: Fraction) -> str:
    """``x`` as the verb reads it exactly: a terminating decimal, else ``p/q``."""
    if x.denominator == 1:
        return str(x.numerator)
    d, k = x.denominator, 0
    while d % 10 == 0 or d % 2 == 0 or d % 5 == 0:
        for f in (10, 2, 5):
            if d % f == 0:
                d //= f
                break
        k += 1
    if d != 1 or k > 40:
        return f"{x.numerator}/{x.denominator}"
    digits = str(abs(x.numerator) * 10**k // x.denominator).rjust(k + 1, "0")
    text = f"{digits[:-k]}.{digits[-k:]}".rstrip("0").rstrip(".")
    return ("-" if x < 0 else "") + text


def parse_values(option: str, spec: str) -> list[Fraction]:
    """The values of one option: ``START:STOP:STEP`` (stop included), ``A,B,...`` or one.

    Raises
    ------
    ParameterError
        A bad number, a step of zero or of the wrong sign, an empty list, a huge range.
    """
    text = spec.strip()
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ParameterError(f"{option} {spec!r}: a range is START:STOP:STEP")
        start, stop, step = (parse_number(option, s) for s in parts)
        if step == 0 or (stop - start) * step < 0:
            raise ParameterError(
                f"{option} {spec!r}: the step must be nonzero and lead from START to STOP"
            )
        q = (stop - start) / step
        n = math.floor(q + RANGE_RTOL * max(1, abs(q)))
        if n + 1 > MAX_POINTS:
            raise ParameterError(f"{option} {spec!r}: {n + 1} values, more than {MAX_POINTS}")
        out = [start + k * step for k in range(n + 1)]
        if n > 0 and abs(out[-1] - stop) <= RANGE_RTOL * abs(step):
            out[-1] = stop  # within the tolerance of the stop: the stop itself
        values = out
    else:
        items = text.split(",")
        if any(not s.strip() for s in items):
            raise ParameterError(f"{option} {spec!r}: an empty item in the list")
        values = [parse_number(option, s) for s in items]
    for v in values:  # every value as the verb will read it (the range of a double)
        parse_number(option, number_text(v))
    return values


@dataclass(frozen=True)
class Point:
    """One point of a sweep: its inputs (option -> text), the verb's argv, its key."""

    inputs: tuple[tuple[str, str], ...]
    argv: tuple[str, ...]

    @property
    def key(self) -> tuple[str, ...]:
        """The inputs in canonical form (numbers as the nearest double, :func:`input_key`)."""
        return tuple(input_key(k, v) for k, v in self.inputs)


def input_key(name: str, text: str) -> str:
    """The canonical text of one input (numbers: ``repr`` of the nearest double)."""
    try:
        return repr(float(parse_number(name, text)))
    except ParameterError:
        return text


@dataclass
class Plan:
    """A parsed sweep: the verb, its input columns, the points and the swept options."""

    verb: Verb
    columns: tuple[str, ...]
    points: list[Point]
    swept: tuple[str, ...]


@dataclass(frozen=True)
class Verb:
    """A verb a sweep runs: its name, the CLI's parser builder and its ``--json`` function.

    Both callables are module-level functions, so a :class:`Verb` pickles by reference to
    the processes and Dask workers that run the points.
    """

    name: str
    build_parser: Callable[[], argparse.ArgumentParser]
    json: Callable[[argparse.Namespace], dict]


@cache
def _subparser(build: Callable[[], argparse.ArgumentParser], name: str) -> argparse.ArgumentParser:
    for action in build()._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action.choices[name]
    raise LookupError(name)  # pragma: no cover


def verb_parser(verb: Verb) -> argparse.ArgumentParser:
    """The argument parser of ``wormsym VERB`` (the CLI's own; built once per process)."""
    return _subparser(verb.build_parser, verb.name)


def _options(verb: Verb) -> dict[str, argparse.Action]:
    """Option string -> action of the verb."""
    return {s: a for a in verb_parser(verb)._actions for s in a.option_strings}


def _tokens(verb: Verb, args: Sequence[str]) -> list[tuple[argparse.Action, str, str | None]]:
    """The verb's options as (action, option, value or None for a flag)."""
    acts = _options(verb)
    out = []
    it = iter(args)
    for a in it:
        opt, eq, val = a.partition("=")
        if opt in REFUSED[verb.name]:
            raise ParameterError(f"{opt} is not swept (sweep {verb.name} runs the two-block path)")
        if opt in ("-h", "--help", "--json"):
            continue  # every point runs --json
        if opt not in acts:
            raise ParameterError(
                f"{verb.name} has no option {opt!r} (see wormsym {verb.name} --help)"
            )
        act = acts[opt]
        if act.nargs == 0:
            if eq:
                raise ParameterError(f"{opt} takes no value")
            out.append((act, opt, None))
            continue
        if not eq:
            val = next(it, None)
            if val is None:
                raise ParameterError(f"{opt} needs a value")
        if val in REFUSED_VALUES.get((verb.name, opt), ()):
            raise ParameterError(
                f"{opt} {val} is not swept (sweep {verb.name} runs the two-block path)"
            )
        out.append((act, opt, val))
    return out


def _flag_text(act: argparse.Action) -> str:
    """The input column's value of a flag: ``true``, or the value it stands for.

    ``--exact`` is ``--route exact``: the column ``route`` holds ``exact`` either way.
    """
    const = getattr(act, "const", None)
    return const if isinstance(const, str) else "true"


def _read_points_file(path: str, verb: str) -> tuple[list[str], list[list[str]]]:
    """The columns (option dests) and rows of ``--points FILE.csv``."""
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
    except OSError as exc:
        raise ParameterError(f"--points {path!r}: cannot read ({exc.strerror or exc})") from None
    except (UnicodeDecodeError, csv.Error) as exc:
        raise ParameterError(f"--points {path!r}: not a CSV file ({exc})") from None
    rows = [r for r in rows if any(c.strip() for c in r)]
    if not rows:
        raise ParameterError(f"--points {path!r} is empty (a header of option names first)")
    names = [c.strip().lstrip("-").replace("-", "_") for c in rows[0]]
    for n in names:
        if n not in NUMERIC[verb]:
            raise ParameterError(
                f"--points {path!r}: column {n!r} is not a numeric option of {verb} "
                f"({', '.join(NUMERIC[verb])})"
            )
    if len(set(names)) != len(names):
        raise ParameterError(f"--points {path!r}: a column appears twice")
    for i, r in enumerate(rows[1:], 2):
        if len(r) != len(names) or any(not c.strip() for c in r):
            raise ParameterError(f"--points {path!r}: row {i} does not give every column")
    return names, rows[1:]


def plan(verb: Verb, args: Sequence[str], points_file: str | None = None) -> Plan:
    """Parse the verb's options (ranges, lists) into the points of the sweep.

    Raises
    ------
    ParameterError
        A bad range or list, an option the verb does not have or the sweep does not take,
        a bad ``--points`` file, or options the verb itself refuses.
    """
    numeric = NUMERIC[verb.name]
    given: dict[str, tuple[str, list[str]]] = {}  # dest -> (option, values as text)
    flags: dict[str, tuple[str, str | None]] = {}
    for act, opt, val in _tokens(verb, args):
        if act.dest in given or act.dest in flags:
            raise ParameterError(f"{opt} is given twice")
        if act.dest in numeric:
            given[act.dest] = (opt, [number_text(v) for v in parse_values(opt, val or "")])
        else:
            flags[act.dest] = (opt, val, _flag_text(act) if val is None else val)
    file_cols: list[str] = []
    file_rows: list[list[str]] = []
    if points_file is not None:
        file_cols, file_rows = _read_points_file(points_file, verb.name)
        for n in file_cols:
            if n in given:
                raise ParameterError(
                    f"{given[n][0]} is given both as an option and as a column of --points"
                )
        for opt, vals in given.values():
            if len(vals) > 1:
                raise ParameterError(f"{opt}: a range or list with --points (give one value)")
    order = list(dict.fromkeys(a.dest for a in verb_parser(verb)._actions if a.option_strings))
    opt_of = {a.dest: a.option_strings[-1] for a in verb_parser(verb)._actions if a.option_strings}
    cols = tuple(d for d in order if d in given or d in flags or d in file_cols)
    fixed_flags = [(d, o, v, text) for d, (o, v, text) in flags.items()]

    def point(numbers: dict[str, str]) -> Point:
        inputs, argv = [], []
        for d in cols:
            if d in numbers:
                inputs.append((d, numbers[d]))
                argv.append(f"{opt_of[d]}={numbers[d]}")
            else:
                _, o, v, text = next(f for f in fixed_flags if f[0] == d)
                inputs.append((d, text))
                argv.append(o if v is None else f"{o}={v}")
        return Point(tuple(inputs), (*argv, "--json"))

    if points_file is not None:
        fixed = {d: vals[0] for d, (_, vals) in given.items()}
        points = []
        for r in file_rows:
            row = dict(fixed)
            for n, c in zip(file_cols, r, strict=True):
                row[n] = number_text(parse_number(opt_of[n], c.strip()))
            points.append(point(row))
        swept = tuple(
            d
            for d in cols
            if d in file_cols and len({input_key(d, p) for p in _col(points, d)}) > 1
        )
    else:
        names = [d for d in cols if d in given]
        lists = [given[d][1] for d in names]
        n = math.prod(len(v) for v in lists)
        if n > MAX_POINTS:
            raise ParameterError(f"the grid has {n} points, more than {MAX_POINTS}")
        points = [
            point(dict(zip(names, combo, strict=True))) for combo in itertools.product(*lists)
        ]
        swept = tuple(d for d in names if len(given[d][1]) > 1)
    if points:  # the verb's own usage errors (a missing required option) before any work
        _parse(verb, points[0].argv)
    keys = [p.key for p in points]
    if len(set(keys)) != len(keys):
        raise ParameterError("a point appears twice (equal inputs as doubles)")
    return Plan(verb, cols, points, swept)


def _col(points: Sequence[Point], name: str) -> list[str]:
    return [dict(p.inputs)[name] for p in points]


# -- one point ------------------------------------------------------------------------------


def _parse(verb: Verb, argv: Sequence[str]) -> argparse.Namespace:
    """The verb's namespace for ``argv``; a usage error is a :class:`ParameterError`."""
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err):
            return verb_parser(verb).parse_args(list(argv))
    except SystemExit:
        msg = err.getvalue().strip().split("error: ", 1)[-1]
        raise ParameterError(msg.split(" (see ")[0] or f"bad options for {verb.name}") from None


def run_point(verb: Verb, argv: Sequence[str]) -> dict[str, object]:
    """Run one point in this process: ``{"status": "ok", "json": {...}}`` or the error.

    A RuntimeWarning is an error, as in the CLI; any exception but an interrupt becomes
    ``{"status": "error", "error": one line}``.
    """
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            out = verb.json(_parse(verb, argv))
        json.dumps(out, allow_nan=False)  # finite, as --json prints it
        return {STATUS: "ok", "json": out}
    except ParameterError as exc:
        return {STATUS: ERROR, ERROR: " ".join(str(exc).split())}
    except Exception as exc:
        text = " ".join(str(exc).split())[:300]
        return {STATUS: ERROR, ERROR: f"internal error: {type(exc).__name__}: {text}"}


def row_of(plan_: Plan, p: Point, result: dict[str, object]) -> dict[str, object]:
    """The table row of a point: inputs, the ``--json`` keys (encoded), status, error."""
    row: dict[str, object] = dict(p.inputs)
    for k, v in (result.get("json") or {}).items():  # type: ignore[union-attr]
        name = f"{plan_.verb.name}_{k}" if k in row or k in (STATUS, ERROR) else k
        row[name] = json.dumps(v, allow_nan=False) if isinstance(v, list | dict) else v
    row[STATUS] = result[STATUS]
    row[ERROR] = result.get(ERROR)
    return row


# -- the table ------------------------------------------------------------------------------


def _cell(v: object) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def _decode(text: str) -> object:
    if text == "":
        return None
    if text in ("true", "false"):
        return text == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def read_table(path: str, fmt: str, inputs: Sequence[str]) -> tuple[list[str], list[dict]]:
    """The columns and rows of an existing sweep table (inputs kept as text)."""
    if fmt == "parquet":
        import pyarrow.parquet as pq

        table = pq.read_table(path)
        cols = list(table.column_names)
        rows = []
        for r in table.to_pylist():
            row = {}
            for k, v in r.items():
                if k in inputs:
                    row[k] = None if v is None else (repr(v) if isinstance(v, float) else _cell(v))
                else:
                    row[k] = v
            rows.append(row)
        return cols, rows
    with open(path, newline="", encoding="utf-8") as fh:
        reader = csv.reader(fh)
        header = next(reader, None)
        if header is None:
            return [], []
        rows = []
        for r in reader:
            if len(r) != len(header):
                raise ValueError(f"a row of {len(r)} cells under {len(header)} columns")
            rows.append(
                {
                    k: (c if k in inputs or k in (STATUS, ERROR) else _decode(c))
                    for k, c in zip(header, r, strict=True)
                }
            )
        return header, rows


def _columns(inputs: Sequence[str], rows: Sequence[dict]) -> list[str]:
    """Inputs, then every other key in order of first appearance, then status, error."""
    seen: dict[str, None] = {}
    for r in rows:
        for k in r:
            if k not in inputs and k not in (STATUS, ERROR):
                seen.setdefault(k)
    return [*inputs, *seen, STATUS, ERROR]


def _arrow_column(values: list[object], numeric_input: bool):
    import pyarrow as pa

    if numeric_input:
        return pa.array(
            [None if v is None else float(Fraction(str(v))) for v in values], pa.float64()
        )
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return pa.array(values, pa.bool_())
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return pa.array(values, pa.int64())
    if present and all(isinstance(v, int | float) and not isinstance(v, bool) for v in present):
        return pa.array([None if v is None else float(v) for v in values], pa.float64())
    return pa.array([None if v is None else _cell(v) for v in values], pa.string())


def write_table(path: str, fmt: str, plan_: Plan, rows: Sequence[dict]) -> None:
    """Write the rows atomically (a temporary file beside ``path``, then os.replace)."""
    from wormsym.app.motion import write_atomic

    cols = _columns(plan_.columns, rows)
    numeric = set(NUMERIC[plan_.verb.name])

    def write(tmp: str) -> None:
        if fmt == "parquet":
            import pyarrow as pa
            import pyarrow.parquet as pq

            arrays = [
                _arrow_column([r.get(c) for r in rows], c in plan_.columns and c in numeric)
                for c in cols
            ]
            pq.write_table(pa.Table.from_arrays(arrays, names=cols), tmp)
            return
        with open(tmp, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(cols)
            for r in rows:
                w.writerow([_cell(r.get(c)) for c in cols])

    write_atomic(path, write)


# -- running the points ---------------------------------------------------------------------

Task = tuple[int, Verb, tuple[str, ...]]
PointFn = Callable[[Verb, Sequence[str]], dict]


def _died(what: str) -> dict[str, object]:
    return {STATUS: ERROR, ERROR: what}


def run_serial(tasks: Sequence[Task], fn: PointFn) -> Iterator[tuple[int, dict]]:
    """Each point in this process, in order."""
    for i, verb, argv in tasks:
        yield i, fn(verb, argv)


def _chunk(tasks: Sequence[Task], workers: int) -> int:
    """Points a task: at least 8 tasks a worker, at most :data:`CHUNK` of the verb."""
    if not tasks:
        return 1
    return max(1, min(CHUNK.get(tasks[0][1].name, 1), len(tasks) // (8 * workers)))


def run_chunk(fn: PointFn, verb: Verb, argvs: Sequence[Sequence[str]]) -> list[dict]:
    """Several points in one task (fewer round trips to the pool for fast points)."""
    return [fn(verb, argv) for argv in argvs]


def run_processes(
    tasks: Sequence[Task], fn: PointFn, n: int, chunk: int | None = None
) -> Iterator[tuple[int, dict]]:
    """The points on ``n`` local processes, ``chunk`` points a task.

    The points lost with a broken pool run again, one at a time in a fresh process (a point
    that kills its process also then gets an error row). The default ``chunk`` gives each
    process at least 8 tasks, of at most :data:`CHUNK` points.
    """
    import concurrent.futures as cf
    from concurrent.futures.process import BrokenProcessPool

    chunk = chunk or _chunk(tasks, n)
    lost: list[Task] = []
    ex = cf.ProcessPoolExecutor(max_workers=n)
    try:
        futs = {}
        for k in range(0, len(tasks), chunk):
            part = list(tasks[k : k + chunk])
            futs[ex.submit(run_chunk, fn, part[0][1], [t[2] for t in part])] = part
        for f in cf.as_completed(futs):
            try:
                rs = f.result()
            except BrokenProcessPool:
                lost.extend(futs[f])
                continue
            for t, r in zip(futs[f], rs, strict=True):
                yield t[0], r
    finally:
        ex.shutdown(wait=True, cancel_futures=True)
    ex = None
    try:
        for i, verb, argv in sorted(lost, key=lambda t: t[0]):
            if ex is None:
                ex = cf.ProcessPoolExecutor(max_workers=1)
            try:
                r = ex.submit(fn, verb, argv).result()
            except BrokenProcessPool:
                ex.shutdown(wait=True)
                ex = None
                r = _died("the worker process died on this point (also when run alone)")
            yield i, r
    finally:
        if ex is not None:
            ex.shutdown(wait=True, cancel_futures=True)


def run_dask(
    tasks: Sequence[Task], fn: PointFn, address: str | None = None, n: int | None = None
) -> Iterator[tuple[int, dict]]:
    """The points on a Dask cluster (``address``), or on a LocalCluster of ``n`` workers.

    Each task (up to :data:`CHUNK` points, at least 8 tasks a worker) is retried twice if its
    worker dies.
    """
    import logging
    import signal

    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    if address is None:
        # the workers ignore Ctrl-C (this process closes them): started with SIGINT ignored
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            cluster = LocalCluster(
                n_workers=n,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                silence_logs=logging.ERROR,
            )
        finally:
            signal.signal(signal.SIGINT, previous)
    try:
        client = Client(cluster if cluster is not None else address, timeout="10s")
    except (OSError, TimeoutError) as exc:
        if cluster is not None:
            cluster.close()
        raise ParameterError(
            f"--scheduler {address!r}: cannot connect ({' '.join(str(exc).split())[:200]})"
        ) from None
    try:
        workers = n or len(client.scheduler_info().get("workers", {})) or 1
        chunk = _chunk(tasks, workers)
        futs = {}
        for k in range(0, len(tasks), chunk):
            part = list(tasks[k : k + chunk])
            args = (fn, part[0][1], [list(t[2]) for t in part])
            futs[client.submit(run_chunk, *args, retries=2, pure=False)] = part
        for f in as_completed(list(futs)):
            try:
                rs = f.result()
            except Exception as exc:  # the worker died more often than retried
                rs = [_died(f"the Dask task failed: {type(exc).__name__}: {exc}"[:300])] * len(
                    futs[f]
                )
            for t, r in zip(futs[f], rs, strict=True):
                yield t[0], r
    finally:
        with contextlib.suppress(Exception):
            client.close()
        if cluster is not None:
            with contextlib.suppress(Exception):
                cluster.close()


class Progress:
    """A progress bar with ETA on stderr: tqdm where installed, else a line every N points."""

    def __init__(self, total: int, quiet: bool) -> None:
        self.total, self.done, self.quiet = total, 0, quiet or total == 0
        self.t0 = self.shown = time.monotonic()
        self.bar = None
        self.every = max(1, total // 20)
        if not self.quiet:
            try:
                from tqdm import tqdm
            except ImportError:
                return
            self.bar = tqdm(total=total, desc=PROG, unit="pt", file=sys.stderr)

    def update(self) -> None:
        """One more point done."""
        self.done += 1
        if self.quiet:
            return
        if self.bar is not None:
            self.bar.update(1)
        elif (self.done % self.every == 0 and time.monotonic() - self.shown >= 1) or (
            self.done == self.total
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


def _count(text: str | None, option: str) -> int | None:
    if text is None:
        return None
    try:
        n = int(text)
    except ValueError:
        raise ParameterError(f"{option} must be a whole number >= 1, got {text!r}") from None
    if n < 1:
        raise ParameterError(f"{option} must be a whole number >= 1, got {text!r}")
    return n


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
        The points (:func:`plan`).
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
        The function of one point (default :func:`run_point`; picklable for the pools).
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
    old_rows: list[dict] = []
    if os.path.exists(out):
        try:
            cols, old_rows = read_table(out, fmt, plan_.columns)
        except Exception as exc:
            raise ParameterError(
                f"--out {out!r} exists but is not a sweep table ({type(exc).__name__}: "
                f"{' '.join(str(exc).split())[:200]}); choose another --out or remove it"
            ) from None
        dests = {a.dest for a in verb_parser(plan_.verb)._actions if a.option_strings}
        have = list(itertools.takewhile(lambda c: c in dests, cols))  # the file's inputs
        if old_rows and (tuple(have) != plan_.columns or STATUS not in cols):
            raise ParameterError(
                f"--out {out!r} holds a sweep over ({', '.join(have)}), not over "
                f"({', '.join(plan_.columns)}); choose another --out or remove it"
            )
    old = {tuple(input_key(c, r[c]) for c in plan_.columns): r for r in old_rows}
    keys = [p.key for p in plan_.points]
    in_grid = set(keys)
    extra = [r for k, r in old.items() if k not in in_grid]
    tasks = [
        (i, plan_.verb, p.argv)
        for i, (p, k) in enumerate(zip(plan_.points, keys, strict=True))
        if k not in old
    ]
    results: dict[int, dict] = {}

    def rows() -> list[dict]:
        out_rows = list(extra)
        for i, k in enumerate(keys):
            if i in results:
                out_rows.append(results[i])
            elif k in old:
                out_rows.append(old[k])
        return out_rows

    n = workers or os.cpu_count() or 1
    if backend == "processes" and (n == 1 or len(tasks) <= 1):
        backend = "serial"
    runner: Iterator[tuple[int, dict]]
    if backend == "serial":
        runner = run_serial(tasks, fn)
    elif backend == "processes":
        runner = run_processes(tasks, fn, min(n, len(tasks)))
    else:
        runner = run_dask(tasks, fn, scheduler, None if scheduler else n)
    batch = batch or min(100, max(1, len(tasks) // 20))
    progress = Progress(len(tasks), quiet)
    written, last, cost = 0, time.monotonic(), 0.0

    def flush() -> None:
        nonlocal written, last, cost
        t = time.monotonic()
        write_table(out, fmt, plan_, rows())
        written, last = len(results), time.monotonic()
        cost = last - t

    try:
        for i, r in runner:
            if i in results:  # never counted twice
                continue
            results[i] = row_of(plan_, plan_.points[i], r)
            progress.update()
            since = time.monotonic() - last
            # a batch, but no more than a tenth of the time rewriting the file
            if (len(results) - written >= batch and since >= 10 * cost) or since > MAX_UNSAVED:
                flush()
    finally:
        progress.close()
        if len(results) > written or not os.path.exists(out):
            flush()
    ok = sum(1 for r in results.values() if r[STATUS] == "ok")
    return {
        "points": len(plan_.points),
        "skipped": len(plan_.points) - len(tasks),
        "run": len(results),
        "ok": ok,
        "error": len(results) - ok,
    }


# -- the map --------------------------------------------------------------------------------


def plot_map(path: str, plan_: Plan, out: str, value: str) -> None:
    """Draw ``value`` over the swept options: lines for one, a heat map for two."""
    fmt = out.rsplit(".", 1)[-1].lower()
    _, rows = read_table(out, fmt, plan_.columns)
    keys = {p.key for p in plan_.points}
    rows = [r for r in rows if tuple(input_key(c, r[c]) for c in plan_.columns) in keys]
    if rows and value not in rows[0]:
        raise ParameterError(
            f"--plot-value {value!r} is not a key of {plan_.verb.name} --json (the table "
            "is written; draw another key with --plot-value)"
        )

    def num(v: object) -> float:
        if isinstance(v, bool) or not isinstance(v, int | float):
            return math.nan
        return float(v)

    # a Figure on the Agg canvas, not pyplot: the caller's backend (a notebook's inline
    # one) is left as it is
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from wormsym.app.motion import write_atomic

    fig = Figure(figsize=(6.4, 4.8), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    if len(plan_.swept) == 1:
        x = plan_.swept[0]
        xs = [float(parse_number(x, r[x])) for r in rows]
        order = np.argsort(xs)
        ys = np.array([num(r[value]) for r in rows])[order]
        ax.plot(np.array(xs)[order], ys, "o-", ms=3)
        ax.set_xlabel(f"{x} (nondimensional)")
        ax.set_ylabel(value)
    else:
        xn, yn = plan_.swept
        xv = sorted({float(parse_number(xn, r[xn])) for r in rows})
        yv = sorted({float(parse_number(yn, r[yn])) for r in rows})
        grid = np.full((len(yv), len(xv)), np.nan)
        for r in rows:
            i = yv.index(float(parse_number(yn, r[yn])))
            j = xv.index(float(parse_number(xn, r[xn])))
            grid[i, j] = num(r[value])
        mesh = ax.pcolormesh(xv, yv, np.ma.masked_invalid(grid), shading="nearest")
        fig.colorbar(mesh, ax=ax, label=value)
        ax.set_xlabel(f"{xn} (nondimensional)")
        ax.set_ylabel(f"{yn} (nondimensional)")
    ax.set_title(f"wormsym sweep {plan_.verb.name}: {value} (blank: no value at that point)")

    def write(tmp: str) -> None:
        fig.savefig(tmp, format=path.rsplit(".", 1)[-1].lower())

    write_atomic(path, write)


# -- the command ----------------------------------------------------------------------------


def run(ns: argparse.Namespace, verb: Verb, verb_args: Sequence[str]) -> int:
    """Run ``wormsym sweep``; ParameterError propagates (one line, exit 2).

    ``ns`` holds the sweep's own options (parsed by the CLI), ``verb_args`` the verb's.
    """
    from wormsym.app.motion import check_output

    if ns.out is None:
        raise ParameterError("--out FILE is required (.csv or .parquet)")
    fmt = check_output(ns.out, "--out", ("csv", "parquet"))
    workers = _count(ns.workers, "--workers")
    dask_local = _count(ns.dask_local, "--dask-local")
    if ns.dask and workers is None:
        raise ParameterError("--dask needs --workers N (or give --dask-local N)")
    if ns.scheduler is not None and (dask_local or ns.dask or workers):
        raise ParameterError("--scheduler runs on that cluster: not with --workers/--dask-local")
    if dask_local and workers:
        raise ParameterError("give --dask-local N or --workers N --dask, not both")
    backend = "processes"
    if ns.scheduler is not None or dask_local or ns.dask:
        import importlib.util

        if importlib.util.find_spec("distributed") is None:
            raise ParameterError(
                "Dask needs dask.distributed, which is not installed "
                "(pip install 'wormsym[cluster]', or run on local processes)"
            )
        backend = "dask"
        workers = dask_local or workers
    p = plan(verb, verb_args, ns.points)
    value = ns.plot_value or PLOT_VALUE[verb.name]
    if ns.plot is not None:
        check_output(ns.plot, "--plot", ("png", "svg", "pdf"))
        if os.path.realpath(ns.plot) == os.path.realpath(ns.out):
            raise ParameterError("--plot and --out name the same file")
        if len(p.swept) not in (1, 2):
            raise ParameterError(
                f"--plot draws one or two swept options, this sweep varies {len(p.swept)}"
                + (f" ({', '.join(p.swept)})" if p.swept else "")
            )
    elif ns.plot_value is not None:
        raise ParameterError("--plot-value needs --plot")
    del fmt
    counts = sweep(
        p, ns.out, backend=backend, workers=workers, scheduler=ns.scheduler, quiet=ns.quiet
    )
    print(ns.out)
    if ns.plot is not None:
        plot_map(ns.plot, p, ns.out, value)
        print(ns.plot)
    if not ns.quiet:
        print(
            f"{PROG}: {counts['points']} points: {counts['run']} run ({counts['ok']} ok, "
            f"{counts['error']} error), {counts['skipped']} already in {ns.out}",
            file=sys.stderr,
        )
    return 0
