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

import contextlib
import csv
import dataclasses
import itertools
import json
import math
import os
import stat
import sys
import time
import warnings
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction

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
        "--evaluations",
        "--animate",
        "--trajectory",
        "--dt",
        "--positions",
    ),
}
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
#: seconds a connection to ``--scheduler`` may take before the sweep gives up (exit 2)
CONNECT_TIMEOUT = 10.0
#: the schemes of a Dask scheduler's address (``HOST:PORT`` alone is ``tcp://``)
SCHEMES = ("tcp", "tls", "ws", "wss")
#: at most this many tasks in flight a worker (the rest are generated as they are needed)
IN_FLIGHT = 4
#: the sidecar of a CSV table: its identity (a Parquet table keeps it in its schema metadata)
SIDECAR = ".sweep.json"
#: the key of a Parquet table's identity in its schema metadata
META_KEY = b"wormsym.sweep"
#: the identity format (a table of another format is refused). 2: the routes renamed
#: (``--route rational|double|ivp``; the two-block default ``exact`` is ``double``)
IDENTITY_FORMAT = "wormsym-sweep/2"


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


class ValueRange(Sequence[Fraction]):
    """The values ``start + k * step`` of a range, made on demand.

    A range of 10**6 values costs nothing until its values are used; the last one is the
    stop when within the tolerance of it. Equal to a list of the same values.
    """

    def __init__(self, start: Fraction, step: Fraction, n: int, stop: Fraction | None) -> None:
        self.start, self.step, self.n, self.stop = start, step, n, stop

    def __len__(self) -> int:
        return self.n + 1

    def __getitem__(self, k):  # type: ignore[override]
        if isinstance(k, slice):
            return [self[i] for i in range(*k.indices(len(self)))]
        if k < 0:
            k += len(self)
        if not 0 <= k <= self.n:
            raise IndexError(k)
        if k == self.n and self.stop is not None:
            return self.stop
        return self.start + k * self.step

    def __iter__(self) -> Iterator[Fraction]:
        return (self[k] for k in range(self.n + 1))

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Sequence):
            return len(other) == len(self) and all(a == b for a, b in zip(self, other, strict=True))
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]

    def near(self, x: Fraction) -> list[int]:
        """The indices of the values next to ``x`` (at most three)."""
        k = math.floor((x - self.start) / self.step)
        return [i for i in (k - 1, k, k + 1, k + 2) if 0 <= i <= self.n]


def parse_values(option: str, spec: str) -> Sequence[Fraction]:
    """The values of one option: ``START:STOP:STEP`` (stop included), ``A,B,...`` or one.

    A range is a :class:`ValueRange`: its values are made as they are used, so a range of
    a million values is checked (its ends and the values next to zero) at once.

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
        last = start + n * step
        snap = stop if n > 0 and abs(last - stop) <= RANGE_RTOL * abs(step) else None
        values: Sequence[Fraction] = ValueRange(start, step, n, snap)
        # the ends and the values next to zero stand for all (the values are monotonic)
        check = {0, n, *values.near(Fraction(0))}  # type: ignore[attr-defined]
    else:
        items = text.split(",")
        if any(not s.strip() for s in items):
            raise ParameterError(f"{option} {spec!r}: an empty item in the list")
        values = [parse_number(option, s) for s in items]
        check = set(range(len(values)))
    for k in sorted(check):  # every value as the verb will read it (the range of a double)
        parse_number(option, number_text(values[k]))
    return values


def _distinct_as_doubles(values: Sequence[Fraction]) -> bool:
    """Whether no two values are the same double."""
    if isinstance(values, ValueRange):
        top = max(abs(float(values[0])), abs(float(values[-1])))
        if abs(values.step) > 4 * math.ulp(top):  # a step of several ulps: distinct
            return True
        prev = None
        for v in values:  # a step of an ulp or less (monotonic: neighbours suffice)
            x = float(v)
            if x == prev:
                return False
            prev = x
        return True
    keys = [float(v) for v in values]
    return len(set(keys)) == len(keys)


@dataclass(frozen=True)
class Point:
    """One point of a sweep: its inputs (option -> text) and its key."""

    inputs: tuple[tuple[str, str], ...]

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
    """A parsed sweep: the verb, its input columns, the points and the swept options.

    ``points`` is a :class:`Grid` (made on demand) or the list of ``--points``' rows;
    ``grid`` names the options given as a range or a list (or as columns of ``--points``),
    ``swept`` those that take more than one value; ``index_of`` maps a row's input key to
    its point's index (None: not a point of this sweep).
    """

    verb: Verb
    columns: tuple[str, ...]
    points: Sequence[Point]
    swept: tuple[str, ...]
    grid: tuple[str, ...] = ()
    index_of: Callable[[tuple[str, ...]], int | None] = lambda key: None


class Grid(Sequence[Point]):
    """The points of a grid, made as they are used (the first option outermost).

    A grid of 10**6 points costs nothing before its first point runs.
    """

    def __init__(
        self,
        names: Sequence[str],
        lists: Sequence[Sequence[Fraction]],
        make: Callable[[dict[str, Fraction]], Point],
    ) -> None:
        self.names, self.lists, self.make = tuple(names), tuple(lists), make
        self.n = math.prod(len(v) for v in self.lists)

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, i):  # type: ignore[override]
        if isinstance(i, slice):
            return [self[k] for k in range(*i.indices(self.n))]
        if i < 0:
            i += self.n
        if not 0 <= i < self.n:
            raise IndexError(i)
        vals = []
        for v in reversed(self.lists):
            i, d = divmod(i, len(v))
            vals.append(v[d])
        return self.make(dict(zip(self.names, reversed(vals), strict=True)))

    def __iter__(self) -> Iterator[Point]:
        if self.n == 0:
            return
        idx = [0] * len(self.lists)
        current = [v[0] for v in self.lists]
        while True:
            yield self.make(dict(zip(self.names, current, strict=True)))
            j = len(idx) - 1
            while j >= 0:
                idx[j] += 1
                if idx[j] < len(self.lists[j]):
                    current[j] = self.lists[j][idx[j]]
                    break
                idx[j] = 0
                current[j] = self.lists[j][0]
                j -= 1
            if j < 0:
                return

    def axis_index(self, j: int, key: str) -> int | None:
        """The index of the value of option ``j`` whose key is ``key`` (None: none)."""
        values = self.lists[j]
        try:
            x = Fraction(float(key))
        except (ValueError, OverflowError):
            return None
        ks = values.near(x) if isinstance(values, ValueRange) else range(len(values))
        for k in ks:
            if repr(float(values[k])) == key:
                return k
        return None


@dataclass(frozen=True)
class Verb:
    """A verb a sweep runs: its name, its typed request, its ``--json`` function, options.

    ``request`` is the verb's request dataclass (:mod:`wormsym.verbs`) with the fixed
    options; a point is ``dataclasses.replace(request, **numbers)``, and ``json`` (a
    module-level function of :mod:`wormsym.verbs`, so a :class:`Verb` pickles to the
    processes and Dask workers) computes its ``--json`` object. ``options`` pairs each
    field of the request with its option (``("L", "--L")``), in the columns' order.
    """

    name: str
    request: object
    json: Callable[[object], dict]
    options: tuple[tuple[str, str], ...]

    def option(self, dest: str) -> str:
        """The option of the request's field ``dest``."""
        return dict(self.options).get(dest, "--" + dest.replace("_", "-"))


