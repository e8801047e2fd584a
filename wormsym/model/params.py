"""Validated numeric parameters of the worm and of its gait.

Every check raises :class:`ParameterError`, whose message names the violated
condition with the paper's symbols, so that a user (or the CLI) can act on it.

The five physical constants ``T, f_bw, f_fw, f_u, L`` travel as one typed value,
:class:`Constants`, through every layer (the optimiser's :class:`~wormsym.optimize.problem.Problem`,
the paper's second problem, the reproduction's :data:`wormsym.paper.reproduce.PAPER`);
:class:`GaitParameters` adds the paper's gait variables ``T1, u1, v1, Tmin`` and its
stricter rule ``f_u > f_bw``. The modes of the optimiser and of the simulator are
:data:`Objective`, :data:`Excursion`, :data:`Cost` and :data:`Route`, with their values
in :data:`OBJECTIVES`, :data:`EXCURSIONS`, :data:`COSTS` and :data:`ROUTES`.
"""

from __future__ import annotations

import math
import re
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields
from dataclasses import replace as _replace
from fractions import Fraction
from numbers import Real
from typing import Any, Literal, get_args

from wormsym.model.labels import (
    BOUND_LABEL,
    CONSTANT_RULES,
    ETA_MESSAGE,
    GAIT_BOUNDS,
    show_number,
    unattainable_message,
)

Number = int | float | Fraction

#: what the optimiser minimises or maximises: ``P_u`` (energy) or ``V`` (speed)
Objective = Literal["energy", "speed"]
#: the excursion condition of a gait: ``E(T) = L`` (equal) or ``E(T) <= L`` (at-most)
Excursion = Literal["equal", "at-most"]
#: the work the energy problem charges: the net signed actuator work (the paper's), its
#: positive part (no work recovered) or its absolute value (braking costs too)
Cost = Literal["net", "positive", "absolute"]
#: the simulator's route, one meaning per value on every path (``wormsym simulate
#: --route``, :func:`wormsym.design.simulate_gait`, :func:`wormsym.simulate.simulate`,
#: :func:`wormsym.simulate.crawler.simulate_model`): the event-driven simulator in exact
#: rational arithmetic, the same event-driven algorithm in doubles, scipy's
#: ``solve_ivp`` with mode switching, each mode's closed form in doubles, the same
#: closed forms in interval arithmetic with every number enclosed (crawler models), or the
#: inertia-free limit of prescribed strokes (masses -> 0, exact; the glossary,
#: ``book/guide/glossary.md``)
Route = Literal["rational", "double", "ivp", "closed-form", "verified", "quasistatic"]

#: the values of :data:`Objective`, in order (the CLI's ``--problem`` choices)
OBJECTIVES: tuple[Objective, ...] = get_args(Objective)
#: the values of :data:`Excursion`, in order (the CLI's ``--excursion`` choices)
EXCURSIONS: tuple[Excursion, ...] = get_args(Excursion)
#: the values of :data:`Cost`, in order (the CLI's ``--cost`` choices; ``net`` the default)
COSTS: tuple[Cost, ...] = get_args(Cost)
#: the values of :data:`Route`, in order (the CLI's ``--route`` choices)
ROUTES: tuple[Route, ...] = get_args(Route)
#: each route in words (the ``--help`` of ``--route`` and the JSON Schema say these)
ROUTE_WORDS: dict[Route, str] = {
    "rational": "event-driven, rational arithmetic",
    "double": "event-driven, double-precision arithmetic",
    "ivp": "solve_ivp (DOP853) with mode switching",
    "closed-form": "each mode's closed form (matrix exponential) in doubles, events by root "
    "finding",
    "verified": "each mode's closed form in interval arithmetic (arb balls), every number "
    "enclosed, events by interval Newton",
    "quasistatic": "the inertia-free limit of prescribed strokes (masses -> 0: force balance "
    "at each instant), rational arithmetic",
}
#: the arithmetic of an evaluator: exact rationals (Fractions) or floats with an error bound
Arithmetic = Literal["rational", "float"]
#: the values of :data:`Arithmetic`, in order (the CLI's ``--arithmetic`` choices)
ARITHMETICS: tuple[Arithmetic, ...] = get_args(Arithmetic)


