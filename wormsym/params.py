"""Validated numeric parameters of the worm and of its gait.

Every check raises :class:`ParameterError`, whose message names the violated
condition with the paper's symbols, so that a user (or the CLI) can act on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from fractions import Fraction
from numbers import Real

from .labels import CONSTANT_RULES, ETA_MESSAGE

Number = int | float | Fraction


class ParameterError(ValueError):
    """A parameter violates a condition of the model; the message names it."""


@dataclass(frozen=True)
class Parameter:
    """One input of the gait (a row of :data:`GAIT_PARAMETERS`).

    Attributes
    ----------
    name : str
        Name in the API, the CLI (``dest``), exported code and ``numeric``.
    symbol : str
        Name of the SymPy symbol in :mod:`wormsym.symbols` (attached there, lazily for
        SymPy-free callers).
    option : str
        The CLI option.
    help : str
        The CLI help text.
    rule : str
        The condition it must satisfy (the checks are :data:`wormsym.labels.CONSTANT_RULES`
        and :data:`wormsym.labels.GAIT_BOUNDS`; this is their statement for people).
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
        "upper bound of the actuator force, f_u > f_bw",
        "f_u > f_bw (eta > 1; eqn_bound_final_eta prints eta >= 1, but eta = 1 admits no gait)",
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


def as_number(name: str, value: object) -> Number:
    """Return ``value`` as a finite real number (int, float or Fraction).

    Strings such as ``"9/4"``, ``"2.5"`` or ``"3"`` are parsed exactly.

    Raises
    ------
    ParameterError
        If the value is not a real number, or not finite.
    """
    if isinstance(value, bool):
        raise ParameterError(f"{name} must be a real number, got a bool ({value!r})")
    if isinstance(value, str):
        text = value.strip()
        if not text.isascii():
            raise ParameterError(f"{name} must be written with ASCII digits, got {value!r}")
        try:
            parsed = Fraction(text)
        except (ValueError, ZeroDivisionError):
            try:
                parsed = float(text)
            except ValueError:
                raise ParameterError(
                    f"{name} must be a number or a fraction like 9/4, got {value!r}"
                ) from None
        value = parsed
    if isinstance(value, Fraction | int):
        return value
    if isinstance(value, Real):
        x = float(value)
        if not math.isfinite(x):
            raise ParameterError(f"{name} must be finite, got {value!r}")
        return x
    raise ParameterError(f"{name} must be a real number, got {type(value).__name__} {value!r}")


def _show(x: Number) -> str:
    """A number for a message (a float for huge or long rationals)."""
    if isinstance(x, Fraction) and x.denominator != 1:
        return f"{x}" if len(str(x)) <= 24 else f"{float(x):.12g}" if abs(x) < 1e300 else "huge"
    if isinstance(x, int) and len(str(x)) > 24:
        return f"{float(x):.12g}" if abs(x) < 10**300 else f"an integer of {len(str(x))} digits"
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
    L : number
        Excursion limit ``E(T) = L``, ``L > 0``.
    T1 : number
        Duration of case 1, ``0 < T1 < T rho/(1+rho)`` (``eqn_bound_final_T1``).
    u1, v1 : number
        Centre-of-mass and half relative velocity at ``t1``.
    Tmin : number
        Time after ``t2`` at which ``d`` is minimal, ``0 < Tmin < T2``.

    Notes
    -----
    Only the physical constants are checked here (:data:`wormsym.labels.CONSTANT_RULES`,
    the same rules as :mod:`wormsym.numeric`, decided exactly); the conditions for a feasible
    six-mode gait (``eqn_bound_final_T1``, ``eqn_bound_final_u``,
    ``eqn_bound_final_v``, ``eqn_bound_final_Tmin``) are derived, and checked, by
    :func:`wormsym.bounds.check_feasible`.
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


assert tuple(f.name for f in fields(GaitParameters)) == GAIT_NAMES  # one order