def _open_regular(path: str, option: str):
    """Open ``path`` for reading as text: a regular file only, never blocking.

    A FIFO, a device or a folder is refused before anything is read (the file is opened
    with ``O_NONBLOCK``, so a FIFO without a writer cannot block, then checked).
    """
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as exc:
        raise ParameterError(f"{option} {path!r}: cannot read ({exc.strerror or exc})") from None
    mode = os.fstat(fd).st_mode
    if not stat.S_ISREG(mode):
        os.close(fd)
        kind = (
            "a folder"
            if stat.S_ISDIR(mode)
            else "a FIFO"
            if stat.S_ISFIFO(mode)
            else "a device"
            if stat.S_ISCHR(mode) or stat.S_ISBLK(mode)
            else "a socket"
            if stat.S_ISSOCK(mode)
            else "not a regular file"
        )
        raise ParameterError(f"{option} {path!r} is {kind}; give a regular file")
    if hasattr(os, "set_blocking"):
        os.set_blocking(fd, True)
    return open(fd, newline="", encoding="utf-8")


def read_points_file(path: str, verb: str) -> tuple[list[str], list[list[str]]]:
    """The columns (option dests) and rows of ``--points FILE.csv`` (a regular file)."""
    fh = _open_regular(path, "--points")
    try:
        with fh:
            rows = []
            for r in csv.reader(fh):
                rows.append(r)
                if len(rows) > MAX_POINTS + 1:
                    raise ParameterError(f"--points {path!r}: more than {MAX_POINTS} rows")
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


def plan(
    verb: Verb,
    given: dict[str, str],
    flags: dict[str, str] | None = None,
    points_file: str | None = None,
) -> Plan:
    """The points of the sweep: the verb's numeric options (ranges, lists) and its flags.

    ``given`` maps each numeric field given to its text (``"31:33:0.5"``, ``"2,2.1"``,
    ``"9/4"``), ``flags`` each other field given to its value's text (an input column
    too). The points of a grid are made as they are used (:class:`Grid`): planning a grid
    of 10**6 points takes no longer than one of ten.

    Raises
    ------
    ParameterError
        A bad range or list, or a bad ``--points`` file.
    """
    numeric = NUMERIC[verb.name]
    opt_of = {d: verb.option(d) for d in (*numeric, *(flags or {}))}
    fixed_text = dict(flags or {})
    given_v = {d: (opt_of[d], parse_values(opt_of[d], spec), ":" in spec or "," in spec)
               for d, spec in given.items()}  # fmt: skip
    given = given_v  # type: ignore[assignment]
    file_cols: list[str] = []
    file_rows: list[list[str]] = []
    if points_file is not None:
        file_cols, file_rows = read_points_file(points_file, verb.name)
        for n in file_cols:
            if n in given:
                raise ParameterError(
                    f"{given[n][0]} is given both as an option and as a column of --points"
                )
        for opt, vals, _ in given.values():
            if len(vals) > 1:
                raise ParameterError(f"{opt}: a range or list with --points (give one value)")
    order = [d for d, _ in verb.options]
    cols = tuple(d for d in order if d in given or d in fixed_text or d in file_cols)

    def point(numbers: dict[str, str]) -> Point:
        return Point(tuple((d, numbers[d] if d in numbers else fixed_text[d]) for d in cols))

    points: Sequence[Point]
    if points_file is not None:
        fixed = {d: number_text(vals[0]) for d, (_, vals, _) in given.items()}
        plist = []
        for r in file_rows:
            row = dict(fixed)
            for n, c in zip(file_cols, r, strict=True):
                row[n] = number_text(parse_number(opt_of[n], c.strip()))
            plist.append(point(row))
        keys = [p.key for p in plist]
        if len(set(keys)) != len(keys):
            raise ParameterError("a point appears twice (equal inputs as doubles)")
        where = {k: i for i, k in enumerate(keys)}
        swept = tuple(
            d for d in cols if d in file_cols and len({input_key(d, p) for p in _col(plist, d)}) > 1
        )
        points, grid, index_of = plist, tuple(file_cols), where.get
    else:
        names = [d for d in cols if d in given]
        lists = [given[d][1] for d in names]
        n = math.prod(len(v) for v in lists)
        if n > MAX_POINTS:
            raise ParameterError(f"the grid has {n} points, more than {MAX_POINTS}")
        for d, v in zip(names, lists, strict=True):
            if not _distinct_as_doubles(v):
                raise ParameterError(
                    f"{given[d][0]}: a value appears twice (equal as doubles), so a point would"
                )
        g = Grid(names, lists, lambda nums: point({d: number_text(x) for d, x in nums.items()}))
        axis = {d: j for j, d in enumerate(names)}
        strides = [math.prod(len(v) for v in lists[j + 1 :]) for j in range(len(lists))]
        fixed_keys = {d: input_key(d, fixed_text[d]) for d in fixed_text}

        def index_of(key: tuple[str, ...]) -> int | None:
            i = 0
            for d, k in zip(cols, key, strict=True):
                if d in axis:
                    j = axis[d]
                    kk = g.axis_index(j, k)
                    if kk is None:
                        return None
                    i += kk * strides[j]
                elif fixed_keys[d] != k:
                    return None
            return i

        points = g
        swept = tuple(d for d in names if len(given[d][1]) > 1)
        grid = tuple(d for d in names if given[d][2])
    return Plan(verb, cols, points, swept, grid, index_of)