class ParameterError(ValueError):
    """A parameter violates a condition of the model; the message names it."""


class NoGaitFoundError(ParameterError):
    """The input meets every stated condition, but the search found no admissible gait.

    A :class:`ParameterError` (one line naming what was tried), told apart on the command
    line by its exit status: 3, not the 2 of an input that violates a condition.
    """


@dataclass(frozen=True)
class Parameter:
    """One input of the gait (a row of :data:`GAIT_PARAMETERS`).

    Attributes
    ----------
    name : str
        Name in the API, the CLI (``dest``), exported code and ``numeric``.
    symbol : str
        Name of the SymPy symbol in :mod:`wormsym.model.symbols` (attached there, lazily for
        SymPy-free callers).
    option : str
        The CLI option.
    help : str
        The CLI help text.
    rule : str
        The condition it must satisfy (the checks are :data:`wormsym.model.labels.CONSTANT_RULES`
        and :data:`wormsym.model.labels.GAIT_BOUNDS`; this is their statement for people).
    """

    name: str
    symbol: str
    option: str
    help: str
    rule: str


#: The gait parameters, in the order every evaluator, export and CLI command takes them:
#: the one table from which ``symbols.PARAMETERS``, ``numeric.PARAMS``, the CLI options
#: and ``second_problem`` are built.
GAIT_PARAMETERS: tuple[Parameter, ...] = (
    Parameter("T", "T", "--T", "period T > 0", "T > 0"),
    Parameter("f_bw", "f_bw", "--f-bw", "backward friction f_bw > f_fw", "f_bw > f_fw"),
    Parameter("f_fw", "f_fw", "--f-fw", "forward friction f_fw > 0", "f_fw > 0"),
    Parameter(
        "f_u",
        "f_u",
        "--f-u",
        "upper bound of the actuator force, f_u > f_bw (the paper's gait; any gait: f_u >= f_bw)",
        "f_u > f_bw for the paper's six-mode gait (eta > 1; eqn_bound_final_eta prints "
        "eta >= 1, but eta = 1 admits no such gait); any gait (Constants, wormsym optimize) "
        "needs only f_u >= f_bw",
    ),
    Parameter("L", "L", "--L", "excursion limit L = E(T) > 0", "L > 0"),
    Parameter("T1", "T1", "--T1", "duration of case 1", "0 < T1 < T1_hi (eqn_bound_final_T1)"),
    Parameter(
        "u1",
        "u1",
        "--u1",
        "centre-of-mass velocity u(t1)",
        "u1_lo <= u1 <= u1_hi (eqn_bound_final_u)",
    ),
    Parameter(
        "v1",
        "v1",
        "--v1",
        "half relative velocity v(t1)",
        "v1_lo <= v1 <= v1_hi (eqn_bound_final_v)",
    ),
    Parameter(
        "Tmin",
        "T_min",
        "--Tmin",
        "time after t2 at which d is minimal",
        "Tmin_lo <= Tmin <= Tmin_hi (eqn_bound_final_Tmin)",
    ),
)

#: the parameter names, in order
GAIT_NAMES: tuple[str, ...] = tuple(p.name for p in GAIT_PARAMETERS)


#: an ASCII decimal (``2``, ``-2.5``, ``.5e-3``) or a fraction of integers (``-7/2``)
_NUMBER = re.compile(
    r"\s*[+-]?(?:(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?|\d+\s*/\s*\d+)\s*", re.ASCII
)
_WORDS = re.compile(r"\s*[+-]?(?:inf|infinity|nan)\s*", re.ASCII | re.IGNORECASE)
MAX_CHARS = 1000  # longer numbers are refused before parsing (no slow bignum work)
MAX_EXP = 10_000  # |exponent| beyond this is refused before parsing (10**exp is built)
DOUBLE_TINY, DOUBLE_HUGE = Fraction(sys.float_info.min), Fraction(sys.float_info.max)


