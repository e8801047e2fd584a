"""Validated numeric parameters of the worm and of its gait.

Every check raises :class:`ParameterError`, whose message names the violated
condition with the paper's symbols, so that a user (or the CLI) can act on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from fractions import Fraction
from numbers import Real

Number = int | float | Fraction


class ParameterError(ValueError):
    """A parameter violates a condition of the model; the message names it."""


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


def _positive(name: str, x: Number) -> None:
    if not x > 0:
        raise ParameterError(f"{name} > 0 is violated: {name} = {x}")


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
        Upper bound of the actuator force, ``f_u >= f_bw`` (``eqn_bound_final_eta``).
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
    Only the physical constants are checked here; the conditions for a feasible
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
        Friction(self.f_fw, self.f_bw)
        _positive("T", self.T)
        _positive("L", self.L)
        if self.f_u < self.f_bw:
            raise ParameterError(
                f"f_u >= f_bw (eta >= 1, eqn_bound_final_eta) is violated: "
                f"f_u = {self.f_u}, f_bw = {self.f_bw}"
            )
        if self.f_fw == self.f_bw:
            raise ParameterError(
                "f_bw > f_fw is needed for a forward gait (beta > 0); "
                f"got f_fw = f_bw = {self.f_bw}"
            )

    def as_dict(self) -> dict[str, Number]:
        """The parameters as a ``{name: value}`` dict, in CLI order."""
        return {fld.name: getattr(self, fld.name) for fld in fields(self)}