def _col(points: Sequence[Point], name: str) -> list[str]:
    return [dict(p.inputs)[name] for p in points]


# -- one point ------------------------------------------------------------------------------


def run_point(verb: Verb, inputs: Sequence[tuple[str, str]]) -> dict[str, object]:
    """Run one point in this process: ``{"status": "ok", "json": {...}}`` or the error.

    The point is the verb's request with the point's numbers,
    ``dataclasses.replace(verb.request, L=...)``.

    A RuntimeWarning is an error, as in the CLI; any exception but an interrupt becomes
    ``{"status": "error", "error": one line}``.
    """
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            numeric = NUMERIC[verb.name]
            numbers = {d: parse_number(verb.option(d), t) for d, t in inputs if d in numeric}
            out = verb.json(dataclasses.replace(verb.request, **numbers))  # type: ignore[type-var]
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


# -- the table's identity ---------------------------------------------------------------------


def _version() -> str:
    import wormsym

    return str(wormsym.__version__)


def _norm(dest: str, value: object, numeric: Sequence[str]) -> object:
    """A namespace value in canonical, JSON-able form (numbers as the nearest double)."""
    if value is None or isinstance(value, bool):
        return value
    if isinstance(value, int | float | Fraction):
        return repr(float(value))
    if isinstance(value, str):
        return input_key(dest, value) if dest in numeric else value
    if isinstance(value, list | tuple):
        return [_norm(dest, v, numeric) for v in value]
    return str(value)


def identity(plan_: Plan) -> dict[str, object]:
    """What makes the table: verb, route, constants, the other options, grid, version.

    The verb's request at the first point, without the options the grid varies (their
    values may change from one run to the next: the rows of both grids are kept), in
    canonical form: ``1/10`` and ``0.1`` one number, and an option left at its default is
    that default.
    """
    verb = plan_.verb
    numeric = NUMERIC[verb.name]
    constants: dict[str, object] = {}
    options: dict[str, object] = {}
    route = None
    if len(plan_.points):
        first = dict(plan_.points[0].inputs)
        for f in dataclasses.fields(verb.request):  # type: ignore[arg-type]
            d = f.name
            if d in plan_.grid:
                continue
            v = first.get(d) if d in numeric else getattr(verb.request, d)
            v = _norm(d, v, numeric)
            if d == "route":
                route = v
            elif d in CONSTANTS:
                constants[d] = v
            else:
                options[d] = v
    return {
        "format": IDENTITY_FORMAT,
        "verb": verb.name,
        "wormsym": _version(),
        "route": route,
        "constants": constants,
        "options": options,
        "grid": list(plan_.grid),
        "columns": list(plan_.columns),
    }


def read_identity(path: str, fmt: str) -> dict | None:
    """The identity of an existing table (None: it has none, an older version made it)."""
    if fmt == "parquet":
        import pyarrow.parquet as pq

        meta = pq.read_schema(path).metadata or {}
        text = meta.get(META_KEY)
        if text is None:
            return None
    else:
        side = path + SIDECAR
        if not os.path.exists(side):
            return None
        with _open_regular(side, "--out") as fh:
            text = fh.read(1 << 20)
    try:
        ident = json.loads(text)
    except (ValueError, UnicodeDecodeError):
        return {}
    return ident if isinstance(ident, dict) else {}


def _option_text(verb: Verb, dest: str, value: object) -> str:
    opt = verb.option(dest)
    if value is True:
        return opt
    if value is False or value is None:
        return f"no {opt}"
    if isinstance(value, list):
        return f"{opt} {' '.join(map(str, value))}"
    return f"{opt} {value}"


