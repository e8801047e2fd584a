"""Periodic gait: the six-mode sequence, its half-period symmetry, ``T2`` and ``T3``.

Paper section "Periodic actuator force": the sequence case 1 -> 2 -> 3 while
``f > 0`` and 4 -> 5 -> 6 while ``f < 0``, the symmetric design
``f(t) = -f(t - T/2)``, and the durations ``eqn_T2``, ``eqn_T3``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from wormsym.derive.calculus import linear_root
from wormsym.model.modes import modes
from wormsym.model.symbols import T1, T2, T3, T4, T5, T6, T, u1

#: the order of the cases in one period of the gait (paper, second assumption)
SEQUENCE = (1, 2, 3, 4, 5, 6)


@dataclass(frozen=True)
class GaitResult:
    """Derived durations of the six-mode gait.

    Attributes
    ----------
    mirror_ok : bool
        Each mode ``k+3`` is the mirror of mode ``k``: same ``u'``, opposite
        ``v'`` (so ``(v, u) -> (-v, u)`` maps the first half period to the second).
    u_end : sympy.Expr
        ``u(t1 + T)`` composed from the six modes, with ``T4..T6 = T1..T3``.
    T2_over_T1_plus_T3 : sympy.Expr
        ``T2 / (T1 + T3)`` from ``u(t1+T) = u(t1)`` alone (the paper's claim
        ``(1 - rho) / (2 rho)``).
    T2, T3 : sympy.Expr
        ``eqn_T2`` and ``eqn_T3`` from ``u(t1+T) = u1`` and ``T1+T2+T3 = T/2``.
    T1_max : sympy.Expr
        The ``T1`` at which ``T3 = 0``; a gait needs ``0 < T1 < T1_max``
        (``eqn_bound_final_T1``).
    """

    mirror_ok: bool
    u_end: sp.Expr
    T2_over_T1_plus_T3: sp.Expr
    T2: sp.Expr
    T3: sp.Expr
    T1_max: sp.Expr


@cache
def derive() -> GaitResult:
    """Derive ``T2`` and ``T3`` from ``u(T/2) = u1`` (``eqn_T2``, ``eqn_T3``), linear in each."""
    m = modes()
    Fs = sp.Symbol("F", positive=True)
    mirror_ok = all(
        sp.expand(m[k + 3].udot - m[k].udot) == 0 and sp.expand(m[k + 3].vdot + m[k].vdot) == 0
        for k in (1, 2, 3)
    )
    durations = dict(zip(SEQUENCE, (T1, T2, T3, T4, T5, T6), strict=True))
    # u' is constant in every mode (no F in it): u is piecewise linear
    assert all(not m[k].udot.has(Fs) for k in SEQUENCE)
    u_end = u1 + sum(m[k].udot * durations[k] for k in SEQUENCE)
    u_end = sp.expand(u_end.subs({T4: T1, T5: T2, T6: T3}))
    S = sp.Symbol("S", positive=True)  # T1 + T3
    # u_end is linear in T2 and T3: each root from the coefficients (linear_root raises
    # unless the equation is of degree one in its unknown, so the solution is unique)
    ratio = linear_root(u_end.subs(T3, S - T1) - u1, T2) / S
    T2_sol = linear_root(u_end.subs(T3, T / 2 - T1 - T2) - u1, T2)
    T2e = sp.factor(T2_sol)
    T3e = sp.factor(T / 2 - T1 - T2_sol)
    T1_max = sp.factor(linear_root(T3e, T1))
    return GaitResult(mirror_ok, u_end, sp.factor(ratio), T2e, T3e, T1_max)


def durations() -> dict[sp.Symbol, sp.Expr]:
    """``{T2: ..., T3: ..., T4: T1, T5: T2, T6: T3}`` in the primary symbols."""
    g = derive()
    return {T2: g.T2, T3: g.T3, T4: T1, T5: g.T2, T6: g.T3}