def shorten(text: object, width: int = 40) -> str:
    """``text`` (or its ``str``) for an error message: at most ``width`` characters.

    The one helper that keeps error lines short: a long value (a 5,000-digit number, a
    huge list, a long path) is cut in the middle, ``"12345...67890 (5000 characters)"``;
    text with line breaks is put on one line first; an int too long for ``str`` is
    described by its size.
    """
    if isinstance(text, int) and not isinstance(text, bool) and text.bit_length() > 3000:
        return f"an integer of about {int(text.bit_length() * 0.30103)} digits"
    s = text if isinstance(text, str) else str(text)
    s = " ".join(s.split()) if "\n" in s or "\r" in s else s
    if len(s) <= width:
        return s
    keep = max(width - 24, 8)
    return f"{s[: keep // 2 + keep % 2]}...{s[len(s) - keep // 2 :]} ({len(s)} characters)"


def parse_number(name: str, text: str, *, double_range: bool = True) -> Fraction:
    """A written number as an exact Fraction, or a one-line :class:`ParameterError`.

    The one parser of numbers given as text (the CLI's options, :func:`as_number`'s
    strings and the numbers of model files, :mod:`wormsym.model.crawler`). ASCII decimals
    and fractions only (``9/4``, ``-7/2``, ``2.5e-3``; no Unicode digits, no ``_``),
    finite, at most ``MAX_CHARS`` characters, and a decimal exponent of at most ``MAX_EXP``
    in magnitude (refused before ``10**exp`` is built, so that ``"1e999999999"`` is an
    error at once, not minutes of bignum work). With ``double_range`` the value must also
    be zero or within the range of a double (``2.2e-308 <= |x| <= 1.8e308``), so that
    every command, float or exact, can take it; the message says whether it overflows or
    underflows. Offending values are shown shortened (:func:`shorten`).
    """
    if not isinstance(text, str) or not text.isascii():
        raise ParameterError(
            f"{name} must be written with ASCII digits (a number or a fraction like 9/4), "
            f"got {shorten(repr(text))}"
        )
    if _WORDS.fullmatch(text):
        raise ParameterError(f"{name} must be finite, got {text.strip()!r}")
    if len(text) > MAX_CHARS or not _NUMBER.fullmatch(text):
        raise ParameterError(
            f"{name} must be a number or a fraction like 9/4 (ASCII, at most {MAX_CHARS} "
            f"characters), got {shorten(repr(text))}"
        )
    mant, _, exp = text.strip().lower().partition("e")
    rng = "zero or 2.2e-308 <= |x| <= 1.8e308, the range of a double"
    if exp and abs(int(exp)) > MAX_EXP and mant.strip("+-0.") != "":
        flow = "overflow" if int(exp) > 0 else "underflow"
        why = f"{flow}: {rng}" if double_range else f"a decimal exponent of at most {MAX_EXP}"
        raise ParameterError(f"{name} = {shorten(text.strip())} is out of range ({why})")
    try:
        x = Fraction(text.replace(" ", ""))
    except ZeroDivisionError:
        raise ParameterError(
            f"{name} = {shorten(text.strip())}: division by zero ({name} must be a fraction "
            "with a nonzero denominator)"
        ) from None
    if double_range and x != 0 and not DOUBLE_TINY <= abs(x) <= DOUBLE_HUGE:
        flow = "overflow" if abs(x) > DOUBLE_HUGE else "underflow"
        raise ParameterError(f"{name} = {shorten(text.strip())} is out of range ({flow}: {rng})")
    return x


def as_number(name: str, value: object) -> Number:
    """Return ``value`` as a finite real number (int, float or Fraction).

    Strings such as ``"9/4"``, ``"2.5"`` or ``"3"`` are parsed exactly, by
    :func:`parse_number` (without its double-range condition: an exact value may exceed
    a double, as an int may).

    Raises
    ------
    ParameterError
        If the value is not a real number, or not finite.
    """
    if isinstance(value, bool):
        raise ParameterError(f"{name} must be a real number, got a bool ({value!r})")
    if isinstance(value, str):
        value = parse_number(name, value, double_range=False)
    if isinstance(value, Fraction | int):
        return value
    if isinstance(value, Real):
        x = float(value)
        if not math.isfinite(x):
            raise ParameterError(f"{name} must be finite, got {value!r}")
        return x
    raise ParameterError(
        f"{name} must be a real number, got {type(value).__name__} {shorten(repr(value))}"
    )