def identity_difference(verb: Verb, old: dict | None, new: dict) -> str | None:
    """The first difference between two identities, as ``was made X, not Y``; None: equal."""
    if old is None:
        return "was made by an older wormsym (it has no sweep identity)"
    if old.get("format") != new["format"]:
        return f"is not a {new['format']} table (its identity is {old.get('format')!r})"
    if old.get("verb") != new["verb"]:
        return f"was made by {old.get('verb')!r}, not {new['verb']!r}"
    if old.get("wormsym") != new["wormsym"]:
        return f"was made by wormsym {old.get('wormsym')}, not {new['wormsym']}"
    if old.get("route") != new["route"]:
        return (
            f"was made with {_option_text(verb, 'route', old.get('route'))}, "
            f"not {_option_text(verb, 'route', new['route'])}"
        )
    if list(old.get("grid") or []) != new["grid"]:
        return (
            f"was made with a grid over ({', '.join(map(str, old.get('grid') or []))}), "
            f"not ({', '.join(new['grid'])})"
        )
    for field in ("constants", "options"):
        a, b = old.get(field) or {}, new[field]
        for d in dict.fromkeys([*b, *a]):  # type: ignore[list-item]
            if a.get(d) != b.get(d):  # type: ignore[union-attr]
                return (
                    f"was made with {_option_text(verb, d, a.get(d))}, "  # type: ignore[union-attr]
                    f"not {_option_text(verb, d, b.get(d))}"
                )
    for field, what in (("columns", "the inputs"),):
        if list(old.get(field) or []) != new[field]:
            return (
                f"was made with {what} ({', '.join(map(str, old.get(field) or []))}), "
                f"not ({', '.join(new[field])})"
            )
    return None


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


def write_table(
    path: str, fmt: str, plan_: Plan, rows: Sequence[dict], ident: dict | None = None
) -> None:
    """Write the rows and the identity, all or nothing (the one writer).

    The identity (:func:`identity`) is the Parquet table's schema metadata, or the CSV
    table's sidecar ``FILE.csv.sweep.json``, renamed into place before the table in one
    :class:`~wormsym.app.outdir.OutputTransaction`.
    """
    from wormsym.app.outdir import OutputTransaction

    ident = identity(plan_) if ident is None else ident
    meta = json.dumps(ident, sort_keys=True)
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
            table = pa.Table.from_arrays(arrays, names=cols)
            pq.write_table(table.replace_schema_metadata({META_KEY: meta.encode()}), tmp)
            return
        with open(tmp, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(cols)
            for r in rows:
                w.writerow([_cell(r.get(c)) for c in cols])

    with OutputTransaction(what="--out") as tx:
        if fmt != "parquet":
            tx.write(path + SIDECAR, meta + "\n")
        tx.write(path, write)


# -- running the points ---------------------------------------------------------------------

Task = tuple[int, Verb, tuple[tuple[str, str], ...]]
PointFn = Callable[[Verb, Sequence[tuple[str, str]]], dict]


def _died(what: str) -> dict[str, object]:
    return {STATUS: ERROR, ERROR: what}


def run_serial(tasks: Iterable[Task], fn: PointFn) -> Iterator[tuple[int, dict]]:
    """Each point in this process, in order."""
    for i, verb, argv in tasks:
        yield i, fn(verb, argv)


def _chunk(count: int, verb: str, workers: int) -> int:
    """Points a task: at least 8 tasks a worker, at most :data:`CHUNK` of the verb."""
    if count <= 0:
        return 1
    return max(1, min(CHUNK.get(verb, 1), count // (8 * workers)))


def run_chunk(fn: PointFn, verb: Verb, points: Sequence[Sequence[tuple[str, str]]]) -> list:
    """Several points in one task (fewer round trips to the pool for fast points)."""
    return [fn(verb, inputs) for inputs in points]


def _watch_parent(ppid: int) -> None:
    while True:
        time.sleep(0.25)
        if os.getppid() != ppid:
            os._exit(1)


def worker_init() -> None:
    """Set up a worker process: the parent alone handles Ctrl-C, and its death ends it.

    SIGINT is ignored (a terminal's Ctrl-C reaches the whole process group: the parent
    stops the workers), SIGTERM is the default again (not the parent's handler, inherited
    by fork), and the worker exits when its parent dies: ``PR_SET_PDEATHSIG`` on Linux,
    and on every system a thread that sees the parent change.
    """
    import signal
    import threading

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    ppid = os.getppid()
    if sys.platform.startswith("linux"):
        with contextlib.suppress(Exception):
            import ctypes

            ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGKILL))  # PR_SET_PDEATHSIG
    if os.getppid() != ppid:  # pragma: no cover (the parent died meanwhile)
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(ppid,), daemon=True).start()


def _kill_pool(ex) -> None:
    """Stop a process pool now: its processes killed, not awaited, and reaped."""
    procs = list((getattr(ex, "_processes", None) or {}).values())
    for p in procs:
        with contextlib.suppress(Exception):
            p.kill()
    with contextlib.suppress(Exception):
        ex.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        with contextlib.suppress(Exception):
            p.join(5)


def _pool(n: int):
    import concurrent.futures as cf

    return cf.ProcessPoolExecutor(max_workers=n, initializer=worker_init)


