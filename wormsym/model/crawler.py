"""Dry-friction crawlers as data: N blocks, their masses and friction, actuator schedules.

A crawler is ``N >= 2`` blocks on a line, rear to front; block ``i`` has mass ``m_i``
and its own asymmetric Coulomb friction ``0 < f_fw_i <= f_bw_i`` (static friction at
rest, ``eqn_friction``), or none at all (``f_fw_i = f_bw_i = 0``: an internal mass that
touches no ground). ``N - 1`` force-controlled actuators: actuator ``k`` pushes
block ``k+1`` forward and block ``k`` backward with ``f_k(t)`` (the paper's sign for
``N = 2``, ``eqn_dyn``), one period of a piecewise-constant force each. The physics
is :mod:`wormsym.simulate.chain` (exact, rational on rational data) and the runner
:mod:`wormsym.simulate.crawler` (periods, the report); this module is the model layer,
data only: the :class:`Block`, :class:`Actuator` and :class:`Crawler` dataclasses, TOML
model files and the built-in models.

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
    [[link]]                     # optional, any number: a passive link between two blocks
    kind = "spring"              # force stiffness * (x_j - x_i - rest_length), pulling them
    blocks = [0, 2]              #   together when stretched
    stiffness = 4
    rest_length = 2
    [[link]]
    kind = "damper"              # force damping * (x_j' - x_i'), against their relative motion
    blocks = [0, 1]
    damping = "1/2"

When is the motion well defined
-------------------------------
Every force of a model is internal (actuators and links act in equal and opposite pairs)
and none depends on an acceleration, so each stuck block is held iff the non-friction
force on it lies in its own static band: the friction law decides block by block, and the
motion is well defined for any masses ``> 0``, any frictions (a frictionless block is
always joined to its neighbours by its actuators), any number of links and any initial
state. A crawler whose blocks are all frictionless keeps its total momentum: its centre
of mass moves uniformly, it cannot crawl. What the loader refuses is a one-sided
frictionless block (``f_fw = 0 < f_bw``: one of the two must not vanish alone), a link
joining a block to itself or naming a block that does not exist, ``stiffness <= 0`` and
``damping <= 0``. The event-driven routes (rational, double) simulate piecewise-constant
forces on blocks that move on their own; a model with links needs the ``ivp`` or the
``closed-form`` route.

Optional keys: ``description`` (top level). Numbers are ints, fraction or decimal
strings (``"9/4"``, ``"2.5"``) or TOML floats (taken as the decimal they are written
as, ``0.1 = 1/10``), so a model file is always rational and its simulation can be exact
(:func:`wormsym.simulate.crawler.simulate_model` with ``route="rational"``, its default;
``wormsym simulate --model FILE --route rational``; the command's default is the same
event route in doubles, ``--route double``, accurate to round-off, which the report's
``route`` and ``accuracy`` say).
Every rule broken gives one :class:`~wormsym.model.params.ParameterError` naming the key.

This module imports no SymPy and nothing above the model layer: the built-in ``paper``
model is a data file that the pipeline generates (``wormsym.design.paper_model_source``).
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

from wormsym.model.force import PiecewiseConstant
from wormsym.model.params import (
    DOUBLE_HUGE,
    DOUBLE_TINY,
    Number,
    ParameterError,
    as_number,
    parse_number,
    shorten,
)
from wormsym.model.stroke import Stroke

MODEL_DIR = Path(__file__).parent / "crawlers"
#: the built-in ``paper`` model, a generated data file in :data:`MODEL_DIR`
PAPER_FILE = "paper.toml"
#: The most periods one may ask for (about 10 ms each for a small model; bounded time).
MAX_PERIODS_ASKED = 1000

#: A model file is a regular file of at most this many bytes (read without blocking).
MAX_FILE_BYTES = 64 * 2**20
#: The deepest nesting of arrays and inline tables the schema uses
#: (``actuator = [{segments = [[d, f]]}]``); deeper files are refused before parsing.
MAX_DEPTH = 4
#: At most this many actuator segments in one model (all actuators together).
MAX_SEGMENTS = 100_000
#: At most this many blocks in one model.
MAX_BLOCKS = 10_000
#: At most this many ``[[link]]`` tables in one model.
MAX_LINKS = 10_000
#: At most this many arrays and tables in a model file, counted before parsing (every
#: segment is one array; every ``[[block]]`` and ``[[actuator]]`` header two).
MAX_BRACKETS = MAX_SEGMENTS + 4 * MAX_BLOCKS + 4 * MAX_LINKS + 1000
#: At most this many keys and values (``=`` and ``,``) in a model file, counted before
#: parsing (two per segment, a few per block), so that 64 MiB of ``k = 1`` lines or of
#: one long array is refused instead of parsed into millions of objects.
MAX_VALUES = 2 * MAX_SEGMENTS + 10 * MAX_BLOCKS + 8 * MAX_LINKS + 1000

TOP_KEYS = ("name", "period", "description", "block", "actuator", "initial", "link")
BLOCK_KEYS = ("mass", "f_fw", "f_bw")
ACTUATOR_KEYS = ("kind", "segments", "points", "d0", "rates")
#: the actuator kinds and the keys of each form (``kind`` may be left out for ``force``)
ACTUATOR_FORMS = {
    "force": (("segments",),),
    "length": (("points",), ("d0", "rates")),
}
#: At most this many points in one length actuator's stroke.
MAX_STROKE_POINTS = 10_000
INITIAL_KEYS = ("x", "v")
#: the link kinds and the keys of each (``kind`` and ``blocks`` in all)
LINK_KEYS = {
    "spring": ("kind", "blocks", "stiffness", "rest_length"),
    "damper": ("kind", "blocks", "damping"),
}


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
class Block:
    """One block: its mass and its own asymmetric Coulomb friction.

    Parameters
    ----------
    mass : number
        ``m > 0``.
    f_fw, f_bw : number
        Kinetic friction against forward and backward sliding, ``0 < f_fw <= f_bw``
        (``eqn_friction``); also the ends of the static band ``[-f_bw, f_fw]``. Both
        ``0``: a frictionless block (an internal mass), held only while no force acts.
    """

    mass: Number
    f_fw: Number
    f_bw: Number

    def __post_init__(self) -> None:
        for name in ("mass", "f_fw", "f_bw"):
            object.__setattr__(self, name, as_number(name, getattr(self, name)))
        if not self.mass > 0:
            raise ParameterError(f"mass > 0 is violated: mass = {self.mass}")
        if not (self.f_fw == 0 and self.f_bw == 0):
            for name in ("f_fw", "f_bw"):
                if not getattr(self, name) > 0:
                    raise ParameterError(
                        f"{name} > 0 is violated: {name} = {getattr(self, name)} (a block "
                        "has 0 < f_fw <= f_bw, or f_fw = f_bw = 0: frictionless)"
                    )
        if self.f_fw > self.f_bw:
            raise ParameterError(
                f"f_fw <= f_bw is violated (friction must be larger backward): "
                f"f_fw = {self.f_fw}, f_bw = {self.f_bw}"
            )

    @property
    def frictionless(self) -> bool:
        """Whether the block touches no ground (``f_fw = f_bw = 0``)."""
        return self.f_fw == 0 and self.f_bw == 0


@dataclass(frozen=True)
class Link:
    """A passive link between two blocks: a linear spring or a linear damper.

    With ``d = x_j - x_i`` (``blocks = (i, j)``), a spring exerts ``k (d - rest_length)``
    on block ``i`` (forward when stretched) and the opposite on block ``j``; it stores
    ``k (d - rest_length)^2 / 2``. A damper exerts ``c d'`` on block ``i`` and the
    opposite on ``j``, and dissipates ``c d'^2`` per unit time.

    Parameters
    ----------
    kind : str
        ``"spring"`` or ``"damper"``.
    blocks : (int, int)
        ``(i, j)``, two different block indices.
    stiffness, rest_length : Fraction
        A spring's ``k > 0`` and its rest value of ``x_j - x_i`` (any sign).
    damping : Fraction
        A damper's ``c > 0``.
    """

    kind: str
    blocks: tuple[int, int]
    stiffness: Fraction = Fraction(0)
    rest_length: Fraction = Fraction(0)
    damping: Fraction = Fraction(0)

    def __post_init__(self) -> None:
        if self.kind not in LINK_KEYS:
            raise ParameterError(
                f"kind must be one of {', '.join(LINK_KEYS)}, got {shorten(repr(self.kind))}"
            )
        i, j = self.blocks
        if i == j:
            raise ParameterError(f"blocks = [{i}, {j}] joins a block to itself")
        if self.kind == "spring" and not self.stiffness > 0:
            raise ParameterError(f"stiffness must be > 0, got {shorten(self.stiffness)}")
        if self.kind == "damper" and not self.damping > 0:
            raise ParameterError(f"damping must be > 0, got {shorten(self.damping)}")


@dataclass(frozen=True)
class Actuator:
    """One period of an actuator: a piecewise-constant force, or a prescribed length.

    Parameters
    ----------
    segments : sequence of (duration, force)
        ``kind = "force"``: in order from ``t = 0``; durations ``> 0``.
    kind : str
        ``"force"`` (default) or ``"length"``.
    stroke : Stroke, optional
        ``kind = "length"``: the prescribed ``d_k(t) = x_{k+1} - x_k``
        (:class:`~wormsym.model.stroke.Stroke`); ``segments`` is then empty.
    """

    segments: tuple[tuple[Fraction, Fraction], ...]
    kind: str = "force"
    stroke: Stroke | None = None

    def __post_init__(self) -> None:
        if self.kind not in ACTUATOR_FORMS:
            raise ParameterError(
                f"actuator kind must be one of {', '.join(ACTUATOR_FORMS)}, got "
                f"{shorten(repr(self.kind))}"
            )
        if (self.kind == "length") != (self.stroke is not None):
            raise ParameterError("a length actuator has a stroke, a force actuator none")

    def force(self, exact: bool = True) -> PiecewiseConstant:
        """The periodic force ``f_k(t)``, breaks from ``t = 0``.

        The breaks are the exact partial sums of the durations; with ``exact=False``
        each is then rounded to the nearest float (one rounding, no accumulated error).
        """
        if self.stroke is not None:
            raise ParameterError("a length actuator's force is an output, not a schedule")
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
        """Sum of the segment durations (of a length actuator, its stroke's period)."""
        if self.stroke is not None:
            return self.stroke.period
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
    links : tuple of Link
        Springs and dampers (default none).
    """

    name: str
    period: Fraction
    blocks: tuple[Block, ...]
    actuators: tuple[Actuator, ...]
    x0: tuple[Fraction, ...]
    v0: tuple[Fraction, ...]
    description: str = ""
    links: tuple[Link, ...] = ()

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
        kinds = {a.kind for a in self.actuators}
        if len(kinds) > 1:
            k = next(k for k, a in enumerate(self.actuators) if a.kind == "length")
            raise ParameterError(
                f"actuator[{k}]: kind = 'length' mixed with kind = 'force' actuators; a model's "
                "actuators are all force or all length (a fully prescribed shape)"
            )
        for k, act in enumerate(self.actuators):
            if act.kind == "length":
                if act.duration != self.period:
                    raise ParameterError(
                        f"actuator[{k}]: the stroke's last time is {shorten(act.duration)}, "
                        f"not the period {shorten(self.period)}"
                    )
                continue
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
        if len(self.links) > MAX_LINKS:
            raise ParameterError(f"link: at most {MAX_LINKS} links, got {len(self.links)}")
        for k, link in enumerate(self.links):
            for b in link.blocks:
                if not 0 <= b < n:
                    raise ParameterError(
                        f"link[{k}].blocks: block {b} does not exist (the blocks are 0 to {n - 1})"
                    )
        if self.prescribed:
            if self.links:
                raise ParameterError(
                    "link: springs and dampers with length actuators are not supported (the "
                    "shape is prescribed; a link would only change the actuator forces)"
                )
            for k, a in enumerate(self.actuators):
                d = self.x0[k + 1] - self.x0[k]
                if a.stroke is not None and d != a.stroke.start:
                    raise ParameterError(
                        f"initial.x: x[{k + 1}] - x[{k}] = {shorten(d)} must equal the stroke's "
                        f"d(0) = {shorten(a.stroke.start)} of actuator[{k}] (or leave x out)"
                    )

    @property
    def prescribed(self) -> bool:
        """Whether the shape is prescribed (every actuator a length actuator)."""
        return all(a.kind == "length" for a in self.actuators)

    @property
    def strokes(self) -> tuple[Stroke, ...]:
        """The length actuators' strokes (a prescribed shape), in order."""
        return tuple(a.stroke for a in self.actuators if a.stroke is not None)

    @property
    def springs(self) -> tuple[Link, ...]:
        """The links of kind ``spring``."""
        return tuple(k for k in self.links if k.kind == "spring")

    @property
    def dampers(self) -> tuple[Link, ...]:
        """The links of kind ``damper``."""
        return tuple(k for k in self.links if k.kind == "damper")

    @property
    def n(self) -> int:
        """Number of blocks ``N``."""
        return len(self.blocks)

    def forces(self, exact: bool = True) -> list[PiecewiseConstant]:
        """The ``N - 1`` periodic actuator forces (a force-driven model only)."""
        if not all(a.kind == "force" for a in self.actuators):
            raise ParameterError(
                f"model {shorten(repr(self.name))} prescribes lengths (kind = 'length'), not "
                "forces: its actuator forces are an output of the simulation"
            )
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
        len(a[key])
        for a in act_tables
        if isinstance(a, Mapping)
        for key in ("segments", "points", "rates")
        if isinstance(a.get(key), list)
    )
    if total > MAX_SEGMENTS:
        raise ParameterError(
            f"actuator: at most {MAX_SEGMENTS} segments in all (stroke points included), got "
            f"{total} (checked before any number is read)"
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
            if not (val > 0 or (ff == 0 and fb == 0)):
                raise ParameterError(
                    f"{where}.{key} must be > 0, got {shorten(val)} (or f_fw = f_bw = 0: a "
                    "frictionless block)"
                )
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

    acts = [_actuator(f"actuator[{k}]", a, num) for k, a in enumerate(act_tables)]
    n = len(blocks)
    x0: tuple[Fraction, ...] = tuple(Fraction(i) for i in range(n))
    if acts and all(a.stroke is not None for a in acts) and len(acts) == n - 1:
        x0 = (Fraction(0),)  # a prescribed shape: block 0 at 0, the others at d_k(0)
        for a in acts:
            x0 += (x0[-1] + a.stroke.start,)  # type: ignore[union-attr]
    v0: tuple[Fraction, ...] = (Fraction(0),) * n
    if "initial" in data:
        ini = _table("initial", data["initial"], INITIAL_KEYS)
        if "x" in ini:
            x0 = _vector("initial.x", ini["x"])
        if "v" in ini:
            v0 = _vector("initial.v", ini["v"])
    links = _links(data.get("link", []), len(blocks))
    return Crawler(name, period, tuple(blocks), tuple(acts), x0, v0, desc, links)


def _pairs(where: str, value: object, what: str, num) -> list[tuple[Fraction, Fraction]]:
    """A non-empty list of number pairs (``segments``, ``points``, ``rates``)."""
    if not isinstance(value, list) or not value:
        raise ParameterError(f"{where} must be a non-empty list of [{what}]")
    out = []
    for j, s in enumerate(value):
        if not isinstance(s, list) or len(s) != 2:
            raise ParameterError(f"{where}[{j}] must be a pair [{what}]")
        out.append((num(f"{where}[{j}][0]", s[0]), num(f"{where}[{j}][1]", s[1])))
    return out


def _actuator(where: str, a: object, num) -> Actuator:
    """One ``[[actuator]]`` table: ``kind = "force"`` (default) or ``kind = "length"``."""
    _table(where, a, ACTUATOR_KEYS)
    kind = a.get("kind", "force")  # type: ignore[union-attr]
    if not isinstance(kind, str) or kind not in ACTUATOR_FORMS:
        raise ParameterError(
            f"{where}.kind must be one of {', '.join(repr(c) for c in ACTUATOR_FORMS)}, got "
            f"{shorten(repr(kind))}"
        )
    forms = ACTUATOR_FORMS[kind]
    given = {key for key in a if key != "kind"}  # type: ignore[union-attr]
    form = next((f for f in forms if set(f) == given), None)
    if form is None:
        wanted = " or ".join(" and ".join(f) for f in forms)
        raise ParameterError(
            f"{where}: a {kind} actuator has {wanted}, got "
            f"{', '.join(sorted(given)) or 'none of them'}"
        )
    if kind == "force":
        segs = _pairs(f"{where}.segments", a["segments"], "duration, force", num)  # type: ignore[index]
        return Actuator(tuple(segs))
    try:
        if form == ("points",):
            pts = _pairs(f"{where}.points", a["points"], "t, d", num)  # type: ignore[index]
            if len(pts) > MAX_STROKE_POINTS:
                raise ParameterError(f"at most {MAX_STROKE_POINTS} points, got {len(pts)}")
            stroke = Stroke.from_points(pts)
        else:
            d0 = _number(f"{where}.d0", a["d0"])  # type: ignore[index]
            pts = _pairs(f"{where}.rates", a["rates"], "t, rate", num)  # type: ignore[index]
            if len(pts) > MAX_STROKE_POINTS:
                raise ParameterError(f"at most {MAX_STROKE_POINTS} rate points, got {len(pts)}")
            stroke = Stroke.from_rates(d0, pts)
    except ParameterError as exc:
        if str(exc).startswith(where):
            raise
        raise ParameterError(f"{where}.{form[-1]}: {exc}") from None
    return Actuator((), "length", stroke)


def _index(key: str, value: object, n: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ParameterError(
            f"{key} must be a block index (an integer), got {shorten(repr(value))}"
        )
    if not 0 <= value < n:
        raise ParameterError(f"{key} = {value}: no such block (the blocks are 0 to {n - 1})")
    return value


def _links(value: object, n: int) -> tuple[Link, ...]:
    """The ``[[link]]`` tables (springs and dampers), one-line errors naming the key."""
    if not isinstance(value, list):
        raise ParameterError("link must be [[link]] tables")
    if len(value) > MAX_LINKS:
        raise ParameterError(f"link: at most {MAX_LINKS} links, got {len(value)}")
    out = []
    for k, t in enumerate(value):
        where = f"link[{k}]"
        if not isinstance(t, Mapping):
            raise ParameterError(f"{where} must be a table, got {type(t).__name__}")
        kind = t.get("kind")
        if not isinstance(kind, str) or kind not in LINK_KEYS:
            raise ParameterError(
                f"{where}.kind must be one of {', '.join(repr(c) for c in LINK_KEYS)}, got "
                f"{shorten(repr(kind))}"
            )
        keys = LINK_KEYS[kind]
        _table(where, t, keys)
        for key in keys:
            if key not in t:
                raise ParameterError(
                    f"{where}.{key} is missing (a {kind} needs {', '.join(keys[1:])})"
                )
        pair = t["blocks"]
        if not isinstance(pair, list) or len(pair) != 2:
            raise ParameterError(f"{where}.blocks must be a pair [i, j] of block indices")
        i, j = (_index(f"{where}.blocks[{c}]", pair[c], n) for c in (0, 1))
        if i == j:
            raise ParameterError(f"{where}.blocks = [{i}, {j}] joins a block to itself")
        nums = {key: _number(f"{where}.{key}", t[key]) for key in keys[2:]}
        for key in ("stiffness", "damping"):
            if key in nums and not nums[key] > 0:
                raise ParameterError(f"{where}.{key} must be > 0, got {shorten(nums[key])}")
        out.append(Link(kind, (i, j), **nums))
    return tuple(out)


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
    ``wormsym.design.EXAMPLE_POINT``; the blocks start at ``x = (0, 0)`` with
    ``x1' = u1 - v1``, ``x2' = u1 + v1``. Read from the data file ``crawlers/paper.toml``,
    which the pipeline generates (``wormsym.design.paper_model_source``, exact values;
    a test keeps the file up to date). This is the model that ``wormsym simulate`` with
    the README's flags simulates.
    """
    return _paper_model()


@cache
def _paper_model() -> Crawler:
    return read_model(MODEL_DIR / PAPER_FILE)


def builtin_models() -> dict[str, str]:
    """``name -> description`` of the built-in models (the paper's worm first)."""
    out = {
        "paper": "Hyun & Verriest's two-piece worm with the optimal force at the README's "
        "example point"
    }
    for path in sorted(MODEL_DIR.glob("*.toml")):
        if path.name == PAPER_FILE:
            continue
        m = read_model(path)
        out[path.stem] = m.description or m.name
    return out


def builtin_path(name: str) -> Path | None:
    """The TOML file of the built-in model ``name`` (``wormsym models --show``), or None."""
    if name == "paper":
        return MODEL_DIR / PAPER_FILE
    if "/" in name or name.endswith(".toml"):
        return None
    stems = {p.stem for p in MODEL_DIR.glob("*.toml") if p.name != PAPER_FILE}
    return MODEL_DIR / f"{name}.toml" if name in stems else None


def load_model(source: str | Path) -> Crawler:
    """A model from a file path or a built-in name (``wormsym models`` lists them)."""
    s = str(source)
    if s == "paper":
        return paper_model()
    if "\0" in s:
        raise ParameterError(f"--model {shorten(repr(s))} must not contain a NUL character")
    if s.endswith(("/", os.sep)):  # Path() would drop the slash and read the file
        raise ParameterError(
            f"--model {shorten(repr(s))} ends with '/', which names a folder; a model is a "
            "TOML file (drop the trailing slash) or a built-in name"
        )
    plain = "/" not in s and not s.endswith(".toml")
    builtin = builtin_path(s) if plain else None
    if builtin is not None:
        return read_model(builtin)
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


def models_listing() -> str:
    """What ``wormsym models`` prints: one built-in model per line."""
    items = builtin_models()
    width = max(map(len, items))
    return "\n".join(f"{k:{width}s}  {v}" for k, v in items.items())
