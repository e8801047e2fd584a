"""STEP 1 (first part): boundary conditions of H, G, I and the internal point.

Paper: ``eqn_H``, ``eqn_G``, ``eqn_I`` (the integrals of ``F`` over cases 1-3),
``eqn_H_bound``, ``eqn_G_bound``, ``eqn_I_bound`` (their derivations),
``eqn_H_bound_final``, ``eqn_G_bound_final``, ``eqn_I_bound_final`` (with the
constants ``c1, c2, c3``) and ``eqn_G_internal`` (``v(t2 + Tmin) = 0``).

The velocities over the first half period are the closed forms of
:mod:`wormsym.model.modes` with ``int_{t_i}^t F`` named ``H``, ``G`` or ``I`` and the
initial values of each case taken from the end of the previous one.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from wormsym.derive import gait
from wormsym.derive.calculus import linear_root
from wormsym.model.modes import closed_form
from wormsym.model.symbols import (
    H1,
    I3,
    I_,
    T1,
    T2,
    T3,
    G,
    G_end,
    G_mid,
    H,
    Tmin,
    beta,
    f_bw,
    t,
    t1,
    to_primary,
    u1,
    v1,
)

#: the start times of cases 2, 3, 4 (with T2, T3 kept as symbols)
t2 = t1 + T1
t3 = t2 + T2
t4 = t3 + T3

#: which integral of F each of the first three cases uses, and its end value
INTEGRAL_OF_CASE = {1: (H, H1), 2: (G, G_end), 3: (I_, I3)}


def _name_integral(expr: sp.Expr, fn: sp.FunctionClass) -> sp.Expr:
    """Replace the one ``Integral(F(sigma), (sigma, t_i, t))`` in ``expr`` by ``fn(t)``."""
    ints = [a for a in expr.atoms(sp.Integral) if a.limits[0][2] == t]
    assert len(ints) == 1, ints
    return expr.subs(ints[0], fn(t))


@dataclass(frozen=True)
class CasePiece:
    """The state on one case of the first half period.

    Attributes
    ----------
    case : int
        1, 2 or 3.
    start, end : sympy.Expr
        ``t_i`` and ``t_i + T_i``.
    v, u : sympy.Expr
        Functions of ``t`` containing ``H(t)``, ``G(t)`` or ``I(t)``.
    """

    case: int
    start: sp.Expr
    end: sp.Expr
    v: sp.Expr
    u: sp.Expr

    @property
    def fn(self) -> sp.FunctionClass:
        """The integral of ``F`` used on this case (``H``, ``G`` or ``I``)."""
        return INTEGRAL_OF_CASE[self.case][0]

    def at_end(self, expr: sp.Expr) -> sp.Expr:
        """``expr`` at the end of the case, with the end value of ``H/G/I`` named."""
        fn, end_value = INTEGRAL_OF_CASE[self.case]
        return expr.subs(fn(t), end_value).subs(t, self.end)


@cache
def half_period() -> tuple[CasePiece, CasePiece, CasePiece]:
    """The pieces of cases 1-3, chained by continuity of ``(v, u)``.

    ``T2, T3`` are symbols here; substitute :func:`wormsym.derive.gait.durations`.
    """
    starts = {1: t1, 2: t2, 3: t3}
    ends = {1: t2, 2: t3, 3: t4}
    pieces = []
    vi, ui = v1, u1
    for case in (1, 2, 3):
        cf = closed_form(case)
        ti_, vi_, ui_ = sp.symbols(f"t{case} v{case} u{case}", real=True)
        fn = INTEGRAL_OF_CASE[case][0]
        vexpr = _name_integral(cf.v, fn).subs({ti_: starts[case], vi_: vi})
        uexpr = cf.u.subs({ti_: starts[case], ui_: ui})
        piece = CasePiece(case, starts[case], ends[case], sp.expand(vexpr), sp.expand(uexpr))
        pieces.append(piece)
        vi, ui = sp.expand(piece.at_end(vexpr)), sp.expand(piece.at_end(uexpr))
    return tuple(pieces)  # type: ignore[return-value]


@dataclass(frozen=True)
class BoundaryResult:
    """Derived boundary conditions (STEP 1).

    Attributes
    ----------
    x2dot_t2, x1dot_t3, v_t4 : sympy.Expr
        ``x2'(t2)``, ``x1'(t3)`` and ``v(t4)`` in terms of ``H(t1+T1)``,
        ``G(t2+T2)``, ``I(t3+T3)`` (``eqn_H_bound``, ``eqn_G_bound``, ``eqn_I_bound``).
    H_end, G_end, I_end : sympy.Expr
        ``H(t1+T1)``, ``G(t2+T2)``, ``I(t3+T3)`` solved from ``x2'(t2) = 0``,
        ``x1'(t3) = 0``, ``v(t4) = -v1`` (``eqn_*_bound_final``).
    c1, c2, c3 : sympy.Expr
        The constants with ``H_end = -f_bw T1 + c1``, ``G_end = 2 beta T1 + c2``,
        ``I_end = -f_bw T1 + c3``; each is free of ``T1``.
    G_mid : sympy.Expr
        ``G(t2 + Tmin)`` from ``v(t2 + Tmin) = 0`` (``eqn_G_internal``).
    u_t4_minus_u1 : sympy.Expr
        ``u(t4) - u1``, zero with ``eqn_T2`` (the half-period symmetry).
    v_t2, v_t3 : sympy.Expr
        ``v`` at the start of cases 2 and 3, with the boundary values inserted.
    """

    x2dot_t2: sp.Expr
    x1dot_t3: sp.Expr
    v_t4: sp.Expr
    H_end: sp.Expr
    G_end: sp.Expr
    I_end: sp.Expr
    c1: sp.Expr
    c2: sp.Expr
    c3: sp.Expr
    G_mid: sp.Expr
    u_t4_minus_u1: sp.Expr
    v_t2: sp.Expr
    v_t3: sp.Expr


@cache
def derive() -> BoundaryResult:
    """Solve the boundary and internal-point conditions for ``H, G, I``."""
    p1, p2, p3 = half_period()
    dur = gait.durations()
    # x1' = u - v, x2' = u + v
    x2dot_t2 = sp.expand(p1.at_end(p1.u + p1.v))
    x1dot_t3 = sp.expand(p2.at_end(p2.u - p2.v))
    v_t4 = sp.expand(p3.at_end(p3.v))
    H_e = linear_root(x2dot_t2, H1)
    G_e = linear_root(x1dot_t3.subs(H1, H_e), G_end)
    I_e = linear_root(v_t4.subs({H1: H_e, G_end: G_e}) + v1, I3)
    H_e, G_e, I_e = (sp.expand(e.subs(dur)) for e in (H_e, G_e, I_e))
    c1 = sp.factor(H_e + f_bw * T1)
    c2 = sp.expand(sp.cancel(G_e - 2 * to_primary(beta) * T1))
    c3 = sp.factor(sp.cancel(I_e + f_bw * T1))
    for c in (c1, c2, c3):
        assert not sp.cancel(c).has(T1), c
    # internal point: v(t2 + Tmin) = 0 on case 2
    v_mid = p2.v.subs({H1: H_e}).subs(t, p2.start + Tmin)
    G_m = linear_root(v_mid.subs(G(p2.start + Tmin), G_mid), G_mid)
    u_t4 = p3.at_end(p3.u)
    bc = {H1: H_e, G_end: G_e, I3: I_e}
    v_t2 = sp.expand(p1.at_end(p1.v).subs(bc))
    v_t3 = sp.expand(p2.at_end(p2.v).subs(bc).subs(dur))
    return BoundaryResult(
        x2dot_t2=x2dot_t2,
        x1dot_t3=x1dot_t3,
        v_t4=v_t4,
        H_end=H_e,
        G_end=G_e,
        I_end=I_e,
        c1=c1,
        c2=c2,
        c3=c3,
        G_mid=sp.expand(G_m),
        u_t4_minus_u1=sp.cancel(sp.expand((u_t4 - u1).subs(dur))),
        v_t2=v_t2,
        v_t3=v_t3,
    )


def boundary_values() -> dict[sp.Symbol, sp.Expr]:
    """``{H_end: ..., G_end: ..., I_end: ..., G_mid: ...}`` for substitution."""
    b = derive()
    return {H1: b.H_end, G_end: b.G_end, I3: b.I_end, G_mid: b.G_mid}