def _pool_pass(
    it: Iterator[Task], fn: PointFn, n: int, chunk: int, lost: list[Task]
) -> Iterator[tuple[int, dict]]:
    """Run tasks from ``it`` on a pool of ``n`` until ``it`` is empty or the pool breaks.

    The tasks a broken pool held are appended to ``lost``. Returns whether it broke.
    """
    import concurrent.futures as cf
    from concurrent.futures.process import BrokenProcessPool

    ex = _pool(n)
    clean = False
    try:
        pending: dict = {}
        broken = False

        def fill() -> bool:
            while len(pending) < IN_FLIGHT * n:
                part = list(itertools.islice(it, chunk))
                if not part:
                    return True
                try:
                    f = ex.submit(run_chunk, fn, part[0][1], [t[2] for t in part])
                except BrokenProcessPool:
                    lost.extend(part)
                    return False
                pending[f] = part
            return True

        broken = not fill()
        while pending and not broken:
            done, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
            for f in done:
                part = pending.pop(f)
                try:
                    rs = f.result()
                except BrokenProcessPool:
                    lost.extend(part)
                    broken = True
                    continue
                for t, r in zip(part, rs, strict=True):
                    yield t[0], r
            if not broken:
                broken = not fill()
        for part in pending.values():
            lost.extend(part)
        clean = not broken
        return broken
    finally:
        if clean:
            ex.shutdown(wait=True)
        else:  # broken, Ctrl-C, SIGTERM, or the caller stopped: nothing is awaited
            _kill_pool(ex)


def run_processes(
    tasks: Iterable[Task], fn: PointFn, n: int, chunk: int | None = None, count: int = 0
) -> Iterator[tuple[int, dict]]:
    """The points on ``n`` local processes, ``chunk`` points a task.

    At most :data:`IN_FLIGHT` tasks a process are submitted at a time (the tasks are
    taken from ``tasks`` as they are needed). The points lost with a broken pool run
    again, one at a time in a fresh process (a point that kills its process also then
    gets an error row), and the rest on a fresh pool. The default ``chunk`` gives each
    process at least 8 tasks (of ``count``), of at most :data:`CHUNK` points. On Ctrl-C,
    SIGTERM (:class:`KeyboardInterrupt`) or when the caller stops, the processes are
    killed at once: their running points are not awaited.
    """
    from concurrent.futures.process import BrokenProcessPool

    it = iter(tasks)
    first = next(it, None)
    if first is None:
        return
    it = itertools.chain([first], it)
    chunk = chunk or _chunk(count, first[1].name, n)
    while True:
        lost: list[Task] = []
        broke = yield from _pool_pass(it, fn, n, chunk, lost)
        ex = None
        try:
            for i, verb, argv in sorted(lost, key=lambda t: t[0]):
                if ex is None:
                    ex = _pool(1)
                try:
                    r = ex.submit(fn, verb, argv).result()
                except BrokenProcessPool:
                    _kill_pool(ex)
                    ex = None
                    r = _died("the worker process died on this point (also when run alone)")
                yield i, r
            if ex is not None:
                ex.shutdown(wait=True)
                ex = None
        finally:
            if ex is not None:
                _kill_pool(ex)
        if not broke:
            return


def check_scheduler(address: str) -> str:
    """A Dask scheduler's address, checked: ``[SCHEME://]HOST:PORT``.

    Raises
    ------
    ParameterError
        Empty, an unknown scheme (:data:`SCHEMES`), a malformed host (an IPv6 address in
        brackets, ``[::1]``), a port that is not a whole number 1..65535.
    """
    import ipaddress
    import re

    text = address.strip()
    what = f"--scheduler {address!r}"
    if not text:
        raise ParameterError(f"{what}: give an address such as tcp://HOST:8786")
    if len(text) > 300 or any(c.isspace() or not c.isprintable() for c in text):
        raise ParameterError(f"{what}: not an address (tcp://HOST:PORT)")
    scheme, sep, rest = text.partition("://")
    if not sep:
        scheme, rest = "tcp", text
    if scheme.lower() not in SCHEMES:
        raise ParameterError(f"{what}: unknown scheme {scheme!r} (one of {', '.join(SCHEMES)})")
    if rest.startswith("["):
        end = rest.find("]")
        if end < 0:
            raise ParameterError(f"{what}: an IPv6 address without its closing ']'")
        host, after = rest[1:end], rest[end + 1 :]
        try:
            ipaddress.IPv6Address(host)
        except ValueError:
            raise ParameterError(f"{what}: {host!r} is not an IPv6 address") from None
        if not after.startswith(":"):
            raise ParameterError(f"{what}: no port (tcp://[HOST]:PORT)")
        port = after[1:]
        shown = f"[{host}]"
    else:
        host, sep, port = rest.rpartition(":")
        if not sep or not host:
            raise ParameterError(f"{what}: no port (tcp://HOST:PORT)")
        label = r"(?!-)[A-Za-z0-9-]{1,63}(?<!-)"
        if len(host) > 253 or not re.fullmatch(rf"{label}(\.{label})*\.?", host):
            raise ParameterError(f"{what}: {host!r} is not a host name or an IPv4 address")
        shown = host
    if not (port.isascii() and port.isdigit() and len(port) <= 5 and 1 <= int(port) <= 65535):
        raise ParameterError(f"{what}: the port must be a whole number 1..65535, got {port!r}")
    return f"{scheme.lower()}://{shown}:{int(port)}"


