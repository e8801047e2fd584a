"""The points of a sweep: typed grids and lists of a verb's numeric inputs, and one point's run.

A sweep runs one verb (:class:`Verb`: its name, its typed request of :mod:`wormsym.verbs`,
its ``--json`` function) over points. :func:`plan` makes the points from ranges
``START:STOP:STEP`` (the stop included, within a relative tolerance), lists ``A,B,C`` or
numbers, or from the rows of a CSV file (:func:`read_points_file`): a :class:`Plan`,
whose points are made on demand (:class:`Grid`, :class:`ValueRange`), so a grid of 10**6
points costs nothing before its first point runs. :func:`run_point` runs one point in
this process, ``dataclasses.replace(verb.request, L=...)``, and :func:`row_of` makes its
row of the table. The table is :mod:`wormsym.verbs.sweep_table`'s, the processes and
clusters :mod:`wormsym.verbs.sweep_backends`', the whole run :func:`wormsym.verbs.sweep.sweep`.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import os
import stat
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction

from wormsym.model.params import CONSTANT_NAMES, GAIT_NAMES, ParameterError, parse_number

#: the options of each verb that take a range or a list
NUMERIC: dict[str, tuple[str, ...]] = {
    "evaluate": GAIT_NAMES,
    "simulate": (*GAIT_NAMES, "rtol"),
    "optimize": CONSTANT_NAMES,
    # ``sweep simulate --model FILE``: the numbers of a model's simulation
    "simulate-model": ("periods", "rtol", "digits"),
}
#: the columns of the sweep itself, after the verb's keys
STATUS, ERROR = "status", "error"
#: a range's stop is included when the step count misses an integer by at most this
RANGE_RTOL = Fraction(1, 10**9)
#: at most this many points in a grid (a typo such as ``0:1e6:1e-3`` is refused before any work)
MAX_POINTS = 10_000_000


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


def _values(option: str, spec: object) -> tuple[Sequence[Fraction], bool]:
    """The values of one field given to :func:`plan`; whether it is an axis (not one number)."""
    if isinstance(spec, str):
        return parse_values(option, spec), ":" in spec or "," in spec
    if not isinstance(spec, Sequence) or not spec:
        raise ParameterError(f"{option}: give a text or a non-empty sequence of numbers")
    values = [parse_number(option, x) if isinstance(x, str) else _exact(option, x) for x in spec]
    for v in values:  # every value as the verb will read it (the range of a double)
        parse_number(option, number_text(v))
    return values, True


def _exact(option: str, x: object) -> Fraction:
    if isinstance(x, bool) or not isinstance(x, int | float | Fraction):
        raise ParameterError(f"{option}: {x!r} is not a number")
    if isinstance(x, float) and not math.isfinite(x):
        raise ParameterError(f"{option}: {x!r} is not finite")
    return Fraction(x)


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
        return dict(self.options).get(dest, option_name(dest))

    @classmethod
    def of(cls, name: str, request: object, json: Callable[[object], dict]) -> Verb:
        """The verb ``name`` with ``request``, each field under its option ``--field-name``."""
        fields = dataclasses.fields(request)  # type: ignore[arg-type]
        return cls(name, request, json, tuple((f.name, option_name(f.name)) for f in fields))


def option_name(dest: str) -> str:
    """The command line's option of a request's field: ``f_bw`` is ``--f-bw``."""
    return "--" + dest.replace("_", "-")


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
    given: dict[str, str | Sequence[Fraction | int | float | str]],
    flags: dict[str, str] | None = None,
    points_file: str | None = None,
) -> Plan:
    """The points of the sweep: the verb's numeric options (ranges, lists) and its flags.

    ``given`` maps each numeric field given to its text (``"31:33:0.5"``, ``"2,2.1"``,
    ``"9/4"``) or to a sequence of its values (numbers, or their texts; floats taken
    exactly), ``flags`` each other field given to its value's text (an input column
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
    given_v = {d: (opt_of[d], *_values(opt_of[d], spec)) for d, spec in given.items()}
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