def _show(x: Number) -> str:
    """A number for a message (a float for huge or long rationals; never all the digits)."""
    if isinstance(x, Fraction) and x.denominator == 1:
        x = x.numerator
    if isinstance(x, Fraction):
        short = max(x.numerator.bit_length(), x.denominator.bit_length()) < 200
        if short and len(str(x)) <= 24:
            return f"{x}"
        return f"{float(x):.12g}" if abs(x) < 1e300 else "huge"
    if isinstance(x, int) and not isinstance(x, bool) and x.bit_length() > 80:
        if x.bit_length() < 997:  # |x| < 10**300: a float shows it
            return f"{float(x):.12g}"
        return f"an integer of about {int(x.bit_length() * 0.30103)} digits"
    return f"{x}"


def _positive(name: str, x: Number) -> None:
    if not x > 0:
        raise ParameterError(f"{name} > 0 is violated: {name} = {_show(x)}")


@dataclass(frozen=True)
class Friction:
    """The worm's physical constants (unit masses, as in the paper).

    Parameters
    ----------
    f_fw, f_bw : number
        Coulomb friction in forward and backward motion (``eqn_friction``);
        ``f_bw >= f_fw > 0``.
    m1, m2 : number, optional
        Block masses, default 1 (the paper's normalisation ``m_i = 1``).
    """

    f_fw: Number
    f_bw: Number
    m1: Number = 1
    m2: Number = 1

    def __post_init__(self) -> None:
        for fld in fields(self):
            object.__setattr__(self, fld.name, as_number(fld.name, getattr(self, fld.name)))
        _positive("f_fw", self.f_fw)
        _positive("f_bw", self.f_bw)
        _positive("m1", self.m1)
        _positive("m2", self.m2)
        if self.f_fw > self.f_bw:
            raise ParameterError(
                f"f_bw >= f_fw is violated (friction must be larger backward): "
                f"f_fw = {self.f_fw}, f_bw = {self.f_bw}"
            )


def _ratio(a: Number, b: Number) -> Number:
    """``a / b``, exact (a Fraction) when both are exact, else a float."""
    if isinstance(a, int | Fraction) and isinstance(b, int | Fraction):
        return Fraction(a) / Fraction(b)
    return a / b


#: the physical constants, in the parameter table's order (the first five of
#: :data:`GAIT_NAMES`)
CONSTANT_NAMES: tuple[str, ...] = ("T", "f_bw", "f_fw", "f_u", "L")