@contextlib.contextmanager
def _children_ignore_sigint() -> Iterator[None]:
    """SIGINT ignored while the block starts processes: they inherit it through exec.

    (A blocked signal would not do: a spawned process starts with none blocked.) A Ctrl-C
    meanwhile is not seen; SIGTERM is, and the command line then ends every process
    below it.
    """
    import signal

    try:
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # pragma: no cover (not the main thread)
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _quiet_resource_tracker() -> None:
    """Start multiprocessing's resource tracker with its stderr on /dev/null.

    It only warns (semaphores "leaked" by workers killed on Ctrl-C, names unregistered
    twice when the workers are killed while they start): tracebacks that are no error of
    the sweep. Nothing is done if it runs already.
    """
    from multiprocessing import resource_tracker

    try:
        saved = os.dup(2)
    except OSError:  # pragma: no cover (no stderr)
        resource_tracker.ensure_running()
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        resource_tracker.ensure_running()
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


@contextlib.contextmanager
def _forkserver_workers() -> Iterator[None]:
    """Dask's local workers forked from a server that ignores SIGINT, from their birth.

    The server is started here with SIGINT ignored, which its children keep: a terminal's
    Ctrl-C, which reaches the whole process group, is then the parent's alone, at any
    moment, also while the cluster starts (spawned workers would take it while they import
    and print a traceback). Where the server already runs (a second cluster in one
    process) its children take the handlers it was started with.
    """
    import multiprocessing.forkserver

    import dask

    with dask.config.set({"distributed.worker.multiprocessing-method": "forkserver"}):
        from distributed.utils import get_mp_context

        get_mp_context()  # the server's preload (distributed and its packages)
        with _children_ignore_sigint():
            _quiet_resource_tracker()
            multiprocessing.forkserver.ensure_running()
        yield


@contextlib.contextmanager
def _stderr_held() -> Iterator[None]:
    """File descriptor 2 into a temporary file while a LocalCluster starts.

    Interrupted there (Ctrl-C, SIGTERM), the cluster's event-loop thread prints the
    tracebacks of nannies that could not finish starting ("Nanny failed to start"): no
    error of the sweep, and the command's one line must stay alone. So the start's output
    is held: on an interrupt the workers are ended (:func:`wormsym.app.interrupt.end_children`)
    and the held output dropped; otherwise (a start that succeeded or failed) it is
    written to the real stderr as it would have been.
    """
    import tempfile

    from wormsym.app.interrupt import end_children

    with contextlib.suppress(OSError, ValueError, AttributeError):
        sys.stderr.flush()
    try:
        saved = os.dup(2)
    except OSError:  # pragma: no cover (no stderr)
        yield
        return
    interrupted = False
    with tempfile.TemporaryFile() as held:
        os.dup2(held.fileno(), 2)
        try:
            yield
        except KeyboardInterrupt:
            interrupted = True
            end_children(grace=0.2)
            _settle(held.fileno())  # the loop thread's last words about the ended nannies
            raise
        finally:
            with contextlib.suppress(OSError, ValueError, AttributeError):
                sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
            if not interrupted:
                held.seek(0)
                text = held.read()
                if text:
                    with contextlib.suppress(OSError):
                        os.write(2, text)


#: the loggers a Dask run writes through (their handlers are held by ``_hold_logs``)
DASK_LOGGERS = ("distributed", "tornado", "bokeh")


def _hold_logs() -> Callable[[], None]:
    """Only CRITICAL records through the Dask loggers' handlers; returns the release.

    ``LocalCluster(silence_logs=...)`` quiets them only until the cluster closes; a cluster
    closed on Ctrl-C or SIGTERM then logs, from its event-loop thread, the comms its killed
    workers left ("Batched Comm Closed" with a traceback) after the command's one line.
    :func:`run_dask` releases the hold when its points are all done and keeps it when it
    ends early (an interrupt, an error, an abandoned iterator): the loop thread may still
    speak after the cluster's ``close`` returned.
    """
    import logging

    class _Critical(logging.Filter):
        def filter(self, record: logging.LogRecord) -> bool:
            return record.levelno >= logging.CRITICAL

    held = _Critical()
    # the Dask loggers' own handlers, and the asyncio logger itself (it has no handler of
    # its own: "Task exception was never retrieved" from a nanny that could not start
    # reaches stderr through logging's last resort)
    handlers = [h for name in DASK_LOGGERS for h in logging.getLogger(name).handlers]
    filtered = [*handlers, logging.getLogger("asyncio")]
    for h in filtered:
        h.addFilter(held)

    def release() -> None:
        for h in filtered:
            h.removeFilter(held)

    return release


#: seconds without a new byte after which the held output of an interrupted start counts
#: as complete, and the most ``_settle`` waits for that
SETTLE_QUIET, SETTLE_MOST = 0.3, 2.0


def _settle(fd: int) -> None:
    """Wait until nothing more is written to ``fd``.

    :data:`SETTLE_QUIET` s without a new byte, :data:`SETTLE_MOST` s at most (a fixed
    0.1 s let a loaded machine's late tracebacks through after the command's line).
    """
    size, quiet_since = -1, time.monotonic()
    end = quiet_since + SETTLE_MOST
    while (now := time.monotonic()) < end:
        try:
            new = os.fstat(fd).st_size
        except OSError:  # pragma: no cover
            return
        if new != size:
            size, quiet_since = new, now
        elif now - quiet_since >= SETTLE_QUIET:
            return
        time.sleep(0.05)


def _kill_cluster(cluster) -> None:
    """Close a LocalCluster now: its worker processes killed, not awaited."""
    pids = []
    for w in list(getattr(cluster, "workers", {}).values()):
        with contextlib.suppress(Exception):
            pids.append(w.process.process.pid)
    import signal

    for pid in pids:
        if pid:
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
    with contextlib.suppress(Exception):
        cluster.close(timeout=2)


