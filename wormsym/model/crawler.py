"""Dry-friction crawlers as data: N blocks, their masses and friction, actuator schedules.

A crawler is ``N >= 2`` blocks on a line, rear to front; block ``i`` has mass ``m_i``
and its own asymmetric Coulomb friction ``0 < f_fw_i <= f_bw_i`` (static friction at
rest, ``eqn_friction``). ``N - 1`` force-controlled actuators: actuator ``k`` pushes
block ``k+1`` forward and block ``k`` backward with ``f_k(t)`` (the paper's sign for
``N = 2``, ``eqn_dyn``), one period of a piecewise-constant force each. The physics
is :mod:`wormsym.simulate.chain` (exact, rational on rational data); this module is
the model layer: the :class:`Crawler` dataclass, TOML model files, the built-in
models and the report of a simulated period.

Model files (TOML, read with ``tomllib``)::

    name = "three-piece"
    period = 6                   # T; numbers may be fractions written as strings: "9/4"
    [[block]]                    # one table per block, rear to front
    mass = 1
    f_fw = "1/10"
    f_bw = 1
    [[actuator]]                 # N - 1 tables; actuator k joins block k and block k+1
    segments = [[1, 3], [2, -1], [3, 0]]   # [duration, force]; durations sum to the period
    [initial]                    # optional; default: every block at rest, x_i = i - 1
    x = [0, 1, 2]
    v = [0, 0, 0]

Optional keys: ``description`` (top level). Numbers are ints, fraction or decimal
strings (``"9/4"``, ``"2.5"``) or TOML floats (taken as the decimal they are written
as, ``0.1 = 1/10``), so a model file is always rational and its simulation can be exact
(:func:`simulate_model` with ``exact=True``, ``wormsym simulate --model FILE --exact``;
the command's default is the same event route in floats, accurate to round-off, which
the report's ``route`` and ``accuracy`` say). Every rule broken gives one
:class:`~wormsym.model.params.ParameterError` naming the key.

This module imports no SymPy; only building the built-in ``paper`` model evaluates
the paper's derived gait (:func:`wormsym.design.evaluate_gait`, which does).
"""

from __future__ import annotations

import math
import os
import re
import stat
import sys
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cache, cached_property
from pathlib import Path
from typing import TYPE_CHECKING

from wormsym.model.params import DOUBLE_HUGE, DOUBLE_TINY, ParameterError, parse_number, shorten
from wormsym.simulate.chain import Block, ChainResult, simulate_chain
from wormsym.simulate.common import check_tolerance
from wormsym.simulate.force import PiecewiseConstant

if TYPE_CHECKING:
    from wormsym.simulate.ivp import IvpChainResult

MODEL_DIR = Path(__file__).parent / "crawlers"
#: At most this many periods when waiting for the motion to repeat.
MAX_PERIODS = 50
#: The most periods one may ask for (about 10 ms each for a small model; bounded time).
MAX_PERIODS_ASKED = 1000
#: ``periodic`` on float data: ``period_error <= PERIODIC_REL * (1 + max |v| + max |d|)``
#: (the ODE route: ``max(PERIODIC_REL, IVP_PERIODIC_RTOL * rtol)`` instead of ``PERIODIC_REL``).
PERIODIC_REL = 1e-10
#: The ODE route's periodicity band, in units of its ``rtol``.
IVP_PERIODIC_RTOL = 100
#: The ODE route's budget of actuator segments (periods x segments per period): about
#: 1-2 ms each (measured on the built-ins), so a run stays under a minute.
IVP_MAX_SEGMENTS = 20_000
#: The routes of :func:`simulate_model` (``method``).
METHODS = ("exact", "ivp")

#: A model file is a regular file of at most this many bytes (read without blocking).
MAX_FILE_BYTES = 64 * 2**20
#: The deepest nesting of arrays and inline tables the schema uses
#: (``actuator = [{segments = [[d, f]]}]``); deeper files are refused before parsing.
MAX_DEPTH = 4
#: At most this many actuator segments in one model (all actuators together).
MAX_SEGMENTS = 100_000
#: At most this many blocks in one model.
MAX_BLOCKS = 10_000
#: At most this many arrays and tables in a model file, counted before parsing (every
#: segment is one array; every ``[[block]]`` and ``[[actuator]]`` header two).
MAX_BRACKETS = MAX_SEGMENTS + 4 * MAX_BLOCKS + 1000
#: At most this many keys and values (``=`` and ``,``) in a model file, counted before
#: parsing (two per segment, a few per block), so that 64 MiB of ``k = 1`` lines or of
#: one long array is refused instead of parsed into millions of objects.
MAX_VALUES = 2 * MAX_SEGMENTS + 10 * MAX_BLOCKS + 1000

TOP_KEYS = ("name", "period", "description", "block", "actuator", "initial")
BLOCK_KEYS = ("mass", "f_fw", "f_bw")
ACTUATOR_KEYS = ("segments",)
INITIAL_KEYS = ("x", "v")


class _TomlFloat(str):
    """A TOML float kept as the text it is written as (``tomllib``'s ``parse_float``)."""