@dataclass(frozen=True)
class Constants:
    """The five physical constants of the worm and its task: ``T, f_bw, f_fw, f_u, L``.

    The one typed form of the constants in every layer: :class:`GaitParameters` holds them
    (``GaitParameters.constants``), the optimiser's
    :class:`~wormsym.optimize.problem.Problem` and the paper's second problem
    (:mod:`wormsym.paper.second_problem`) take them, and the paper's own values are
    :data:`wormsym.paper.reproduce.PAPER`.

    Numbers keep their type (:func:`as_number`): an int or a
    :class:`~fractions.Fraction` stays exact, a float stays a float; strings such as
    ``"1/10"`` are parsed exactly. Checked on construction, in this order; each violation
    is one :class:`ParameterError` naming the condition: every value finite, ``T > 0``,
    ``f_fw > 0``, ``L > 0``, ``f_bw > f_fw`` (``beta > 0``: friction larger backward,
    ``eqn_friction``), ``f_u >= f_bw``.

    Parameters
    ----------
    T : number
        Period, ``T > 0``.
    f_bw, f_fw : number
        Backward and forward friction, ``f_bw > f_fw > 0`` (``eqn_friction``).
    f_u : number
        Upper bound of the actuator force, ``f_u >= f_bw``.
    L : number
        Excursion limit (``E(T) = L`` or ``E(T) <= L``), ``L > 0``.

    Notes
    -----
    ``f_u >= f_bw`` is the rule of *any* gait (the optimiser's, :mod:`wormsym.optimize`):
    at ``f_u = f_bw`` a gait still moves (a relay gait pumping at ``f_bw``). The paper's
    six-mode gait needs more, ``f_u > f_bw`` (``eta > 1``): at ``eta = 1`` its ``T1``
    interval of ``eqn_bound_final_T1`` is empty. :class:`GaitParameters` checks that
    stricter rule (:data:`wormsym.model.labels.CONSTANT_RULES`) on top, so the constants of
    a :class:`GaitParameters` are always valid :class:`Constants`, not conversely.

    Examples
    --------
    >>> from fractions import Fraction
    >>> c = Constants(T=10, f_bw=1, f_fw=Fraction(1, 10), f_u=5, L=28)
    >>> c.rho, c.eta
    (Fraction(1, 10), Fraction(5, 1))
    >>> c.replace(L=30).as_floats()
    Constants(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=30.0)
    """

    T: Number
    f_bw: Number
    f_fw: Number
    f_u: Number
    L: Number

    def __post_init__(self) -> None:
        for fld in fields(self):
            object.__setattr__(self, fld.name, as_number(fld.name, getattr(self, fld.name)))
        _positive("T", self.T)
        _positive("f_fw", self.f_fw)
        _positive("L", self.L)
        if not self.f_bw > self.f_fw:
            raise ParameterError(
                f"f_bw > f_fw is violated (a forward gait needs beta > 0): "
                f"f_fw = {_show(self.f_fw)}, f_bw = {_show(self.f_bw)}"
            )
        if not self.f_u >= self.f_bw:
            raise ParameterError(
                f"f_u >= f_bw is violated: f_u = {_show(self.f_u)}, f_bw = {_show(self.f_bw)}"
            )

    @property
    def rho(self) -> Number:
        """``rho = f_fw / f_bw`` (exact for exact constants), in ``(0, 1)``."""
        return _ratio(self.f_fw, self.f_bw)

    @property
    def eta(self) -> Number:
        """``eta = f_u / f_bw`` (exact for exact constants), ``>= 1``."""
        return _ratio(self.f_u, self.f_bw)

    def astuple(self) -> tuple[Number, Number, Number, Number, Number]:
        """``(T, f_bw, f_fw, f_u, L)``: the parameter table's order (:data:`GAIT_NAMES`)."""
        return (self.T, self.f_bw, self.f_fw, self.f_u, self.L)

    def as_floats(self) -> Constants:
        """The same constants as floats (checked again: a tiny exact value may round to 0).

        Raises
        ------
        ParameterError
            A value beyond the range of a double, or one that rounds to violate a rule.
        """
        if all(type(x) is float for x in self.astuple()):
            return self
        out = {}
        for name, x in zip(CONSTANT_NAMES, self.astuple(), strict=True):
            try:
                out[name] = float(x)
            except OverflowError:
                raise ParameterError(
                    f"{name} must fit in a double (|{name}| <= 1.8e308), got {_show(x)}"
                ) from None
        return Constants(**out)

    def replace(self, **changes: object) -> Constants:
        """A copy with some constants changed (``dataclasses.replace``), checked again."""
        return _replace(self, **changes)


assert tuple(f.name for f in fields(Constants)) == CONSTANT_NAMES  # one order