def run_dask(
    tasks: Iterable[Task],
    fn: PointFn,
    address: str | None = None,
    n: int | None = None,
    count: int = 0,
) -> Iterator[tuple[int, dict]]:
    """The points on a Dask cluster (``address``), or on a LocalCluster of ``n`` workers.

    Each task (up to :data:`CHUNK` points, at least 8 tasks a worker) is retried twice if its
    worker dies; at most :data:`IN_FLIGHT` tasks a worker are submitted at a time. The
    local workers start with SIGINT ignored (a terminal's Ctrl-C is the parent's: it
    cancels the running tasks and kills the workers at once; while the cluster starts, a
    second or two, Ctrl-C is not seen, SIGTERM is). An address is given
    :data:`CONNECT_TIMEOUT` seconds to answer.
    """
    import logging

    it = iter(tasks)
    first = next(it, None)
    if first is None:
        return
    it = itertools.chain([first], it)
    if address is None:
        _quiet_resource_tracker()  # before dask is imported: it may start it
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = client = None
    pending: dict = {}
    finished = False
    stack = contextlib.ExitStack()
    release_logs = _hold_logs()
    try:
        if address is None:
            stack.enter_context(_forkserver_workers())
            with _stderr_held():
                cluster = LocalCluster(
                    n_workers=n,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                    # the scheduler's HTTP server (health checks) on a free loopback port:
                    # its default, 8787, warns "Port 8787 is already in use" on stderr
                    # wherever another cluster runs (two sweeps, two test processes)
                    scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
                    silence_logs=logging.CRITICAL,
                )
        try:
            client = Client(
                cluster if cluster is not None else address, timeout=f"{CONNECT_TIMEOUT}s"
            )
        except (OSError, TimeoutError) as exc:
            raise ParameterError(
                f"--scheduler {address!r}: cannot connect within {CONNECT_TIMEOUT:g} s "
                f"({' '.join(str(exc).split())[:200]})"
            ) from None
        workers = n or len(client.scheduler_info().get("workers", {})) or 1
        chunk = _chunk(count, first[1].name, workers)
        ac = as_completed()

        def fill() -> None:
            while len(pending) < IN_FLIGHT * workers:
                part = list(itertools.islice(it, chunk))
                if not part:
                    return
                args = (fn, part[0][1], [list(t[2]) for t in part])
                f = client.submit(run_chunk, *args, retries=2, pure=False)
                pending[f] = part
                ac.add(f)

        fill()
        for f in ac:
            part = pending.pop(f)
            try:
                rs = f.result()
            except Exception as exc:  # the worker died more often than retried
                rs = [_died(f"the Dask task failed: {type(exc).__name__}: {exc}"[:300])] * len(part)
            for t, r in zip(part, rs, strict=True):
                yield t[0], r
            fill()
        finished = True
    finally:
        if not finished and client is not None and pending:
            with contextlib.suppress(Exception):
                client.cancel(list(pending), force=True)
        if client is not None:
            with contextlib.suppress(Exception):
                client.close(timeout=2 if not finished else 10)
        if cluster is not None:
            if finished:
                with contextlib.suppress(Exception):
                    cluster.close()
            else:
                _kill_cluster(cluster)
        stack.close()
        if finished:
            release_logs()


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
    columns (:func:`identity`); a table without an identity (an older wormsym's) is
    refused too. The values of the gridded options may differ: the rows of both grids are
    kept.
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


# -- the map --------------------------------------------------------------------------------


#: how ``--plot`` names a ``--json`` key on its axis (others: the key itself)
QUANTITIES = {
    "P_u": "P_u (energy per distance)",
    "V": "V (speed)",
    "X": "X (distance per period)",
    "E": "E (excursion)",
    "E_min": "E_min (least attainable excursion)",
    "E_max": "E_max (greatest attainable excursion)",
    "gap": "gap to the proved bound",
    "seconds": "seconds",
}


def plot_map(path: str, plan_: Plan, out: str, value: str):
    """Draw ``value`` over the swept options: lines for one, a heat map for two.

    The axis names the quantity (:data:`QUANTITIES`; ``optimize``'s ``value`` as the
    problem's ``P_u`` or ``V``), the title the verb, its problem and every option held
    fixed; with one swept option and a ``bound`` column (``optimize``), the proved bound is
    drawn beside the value (gid ``bound``).

    Parameters
    ----------
    path : str
        The figure's file (its suffix picks the format).
    plan_ : Plan
        The sweep.
    out : str
        The table written by the sweep.
    value : str
        The ``--json`` key drawn.

    Returns
    -------
    matplotlib.figure.Figure
        The figure written.
    """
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

    from wormsym.app.outdir import write_file

    problems = sorted({str(r["problem"]) for r in rows if r.get("problem") is not None})
    quantity = QUANTITIES.get(value, value)
    if value in ("value", "bound") and len(problems) == 1:
        quantity = f"{value}: " + QUANTITIES["P_u" if problems[0] == "energy" else "V"]
    fixed = [c for c in plan_.columns if c not in plan_.swept and c != "problem"]
    held = [
        f"{c} = {rows[0][c]:g}" if isinstance(rows[0][c], float) else f"{c} = {rows[0][c]}"
        for c in fixed
        if rows and rows[0].get(c) is not None
    ]
    head = f"wormsym sweep {plan_.verb.name}" + (
        f" --problem {'/'.join(problems)}" if problems else ""
    )
    fig = Figure(figsize=(6.4, 4.8), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    if len(plan_.swept) == 1:
        x = plan_.swept[0]
        xs = [float(parse_number(x, r[x])) for r in rows]
        order = np.argsort(xs)
        ys = np.array([num(r[value]) for r in rows])[order]
        ax.plot(np.array(xs)[order], ys, "o-", ms=3, label=f"{value} (measured)")
        if value == "value" and rows and "bound" in rows[0]:
            bs = np.array([num(r["bound"]) for r in rows])[order]
            side = {"energy": "lower ", "speed": "upper "}.get(problems[0] if problems else "", "")
            (bl,) = ax.plot(np.array(xs)[order], bs, "k--", lw=1.2, label=f"proved {side}bound")
            bl.set_gid("bound")
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), borderaxespad=0, fontsize=8)
        ax.set_xlabel(f"{x} (nondimensional)")
        ax.set_ylabel(quantity)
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
        fig.colorbar(mesh, ax=ax, label=quantity)
        ax.set_xlabel(f"{xn} (nondimensional)")
        ax.set_ylabel(f"{yn} (nondimensional)")
    title = f"{head}: {value} over {' and '.join(plan_.swept)}"
    lines: list[str] = []
    for part in held:  # the held options, lines of at most about 80 characters
        if lines and len(lines[-1]) + len(part) < 80:
            lines[-1] += f", {part}"
        else:
            lines.append(part)
    title = "\n".join([title, *lines])
    ax.set_title(title + "\n(blank: no value at that point)", fontsize=9)

    def write(tmp: str) -> None:
        fig.savefig(tmp, format=path.rsplit(".", 1)[-1].lower())

    write_file(path, write, "--plot")
    return fig