def _number(key: str, value: object) -> Fraction:
    """A model-file number as an exact Fraction (one-line error naming ``key``).

    The CLI's rules (:func:`wormsym.model.params.parse_number`): strings are ASCII
    decimals or fractions (no Unicode digits, no ``_``) of at most 1000 characters and a
    bounded exponent, and every number is zero or within the range of a double
    (``period = 1e-400`` underflows and is refused, instead of becoming 0). TOML floats
    are the decimal they are written as (``0.1 = 1/10``).
    """
    if isinstance(value, bool):
        raise ParameterError(f"{key} must be a number, got a bool ({value!r})")
    if isinstance(value, _TomlFloat):  # TOML's own syntax allows 1_000.5; the text decides
        low = value.lower().lstrip("+-")
        if low in ("inf", "nan"):
            raise ParameterError(f"{key} must be a finite number, got {str(value)!r}")
        return parse_number(key, value.replace("_", ""))
    if isinstance(value, str):
        low = value.strip().lower().lstrip("+-")
        if low in ("inf", "infinity", "nan"):
            raise ParameterError(f"{key} must be a finite number, got {shorten(repr(value))}")
        return parse_number(key, value)
    if isinstance(value, int):
        if abs(value) > DOUBLE_HUGE:
            raise ParameterError(
                f"{key} = {shorten(value)} is out of range (overflow: zero or 2.2e-308 <= |x| <= "
                "1.8e308, the range of a double)"
            )
        return Fraction(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ParameterError(f"{key} must be a finite number, got {value!r}")
        return parse_number(key, repr(value))
    if isinstance(value, Fraction):  # from Python callers
        if value != 0 and not DOUBLE_TINY <= abs(value) <= DOUBLE_HUGE:
            flow = "overflow" if abs(value) > DOUBLE_HUGE else "underflow"
            raise ParameterError(
                f"{key} = {shorten(value)} is out of range ({flow}: zero or 2.2e-308 <= |x| "
                "<= 1.8e308, the range of a double)"
            )
        return value
    raise ParameterError(
        f"{key} must be a number, got {type(value).__name__} {shorten(repr(value))}"
    )


@dataclass(frozen=True)
class Actuator:
    """One period of a piecewise-constant actuator force.

    Parameters
    ----------
    segments : sequence of (duration, force)
        In order from ``t = 0``; durations ``> 0``.
    """

    segments: tuple[tuple[Fraction, Fraction], ...]

    def force(self, exact: bool = True) -> PiecewiseConstant:
        """The periodic force ``f_k(t)``, breaks from ``t = 0``.

        The breaks are the exact partial sums of the durations; with ``exact=False``
        each is then rounded to the nearest float (one rounding, no accumulated error).
        """
        den, nums = self._breaks
        if exact:
            breaks: tuple = tuple(Fraction(n, den) for n in nums)
            values: tuple = tuple(f for _, f in self.segments)
        else:
            breaks = tuple(n / den for n in nums)  # int / int: correctly rounded
            values = tuple(float(f) for _, f in self.segments)
        return PiecewiseConstant(breaks, values, periodic=True)

    @cached_property
    def _breaks(self) -> tuple[int, tuple[int, ...]]:
        """``(q, (n_0, ..., n_m))``: the breaks are ``n_j / q`` exactly (integer sums)."""
        durations = [d if isinstance(d, int | Fraction) else Fraction(d) for d, _ in self.segments]
        den = math.lcm(*(d.denominator for d in durations)) if durations else 1
        nums = [0]
        for d in durations:
            nums.append(nums[-1] + d.numerator * (den // d.denominator))
        return den, tuple(nums)

    @property
    def duration(self) -> Fraction:
        """Sum of the segment durations."""
        den, nums = self._breaks
        return Fraction(nums[-1], den)


@dataclass(frozen=True)
class Crawler:
    """A dry-friction crawler: blocks, actuators, period, initial state.

    Parameters
    ----------
    name : str
        A short name.
    period : Fraction
        ``T``; every actuator's durations sum to it.
    blocks : tuple of Block
        ``N >= 2`` blocks, rear to front.
    actuators : tuple of Actuator
        ``N - 1``; actuator ``k`` joins blocks ``k`` and ``k+1``.
    x0, v0 : tuple of Fraction
        Initial positions and velocities (default ``x_i = i``, at rest).
    description : str
        Free text.
    """

    name: str
    period: Fraction
    blocks: tuple[Block, ...]
    actuators: tuple[Actuator, ...]
    x0: tuple[Fraction, ...]
    v0: tuple[Fraction, ...]
    description: str = ""

    def __post_init__(self) -> None:
        n = len(self.blocks)
        if n < 2:
            raise ParameterError(f"block: a crawler needs N >= 2 blocks, got {n}")
        if not self.period > 0:
            raise ParameterError(f"period must be > 0, got {shorten(self.period)}")
        if len(self.actuators) != n - 1:
            raise ParameterError(
                f"actuator: {n} blocks need N - 1 = {n - 1} actuator tables, got "
                f"{len(self.actuators)}"
            )
        for k, act in enumerate(self.actuators):
            if not act.segments:
                raise ParameterError(f"actuator[{k}].segments must not be empty")
            for j, (d, _) in enumerate(act.segments):
                if not d > 0:
                    raise ParameterError(
                        f"actuator[{k}].segments[{j}]: durations must be > 0, got {shorten(d)}"
                    )
            if act.duration != self.period:
                raise ParameterError(
                    f"actuator[{k}].segments: the durations sum to {shorten(act.duration)}, "
                    f"not to the period {shorten(self.period)}"
                )
        for key, vec in (("initial.x", self.x0), ("initial.v", self.v0)):
            if len(vec) != n:
                raise ParameterError(f"{key} needs {n} values (one per block), got {len(vec)}")

    @property
    def n(self) -> int:
        """Number of blocks ``N``."""
        return len(self.blocks)

    def forces(self, exact: bool = True) -> list[PiecewiseConstant]:
        """The ``N - 1`` periodic actuator forces."""
        return [a.force(exact) for a in self.actuators]


def _table(where: str, value: object, keys: Sequence[str]) -> Mapping:
    if not isinstance(value, Mapping):
        raise ParameterError(f"{where} must be a table, got {type(value).__name__}")
    for key in value:
        if key not in keys:
            raise ParameterError(
                f"unknown key {where}.{shorten(key)} (allowed: {', '.join(keys)})"
                if where
                else f"unknown key {shorten(repr(key))} (allowed: {', '.join(keys)})"
            )
    return value


def _tables(where: str, value: object) -> list:
    if not isinstance(value, list) or not value:
        raise ParameterError(f"{where} must be one or more [[{where}]] tables")
    return value


def _vector(key: str, value: object) -> tuple[Fraction, ...]:
    if not isinstance(value, list):
        raise ParameterError(f"{key} must be a list of numbers, got {type(value).__name__}")
    return tuple(_number(f"{key}[{i}]", x) for i, x in enumerate(value))


def parse_model(data: Mapping, source: str = "model") -> Crawler:
    """A :class:`Crawler` from the contents of a model file (a TOML mapping).

    Raises
    ------
    ParameterError
        One line naming the key and the rule (see the module docstring).
    """
    _table("", data, TOP_KEYS)
    for key in ("period", "block", "actuator"):
        if key not in data:
            raise ParameterError(f"missing key {key!r} (a model needs period, block, actuator)")
    name = data.get("name", Path(source).stem)
    if not isinstance(name, str):
        raise ParameterError(f"name must be a string, got {type(name).__name__}")
    desc = data.get("description", "")
    if not isinstance(desc, str):
        raise ParameterError(f"description must be a string, got {type(desc).__name__}")
    period = _number("period", data["period"])
    block_tables = _tables("block", data["block"])
    if len(block_tables) > MAX_BLOCKS:
        raise ParameterError(f"block: at most {MAX_BLOCKS} blocks, got {len(block_tables)}")
    act_tables = _tables("actuator", data["actuator"])
    total = sum(
        len(a["segments"])
        for a in act_tables
        if isinstance(a, Mapping) and isinstance(a.get("segments"), list)
    )
    if total > MAX_SEGMENTS:
        raise ParameterError(
            f"actuator: at most {MAX_SEGMENTS} segments in all, got {total} (checked before "
            "any number is read)"
        )
    blocks = []
    for i, b in enumerate(block_tables):
        where = f"block[{i}]"
        _table(where, b, BLOCK_KEYS)
        for key in BLOCK_KEYS:
            if key not in b:
                raise ParameterError(f"{where}.{key} is missing (a block needs mass, f_fw, f_bw)")
        m, ff, fb = (_number(f"{where}.{k}", b[k]) for k in BLOCK_KEYS)
        if not m > 0:
            raise ParameterError(f"{where}.mass must be > 0, got {shorten(m)}")
        for key, val in (("f_fw", ff), ("f_bw", fb)):
            if not val > 0:
                raise ParameterError(f"{where}.{key} must be > 0, got {shorten(val)}")
        if ff > fb:
            raise ParameterError(
                f"{where}: f_fw <= f_bw is violated (f_fw = {shorten(ff)}, f_bw = {shorten(fb)}; "
                "friction must be at least as large backward)"
            )
        blocks.append(Block(m, ff, fb))
    seen: dict[tuple[type, object], Fraction] = {}

    def num(key: str, value: object) -> Fraction:
        # a schedule repeats its few distinct numbers: each text is parsed once (the
        # value depends on the text alone; an error is raised at its first occurrence)
        k = (type(value), value)
        try:
            return seen[k]
        except KeyError:
            x = seen[k] = _number(key, value)
            return x
        except TypeError:  # unhashable: a list or table where a number belongs
            return _number(key, value)

    acts = []
    for k, a in enumerate(act_tables):
        where = f"actuator[{k}]"
        _table(where, a, ACTUATOR_KEYS)
        if "segments" not in a:
            raise ParameterError(f"{where}.segments is missing")
        segs = a["segments"]
        if not isinstance(segs, list) or not segs:
            raise ParameterError(f"{where}.segments must be a non-empty list of [duration, force]")
        out = []
        for j, s in enumerate(segs):
            if not isinstance(s, list) or len(s) != 2:
                raise ParameterError(f"{where}.segments[{j}] must be a pair [duration, force]")
            out.append(
                (num(f"{where}.segments[{j}][0]", s[0]), num(f"{where}.segments[{j}][1]", s[1]))
            )
        acts.append(Actuator(tuple(out)))
    n = len(blocks)
    x0: tuple[Fraction, ...] = tuple(Fraction(i) for i in range(n))
    v0: tuple[Fraction, ...] = (Fraction(0),) * n
    if "initial" in data:
        ini = _table("initial", data["initial"], INITIAL_KEYS)
        if "x" in ini:
            x0 = _vector("initial.x", ini["x"])
        if "v" in ini:
            v0 = _vector("initial.v", ini["v"])
    return Crawler(name, period, tuple(blocks), tuple(acts), x0, v0, desc)


#: what the prescan skips (strings, comments) and counts (brackets)
_SCAN = re.compile(
    r'"""(?:[^\\]|\\.)*?"""'  # multi-line basic string
    r"|'''.*?'''"  # multi-line literal string
    r'|"(?:[^"\\\n]|\\.)*"'  # basic string
    r"|'[^'\n]*'"  # literal string
    r"|#[^\n]*"  # comment
    r"|[\[\]{},=]",
    re.DOTALL,
)


def _prescan(text: str, where: str) -> None:
    """Refuse deep nesting and huge counts before ``tomllib`` builds anything.

    At most ``MAX_DEPTH`` levels of arrays and inline tables (``tomllib`` recurses
    per level), ``MAX_BRACKETS`` of them and ``MAX_VALUES`` keys and values in
    all (a huge segment count would become millions of objects). Strings and comments
    are skipped; the scan is linear and stops at the first excess.
    """
    depth = count = values = 0
    for m in _SCAN.finditer(text):
        c = m.group()
        if c in ",=":
            values += 1
            if values > MAX_VALUES:
                raise ParameterError(
                    f"{where}: more than {MAX_VALUES} keys and values (a model has at most "
                    f"{MAX_SEGMENTS} actuator segments and {MAX_BLOCKS} blocks)"
                )
        elif c in "[{":
            depth += 1
            count += 1
            if depth > MAX_DEPTH:
                line = text.count("\n", 0, m.start()) + 1
                raise ParameterError(
                    f"{where}: arrays or inline tables nested more than {MAX_DEPTH} deep "
                    f"(line {line}), deeper than the schema uses"
                )
            if count > MAX_BRACKETS:
                raise ParameterError(
                    f"{where}: more than {MAX_BRACKETS} arrays and tables (a model has at most "
                    f"{MAX_SEGMENTS} actuator segments and {MAX_BLOCKS} blocks)"
                )
        elif c in "]}":
            depth = max(depth - 1, 0)


def _read_text(p: Path, where: str) -> str:
    """The file's text: a regular file of at most ``MAX_FILE_BYTES``, UTF-8.

    ``os.stat`` before ``open`` (a FIFO, a device or a folder is refused without opening
    it, so nothing blocks), then a non-blocking open checked again with ``fstat``.
    """
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise ParameterError(f"{where} does not exist") from None
    except OSError as exc:
        raise ParameterError(f"{where} cannot be read: {exc.strerror or exc}") from None
    kinds = (
        (stat.S_ISDIR, "a directory"),
        (stat.S_ISFIFO, "a FIFO (named pipe)"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
    )
    for test, kind in kinds:
        if test(st.st_mode):
            raise ParameterError(f"{where} is {kind}, not a regular file")
    if not stat.S_ISREG(st.st_mode):
        raise ParameterError(f"{where} is not a regular file")
    if st.st_size > MAX_FILE_BYTES:
        raise ParameterError(
            f"{where} has {st.st_size} bytes; a model file has at most {MAX_FILE_BYTES} "
            f"({MAX_FILE_BYTES // 2**20} MiB)"
        )
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise ParameterError(f"{where} cannot be read: {exc.strerror or exc}") from None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):  # replaced between stat and open
            raise ParameterError(f"{where} is not a regular file")
        with os.fdopen(fd, "rb", closefd=False) as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise ParameterError(f"{where} cannot be read: {exc.strerror or exc}") from None
    finally:
        os.close(fd)
    if len(raw) > MAX_FILE_BYTES:
        raise ParameterError(
            f"{where} has more than {MAX_FILE_BYTES} bytes ({MAX_FILE_BYTES // 2**20} MiB), "
            "the most a model file may have"
        )
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ParameterError(f"{where} is not valid TOML: not UTF-8 (byte {exc.start})") from None


def read_model(path: str | Path) -> Crawler:
    """Read a model file (errors name the file, one line each).

    Bounded work before any arithmetic: a regular file of at most
    ``MAX_FILE_BYTES``, nesting of at most ``MAX_DEPTH``, at most
    ``MAX_BRACKETS`` arrays and tables and ``MAX_VALUES`` keys and values, then
    ``tomllib`` with every float kept as its text, and numbers by the CLI's rules
    (``_number``).
    """
    p = Path(path)
    where = f"model file {shorten(repr(str(p)), 60)}"
    text = _read_text(p, where)
    _prescan(text, where)
    try:
        data = tomllib.loads(text, parse_float=_TomlFloat)
    except tomllib.TOMLDecodeError as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ParameterError(f"{where} is not valid TOML: {shorten(msg, 100)}") from None
    except ValueError as exc:  # an integer beyond Python's int-string limit (4300 digits)
        if "digits" not in str(exc):
            raise ParameterError(f"{where} is not valid TOML: {shorten(exc, 100)}") from None
        raise ParameterError(
            f"{where}: an integer is too long to convert (more than "
            f"{sys.get_int_max_str_digits()} digits); numbers have at most 1000 characters"
        ) from None
    except RecursionError:  # the prescan bounds nesting; this is the last guard
        raise ParameterError(f"{where}: arrays or tables nested too deep") from None
    try:
        return parse_model(data, source=str(p))
    except ParameterError as exc:
        raise ParameterError(f"{shorten(p.name, 60)}: {exc}") from None


# -- built-in models ------------------------------------------------------------------


def paper_model() -> Crawler:
    """The paper's worm at the README's example point, with its optimal force.

    Two unit masses with the paper's friction; one actuator with one period of the
    optimal design (bang-bang G; H and I placed so that ``E(T) = L``) at
    :data:`wormsym.design.EXAMPLE_POINT`, built by the package's one pipeline
    (:func:`wormsym.design.build_gait`, exact values); the blocks start at
    ``x = (0, 0)`` with ``x1' = u1 - v1``, ``x2' = u1 + v1``. This is the model that
    ``wormsym simulate`` with the README's flags simulates.
    """
    return _paper_model()


@cache
def _paper_model() -> Crawler:
    from wormsym.design import EXAMPLE_POINT, build_gait

    p = EXAMPLE_POINT
    g = build_gait(p, "optimal")
    f = g.force_exact
    segs = tuple(
        (Fraction(b1) - Fraction(b0), Fraction(v))
        for b0, b1, v in zip(f.breaks, f.breaks[1:], f.values, strict=False)
    )
    blk = Block(Fraction(1), Fraction(p.f_fw), Fraction(p.f_bw))
    u1, v1 = Fraction(p.u1), Fraction(p.v1)
    return Crawler(
        name="paper",
        period=Fraction(p.T),
        blocks=(blk, blk),
        actuators=(Actuator(segs),),
        x0=(Fraction(0), Fraction(0)),
        v0=(u1 - v1, u1 + v1),
        description="Hyun & Verriest's two-piece worm, optimal force at the README's example "
        "point (T = 10, f_bw = 1, f_fw = 1/10, f_u = 5, L = 28)",
    )


def builtin_models() -> dict[str, str]:
    """``name -> description`` of the built-in models (the paper's worm first)."""
    out = {
        "paper": "Hyun & Verriest's two-piece worm with the optimal force at the README's "
        "example point"
    }
    for path in sorted(MODEL_DIR.glob("*.toml")):
        m = read_model(path)
        out[path.stem] = m.description or m.name
    return out


def load_model(source: str | Path) -> Crawler:
    """A model from a file path or a built-in name (``wormsym models`` lists them)."""
    s = str(source)
    if s == "paper":
        return paper_model()
    if "\0" in s:
        raise ParameterError(f"--model {shorten(repr(s))} must not contain a NUL character")
    plain = "/" not in s and not s.endswith(".toml")
    if plain and s in {p.stem for p in MODEL_DIR.glob("*.toml")}:
        return read_model(MODEL_DIR / f"{s}.toml")
    p = Path(s)
    try:
        exists = p.exists()
    except OSError as exc:  # ENAMETOOLONG, ELOOP ...
        raise ParameterError(
            f"--model {shorten(repr(s))}: {exc.strerror or exc} (the path cannot be used)"
        ) from None
    if not exists and plain:
        raise ParameterError(
            f"--model {shorten(repr(s))}: no such file and no built-in model of that name "
            f"(built-ins: {', '.join(builtin_models())})"
        )
    return read_model(p)


# -- simulation and report -------------------------------------------------------------


@dataclass(frozen=True)
class CrawlerRun:
    """The reported period of a crawler's simulation.

    Attributes
    ----------
    model : Crawler
        The model.
    result : ChainResult or IvpChainResult
        The last simulated period, ``[(K-1) T, K T]`` (the same properties either way).
    periods : int
        ``K``, the number of periods simulated.
    periodic : bool
        ``period_error`` at round-off (exactly 0 on rational data; within the
        tolerance band of :func:`simulate_model` for the ODE route).
    method : str
        ``"exact"`` (rational), ``"float"`` (float events) or ``"ivp"`` (``solve_ivp``).
    history : tuple
        Every simulated period's result, in order (``history[-1] is result``).
    lowest : tuple
        Per actuator ``k``, the least ``d_k`` over all simulated periods.
    drift : tuple of int or None
        The actuators whose ``d_k`` drifts (``drifting``); ``None`` when it cannot be
        told: one period simulated and the motion not periodic.
    """

    model: Crawler
    result: ChainResult | IvpChainResult
    periods: int
    periodic: bool
    method: str = "exact"
    history: tuple = ()
    lowest: tuple = ()
    drift: tuple | None = ()

    @property
    def crossing(self) -> tuple[int, ...]:
        """The actuators ``k`` whose excursion ``d_k`` went below 0 in a simulated period.

        The blocks are points on a line, rear to front: ``d_k < 0`` means blocks ``k``
        and ``k + 1`` passed through each other.
        """
        return tuple(k for k, d in enumerate(self.lowest) if d < 0)

    def warnings(self) -> list[str]:
        """One line per problem of the motion: blocks passing through each other, drift."""
        out = []
        if self.crossing:
            parts = ", ".join(
                f"d_{k} = x_{k + 1} - x_{k} reaches {float(self.lowest[k]):.6g}"
                for k in self.crossing
            )
            out.append(
                f"blocks pass through each other ({parts}; the blocks are points in rear-to-front "
                "order: start them further apart with [initial] x, or change the forces)"
            )
        if self.drift:
            (xa, _), (xb, _) = self.result.initial_state, self.result.final_state
            parts = ", ".join(
                f"d_{k} {'grows' if (xb[k + 1] - xb[k]) > (xa[k + 1] - xa[k]) else 'shrinks'} "
                f"by {float(abs((xb[k + 1] - xb[k]) - (xa[k + 1] - xa[k]))):.6g}"
                for k in self.drift
            )
            out.append(
                f"the blocks drift apart period after period ({parts} in period "
                f"{self.periods}, no less than in the period before: the motion has no "
                "periodic gait)"
            )
        return out

    def report(self) -> dict:
        """The JSON-ready summary of the reported period (floats; see :func:`report_keys`)."""
        r = self.result
        ext = [r.excursion_extrema(k) for k in range(r.n - 1)]

        def fl(x):
            return [float(v) for v in x]

        return {
            "model": self.model.name,
            "N": r.n,
            "period": float(self.model.period),
            "periods": self.periods,
            "t_start": float(r.t_start),
            "t_end": float(r.t_end),
            "exact": isinstance(r.t_start, Fraction),
            "method": self.method,
            **route_accuracy(self),
            "X": float(r.com_distance),
            "V": float(r.V),
            "block_displacement": fl(r.block_displacement),
            "actuator_work": fl(r.actuator_work),
            "actuator_work_positive": fl(r.actuator_work_positive),
            "dissipation": fl(r.dissipation),
            "kinetic_energy_change": float(r.kinetic_energy_change),
            "excursion_min": [float(e["d_min"]) for e in ext],
            "excursion_max": [float(e["d_max"]) for e in ext],
            "E": [float(e["d_max"] - e["d_min"]) for e in ext],
            "period_error": float(r.period_error),
            "periodic": self.periodic,
            "crossing": list(self.crossing),
            "drift": None if self.drift is None else list(self.drift),
            "modes": [
                [
                    {"start": float(m["start"]), "end": float(m["end"]), "state": m["state"]}
                    for m in r.modes(i)
                ]
                for i in range(r.n)
            ],
        }


#: ``route`` of the report, per ``CrawlerRun.method``
ROUTES = {
    "exact": "event-driven, rational arithmetic",
    "float": "event-driven, double-precision arithmetic",
    "ivp": "solve_ivp (DOP853) with mode switching",
}


def route_accuracy(run: CrawlerRun) -> dict[str, object]:
    """The report's ``route``, ``accuracy`` and ``energy_balance_residual``.

    The residual is ``sum W - sum D - dKE`` of the reported period, computed in the
    route's own arithmetic (exactly 0 on the rational route) and reported as a float.
    """
    r = run.result
    residual = sum(r.actuator_work) - sum(r.dissipation) - r.kinetic_energy_change
    scale = float(sum(abs(w) for w in r.actuator_work) + sum(abs(d) for d in r.dissipation))
    rel = f"{float(abs(residual)) / scale:.1e} of sum |W| + sum |D|" if scale else "no work"
    if run.method == "exact":
        text = (
            "exact: every event time and state is a rational number; work, dissipation "
            f"and kinetic energy balance exactly (residual {residual})"
        )
    elif run.method == "float":
        text = (
            "round-off: event times and states in doubles, a velocity zero within "
            "64 ulp of a force break taken at the break; energy balance residual "
            f"{float(residual):.1e} ({rel}); --exact for the rational route"
        )
    else:
        tol = getattr(r, "rtol", None)
        text = (
            f"integrator tolerance: states to about rtol = {tol:g} (atol 1e-12); energy "
            f"balance residual {float(residual):.1e} ({rel})"
        )
    return {
        "route": ROUTES[run.method],
        "accuracy": text,
        "energy_balance_residual": float(residual),
    }


def _is_periodic(r: ChainResult | IvpChainResult, rel: float = PERIODIC_REL) -> bool:
    """``period_error == 0`` (rational) or ``<= rel * (1 + max |v| + max |d_k|)`` at the start."""
    err = r.period_error
    if isinstance(err, Fraction):
        return err == 0
    x, v = r.initial_state
    scale = 1 + max(abs(w) for w in v) + max(abs(x[k + 1] - x[k]) for k in range(r.n - 1))
    return float(err) <= rel * float(scale)


def simulate_model(
    model: Crawler,
    periods: int | None = None,
    exact: bool = True,
    max_periods: int = MAX_PERIODS,
    method: str = "exact",
    rtol: float = 1e-10,
) -> CrawlerRun:
    """Simulate a crawler period by period and return the last period.

    Parameters
    ----------
    model : Crawler
        The crawler.
    periods : int, optional
        Simulate exactly this many periods. Default: until the velocities and the
        excursions repeat after a period (``periodic``), at most ``max_periods``.
    exact : bool, default True
        With ``method="exact"``: rational arithmetic (a model is always rational);
        ``False``: floats (the same event route, faster for long schedules). Ignored
        by ``method="ivp"``.
    max_periods : int
        The limit without ``periods``.
    method : {"exact", "ivp"}
        ``"exact"``: the event-driven route (:func:`~wormsym.simulate.chain.simulate_chain`);
        ``"ivp"``: ``solve_ivp`` with mode switching
        (:func:`~wormsym.simulate.ivp.simulate_chain_ivp`, DOP853, ``atol = 1e-12``).
    rtol : float
        The ODE route's relative tolerance (a positive number).

    Returns
    -------
    CrawlerRun
        ``method`` is ``"exact"``, ``"float"`` or ``"ivp"``.

    Notes
    -----
    ``periodic`` means ``period_error == 0`` on rational data and
    ``period_error <= rel * (1 + max_i |v_i| + max_k |d_k|)`` (at the period's start)
    otherwise, with ``rel = PERIODIC_REL`` (1e-10) for floats and
    ``rel = max(PERIODIC_REL, IVP_PERIODIC_RTOL * rtol)`` (``100 rtol``) for the ODE
    route, whose states carry the integrator's error.
    """
    if method not in METHODS:
        raise ParameterError(f"method must be 'exact' or 'ivp', got {shorten(repr(method))}")
    rtol = check_tolerance("rtol", rtol)
    if periods is not None and (
        isinstance(periods, bool)
        or not isinstance(periods, int)
        or not 1 <= periods <= MAX_PERIODS_ASKED
    ):
        raise ParameterError(
            f"periods must be an integer in [1, {MAX_PERIODS_ASKED}], got {shorten(repr(periods))}"
        )
    from wormsym.simulate.force import MAX_SEGMENTS

    limit = periods if periods is not None else max_periods
    work = limit * sum(len(a.segments) for a in model.actuators)
    if work > MAX_SEGMENTS:
        raise ParameterError(
            f"{limit} periods of {shorten(repr(model.name))} are {work} actuator segments; at most "
            f"{MAX_SEGMENTS} are simulated (fewer periods)"
        )
    if method == "ivp" and work > IVP_MAX_SEGMENTS:
        raise ParameterError(
            f"{limit} periods of {shorten(repr(model.name))} are {work} actuator segments; "
            f"the ODE route simulates at most {IVP_MAX_SEGMENTS} (about 2 ms each; fewer "
            "periods, or the exact route)"
        )
    if method == "ivp":
        from wormsym.simulate.ivp import simulate_chain_ivp  # scipy: only when asked

        exact = False
        rel = max(PERIODIC_REL, IVP_PERIODIC_RTOL * rtol)
        name = "ivp"

        def step(x, v, ta, tb):
            return simulate_chain_ivp(model.blocks, forces, x, v, (ta, tb), rtol=rtol)
    else:
        rel = PERIODIC_REL
        name = "exact" if exact else "float"

        def step(x, v, ta, tb):
            return simulate_chain(model.blocks, forces, x, v, (ta, tb), exact=exact)

    conv = Fraction if exact else float
    forces = model.forces(exact)
    x, v = [conv(c) for c in model.x0], [conv(c) for c in model.v0]
    T = conv(model.period)
    res = None
    periodic = False
    history = []
    lowest: list = []
    for k in range(limit):
        res = step(x, v, k * T, (k + 1) * T)
        history.append(res)
        low = [res.excursion_extrema(j)["d_min"] for j in range(model.n - 1)]
        lowest = low if not lowest else [min(a, b) for a, b in zip(lowest, low, strict=True)]
        x, v = res.final_state
        periodic = _is_periodic(res, rel)
        if periods is None and periodic:
            break
    assert res is not None
    drift = () if periodic else None if len(history) < 2 else drifting(history, rel)
    return CrawlerRun(model, res, k + 1, periodic, name, tuple(history), tuple(lowest), drift)


def drifting(history: Sequence[ChainResult | IvpChainResult], rel: float = PERIODIC_REL) -> tuple:
    """The actuators ``k`` whose excursion ``d_k`` drifts, period after period.

    ``d_k`` drifts when its change over each of the last two periods has the same sign
    and does not shrink (``|delta_K| >= |delta_(K-1)|``, up to ``rel`` times the scale
    ``1 + max |v| + max |d|`` on float data; exactly on rational data). A transient that
    settles shrinks its changes; a drift repeats them. Fewer than two periods: ``()``.
    """
    if len(history) < 2:
        return ()
    a, b = history[-2], history[-1]
    (xa, _), (xm, _) = a.initial_state, a.final_state
    (xb, vb) = b.final_state
    n = len(xa)
    exact = isinstance(xa[0], Fraction)
    scale = 1 + max(abs(w) for w in vb) + max(abs(xb[k + 1] - xb[k]) for k in range(n - 1))
    tol = 0 if exact else rel * float(scale)
    out = []
    for k in range(n - 1):
        d0, d1, d2 = (x[k + 1] - x[k] for x in (xa, xm, xb))
        first, second = d1 - d0, d2 - d1
        if abs(second) > tol and first * second > 0 and abs(second) >= abs(first) - tol:
            out.append(k)
    return tuple(out)


def report_keys() -> tuple[str, ...]:
    """The keys of :meth:`CrawlerRun.report`, in order."""
    return (
        "model",
        "N",
        "period",
        "periods",
        "t_start",
        "t_end",
        "exact",
        "method",
        "route",
        "accuracy",
        "energy_balance_residual",
        "X",
        "V",
        "block_displacement",
        "actuator_work",
        "actuator_work_positive",
        "dissipation",
        "kinetic_energy_change",
        "excursion_min",
        "excursion_max",
        "E",
        "period_error",
        "periodic",
        "crossing",
        "drift",
        "modes",
    )


def format_report(rep: Mapping) -> str:
    """The report as text lines (``wormsym simulate --model`` without ``--json``)."""
    lines = []
    for k, val in rep.items():
        if k == "modes":
            continue
        lines.append(f"{k:24s} {val}")
    lines.append("modes per block (state, start, end):")
    for i, ms in enumerate(rep["modes"]):
        lines.append(f"  block {i}:")
        for m in ms:
            lines.append(f"    {m['state']:9s} {m['start']:.12g}  {m['end']:.12g}")
    return "\n".join(lines)


def run_cli(
    model: str,
    periods: int | None,
    as_json: bool,
    exact: bool = False,
    method: str = "exact",
    rtol: float = 1e-10,
) -> str:
    """What ``wormsym simulate --model`` prints (default: the float event route)."""
    run = simulate_model(load_model(model), periods=periods, exact=exact, method=method, rtol=rtol)
    return render_run(run, as_json)


def render_run(run: CrawlerRun, as_json: bool) -> str:
    """The report of ``run`` as ``wormsym simulate --model`` prints it (JSON or text)."""
    import json

    try:
        rep = run.report()
    except OverflowError:
        raise ParameterError(
            "a result of the simulation exceeds the float range and cannot be reported "
            "(rescale the model's masses, forces or period)"
        ) from None
    bad = [k for k, v in rep.items() if isinstance(v, float) and not math.isfinite(v)]
    bad += [
        k
        for k, v in rep.items()
        if isinstance(v, list) and any(isinstance(x, float) and not math.isfinite(x) for x in v)
    ]
    if bad:
        raise ParameterError(
            f"{', '.join(bad)} exceed the float range and cannot be reported (rescale the "
            "model's masses, forces or period)"
        )
    if as_json:
        return json.dumps(rep, indent=2, allow_nan=False)
    return format_report(rep)


def models_listing() -> str:
    """What ``wormsym models`` prints: one built-in model per line."""
    items = builtin_models()
    width = max(map(len, items))
    return "\n".join(f"{k:{width}s}  {v}" for k, v in items.items())


def model_cli_options(ns, gait_options: Sequence[str]) -> None:
    """Check the ``wormsym simulate --model`` options; ``ns.periods`` becomes an int."""
    if gait_options:
        raise ParameterError(f"--model replaces the gait options; drop {' '.join(gait_options)}")
    for flag, bad in (
        ("--design", ns.design != "optimal"),
        ("--strict", ns.strict),
        ("--no-check", ns.no_check),
    ):
        if bad:
            raise ParameterError(f"{flag} does not apply to --model (the N-block routes)")
    if ns.float and ns.method == "ivp":
        raise ParameterError("--float does not apply to --method ivp (the ODE route is in floats)")
    if ns.exact and ns.method == "ivp":
        raise ParameterError("--exact does not apply to --method ivp (the ODE route is in floats)")
    if ns.exact and ns.float:
        raise ParameterError("--exact and --float exclude each other (--float is the default)")
    if ns.periods is not None:
        text = str(ns.periods).strip()
        ok = text.isascii() and text.isdigit() and len(text) <= 6
        if not ok or not 1 <= int(text) <= MAX_PERIODS_ASKED:
            raise ParameterError(
                f"--periods must be an integer in [1, {MAX_PERIODS_ASKED}], got "
                f"{shorten(repr(ns.periods))}"
            )
        ns.periods = int(text)