@dataclass(frozen=True)
class GaitParameters:
    """All inputs of the paper's first optimisation problem.

    Parameters
    ----------
    T : number
        Period, ``T > 0``.
    f_bw, f_fw : number
        Backward and forward friction, ``f_bw >= f_fw > 0`` (``eqn_friction``).
    f_u : number
        Upper bound of the actuator force, ``f_u > f_bw``. The paper's
        ``eqn_bound_final_eta`` reads ``eta >= 1``; at ``eta = 1`` the derived ``T1``
        interval ``0 < T1 <= T rho/(1+rho) (eta-1)/(eta+1)`` is empty, so ``eta > 1``.
        (Stricter than :class:`Constants`, whose ``f_u >= f_bw`` is the rule of any gait.)
    L : number
        Excursion limit ``E(T) = L``, ``L > 0``.
    T1 : number
        Duration of case 1, ``0 < T1 < T rho/(1+rho)`` (``eqn_bound_final_T1``).
    u1, v1 : number
        Centre-of-mass and half relative velocity at ``t1``.
    Tmin : number
        Time after ``t2`` at which ``d`` is minimal, ``0 < Tmin < T2``.

    The nine fields keep the parameter table's order (:data:`GAIT_NAMES`), the order every
    evaluator takes; the first five are ``constants``, and ``from_constants``
    builds the point from a :class:`Constants` and the four gait variables.

    Notes
    -----
    Only the physical constants are checked here (:data:`wormsym.model.labels.CONSTANT_RULES`,
    the same rules as :mod:`wormsym.numeric`, decided exactly); the conditions for a feasible
    six-mode gait (``eqn_bound_final_T1``, ``eqn_bound_final_u``,
    ``eqn_bound_final_v``, ``eqn_bound_final_Tmin``) are derived, and checked, by
    :func:`wormsym.derive.bounds.check_feasible`.
    """

    T: Number
    f_bw: Number
    f_fw: Number
    f_u: Number
    L: Number
    T1: Number
    u1: Number
    v1: Number
    Tmin: Number

    def __post_init__(self) -> None:
        for fld in fields(self):
            object.__setattr__(self, fld.name, as_number(fld.name, getattr(self, fld.name)))
        ops = {">": lambda a, b: a > b, ">=": lambda a, b: a >= b, "!=": lambda a, b: a != b}
        for left, rel, right, name in CONSTANT_RULES:  # exact comparisons
            a = getattr(self, left)
            b = getattr(self, right) if isinstance(right, str) else right
            if not ops[rel](a, b):
                shown = ", ".join(
                    f"{k} = {_show(getattr(self, k))}"
                    for k in ((left, right) if isinstance(right, str) else (left,))
                )
                if name == ETA_MESSAGE:
                    raise ParameterError(f"{ETA_MESSAGE}: {shown}")
                raise ParameterError(f"{name} is violated: {shown}")

    def as_dict(self) -> dict[str, Number]:
        """The parameters as a ``{name: value}`` dict, in CLI order."""
        return {fld.name: getattr(self, fld.name) for fld in fields(self)}

    @property
    def constants(self) -> Constants:
        """The physical constants ``T, f_bw, f_fw, f_u, L`` (valid: these rules are stricter)."""
        return Constants(self.T, self.f_bw, self.f_fw, self.f_u, self.L)

    @classmethod
    def from_constants(
        cls, c: Constants, T1: Number, u1: Number, v1: Number, Tmin: Number
    ) -> GaitParameters:
        """The point of constants ``c`` and gait variables ``T1, u1, v1, Tmin``.

        Raises
        ------
        ParameterError
            If ``c`` violates the six-mode gait's stricter rules (``f_u > f_bw``).
        """
        return cls(*c.astuple(), T1=T1, u1=u1, v1=v1, Tmin=Tmin)


assert tuple(f.name for f in fields(GaitParameters)) == GAIT_NAMES  # one order
assert GAIT_NAMES[: len(CONSTANT_NAMES)] == CONSTANT_NAMES