# -- the command ----------------------------------------------------------------------------


def max_workers() -> int:
    """The most local processes or Dask workers a sweep starts: the cores it may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # pragma: no cover (not Linux)
        return max(1, os.cpu_count() or 1)


def check_out_path(path: str, option: str, formats: Sequence[str]) -> str:
    """An output file checked before any work; its format.

    :func:`wormsym.app.outputs.check_output` (the suffix, the name's length, the folder
    and its permissions, a target the writer refuses), then: an existing file that can
    be read (it is resumed), and for a CSV table its sidecar ``FILE.csv.sweep.json``: a
    name the file system takes and a target the writer accepts
    (:func:`wormsym.app.outdir.check_target`).

    Raises
    ------
    ParameterError
        The first condition violated.
    """
    from wormsym.app.outdir import check_name, check_target
    from wormsym.app.outputs import check_output

    fmt = check_output(path, option, formats)
    if os.path.exists(path) and not os.access(path, os.R_OK):
        raise ParameterError(f"{option} {path!r} exists but cannot be read (permissions)")
    if fmt == "csv" and option == "--out":
        side = path + SIDECAR
        check_name(os.path.basename(side), option, repr(side))
        check_target(side, option)
    return fmt


def _capped(n: int | None, option: str, quiet: bool) -> int | None:
    cap = max_workers()
    if n is None or n <= cap:
        return n
    print(f"{PROG}: {option} {n} capped at {cap} (the cores this process may use)", file=sys.stderr)
    return cap


@dataclass(frozen=True)
class SweepOptions:
    """The options of ``wormsym sweep`` itself (the CLI parses them; the verb's follow it)."""

    out: str | None = None
    points: str | None = None
    workers: str | None = None
    dask: bool = False
    dask_local: str | None = None
    scheduler: str | None = None
    plot: str | None = None
    plot_value: str | None = None
    quiet: bool = False


def run(ns: SweepOptions, make_plan: Callable[[str | None], Plan]) -> int:
    """Run ``wormsym sweep``; ParameterError propagates (one line, exit 2).

    ``ns`` holds the sweep's own options, ``make_plan(points_file)`` makes the plan of the
    verb's typed points (the CLI parses the verb's options once into its request).
    Everything is checked before any work: the outputs, the counts (capped at
    :func:`max_workers`, one line), the scheduler's address, ``--points`` (a regular
    file), the points and an existing table's identity.
    """
    if ns.out is None:
        raise ParameterError("--out FILE is required (.csv or .parquet)")
    check_out_path(ns.out, "--out", ("csv", "parquet"))
    workers = _count(ns.workers, "--workers")
    dask_local = _count(ns.dask_local, "--dask-local")
    scheduler = None if ns.scheduler is None else check_scheduler(ns.scheduler)
    if ns.dask and workers is None:
        raise ParameterError("--dask needs --workers N (or give --dask-local N)")
    if ns.scheduler is not None and (dask_local or ns.dask or workers):
        raise ParameterError("--scheduler runs on that cluster: not with --workers/--dask-local")
    if dask_local and workers:
        raise ParameterError("give --dask-local N or --workers N --dask, not both")
    if ns.plot is not None:
        check_out_path(ns.plot, "--plot", ("png", "svg", "pdf"))
        if os.path.realpath(ns.plot) == os.path.realpath(ns.out):
            raise ParameterError("--plot and --out name the same file")
    elif ns.plot_value is not None:
        raise ParameterError("--plot-value needs --plot")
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
    workers = _capped(workers, "--dask-local" if dask_local else "--workers", ns.quiet)
    p = make_plan(ns.points)
    value = ns.plot_value or PLOT_VALUE[p.verb.name]
    if ns.plot is not None and len(p.swept) not in (1, 2):
        raise ParameterError(
            f"--plot draws one or two swept options, this sweep varies {len(p.swept)}"
            + (f" ({', '.join(p.swept)})" if p.swept else "")
        )
    counts = sweep(p, ns.out, backend=backend, workers=workers, scheduler=scheduler, quiet=ns.quiet)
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