def check_point(
    values: Mapping[str, Any], bound: Callable[[str], Any], zero: Any = 0
) -> dict[str, tuple[Any, Any]]:
    """Raise :class:`~wormsym.model.params.ParameterError` unless an exact point is feasible.

    The rules are :data:`~wormsym.model.labels.CONSTANT_RULES` and then
    :data:`~wormsym.model.labels.GAIT_BOUNDS` (the gait variables
    in the order ``T1, u1, v1, Tmin``); the error names the violated rule or bound (its
    paper label) and gives the feasible interval. Exact numbers of any type that compares
    exactly (:class:`~fractions.Fraction`, SymPy rationals):
    :func:`wormsym.derive.bounds.check_feasible` and ``wormsym.numeric.evaluate_exact``
    both check here.

    Parameters
    ----------
    values : Mapping
        ``{parameter name: exact value}`` for all nine parameters.
    bound : callable
        ``name -> exact value`` of the bound formulas of the ``GAIT_BOUNDS`` at the point.
    zero : number, default 0
        The lower bound of ``T1``, in the type of the returned intervals.

    Returns
    -------
    dict
        ``variable -> (lower bound, upper bound)`` for ``T1, u1, v1, Tmin``.
    """
    ops = {">": lambda a, b: a > b, ">=": lambda a, b: a >= b, "!=": lambda a, b: a != b}
    for left, rel, right, name in CONSTANT_RULES:
        a = values[left]
        b = values[right] if isinstance(right, str) else right
        if not ops[rel](a, b):
            raise ParameterError(ETA_MESSAGE if name == ETA_MESSAGE else f"{name} is violated")
    iv: dict[str, tuple[Any, Any]] = {}
    for var, _needs, lo_name, hi_name, open_ in GAIT_BOUNDS:
        lo = zero if lo_name is None else bound(lo_name)
        hi = bound(hi_name)
        iv[var] = (lo, hi)
        x = values[var]
        ok = (lo < x < hi) if open_ else (lo <= x <= hi)
        if not ok:
            if lo > hi:
                where = f"the interval is empty ([{show_number(lo)}, {show_number(hi)}])"
            else:
                br = "()" if open_ else "[]"
                where = f"feasible interval {br[0]}{show_number(lo)}, {show_number(hi)}{br[1]}"
            raise ParameterError(
                f"{BOUND_LABEL[var]} is violated: {var} = {show_number(x)}; {where}"
            )
    return iv


def evaluate_formulas(
    params: Mapping[str, int | float | Fraction],
    functions: Mapping[str, Callable[..., object]],
    check: bool = True,
    strict: bool = False,
) -> dict[str, Fraction | bool]:
    """Every formula of ``functions`` at one point in exact rational arithmetic.

    The rules of exact evaluation, shared by the generated evaluators
    (``wormsym.numeric.evaluate_exact``) and the derived ones
    (``wormsym.export.exact.evaluate``), which each pass their own ``functions``.

    Parameters
    ----------
    params : Mapping
        ``{parameter name: int, float or Fraction}`` for all nine parameters; taken at
        their exact values (a float at its binary value).
    functions : Mapping
        ``name -> function(**{"_" + parameter: Fraction})`` for every formula (names
        starting with ``_`` are used by the check only); ``E_min`` and ``E_max`` among
        them.
    check : bool, default True
        Check the existence conditions of STEP 4 first (:func:`check_point`).
    strict : bool, default False
        Also raise if ``L`` is outside the attainable interval ``[E_min, E_max]``.

    Returns
    -------
    dict
        ``name -> Fraction`` for every public formula, and ``L_attainable`` (a bool).

    Raises
    ------
    ParameterError
        An infeasible point (with ``check``), a formula dividing by zero, or (with
        ``strict``) an unattainable ``L``.
    """
    exact = {k: Fraction(v) for k, v in params.items()}
    args = {"_" + k: exact[k] for k in GAIT_NAMES}
    if check:
        check_point(exact, lambda name: Fraction(functions[name](**args)))  # type: ignore[arg-type]
    out: dict[str, Fraction | bool] = {}
    for name, fn in functions.items():
        if name.startswith("_"):
            continue
        try:
            out[name] = Fraction(fn(**args))  # type: ignore[arg-type]
        except ZeroDivisionError:
            raise ParameterError(
                f"{name} is undefined at this point: its formula divides by zero "
                "(an infeasible point? see the STEP 4 conditions)"
            ) from None
    E_lo, E_hi, Lv = out["E_min"], out["E_max"], exact["L"]
    out["L_attainable"] = bool(E_lo <= Lv <= E_hi)  # type: ignore[operator]
    if strict and not out["L_attainable"]:
        raise ParameterError(unattainable_message(Lv, E_lo, E_hi))
    return out
