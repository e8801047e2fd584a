"""STEP 1 (second part): the excursion ``E(T)``, the function ``h`` and the constraint.

Paper: ``eqn_excursion_compute``, ``eqn_excursion_compute_final`` and
``eqn_excursion_compute_final_L``. The paper only names ``h(T1, u1, v1, Tmin)``
("collects the constant terms"); here it is derived in closed form.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from wormsym.derive import boundary, gait
from wormsym.derive.calculus import integrate_piece, linear_root, tidy
from wormsym.model.symbols import H1, JH, JI, G_end, JGa, JGb, L, Tmin

#: ``int_{t3}^{t4} I dt - int_{t1}^{t2} H dt`` (the combination fixed by ``E = L``)
D_IH = sp.Symbol("D_IH", real=True)


@dataclass(frozen=True)
class ExcursionResult:
    """Derived excursion results.

    Attributes
    ----------
    v_t2, v_t3 : sympy.Expr
        ``v`` at the start and end of case 2. ``v < 0`` on case 1 and ``v > 0`` on
        case 3 by the signs of the block velocities; ``v' = F > 0`` on case 2, so
        ``v`` has exactly one zero, at ``t2 + Tmin``, when ``v_t2 < 0 < v_t3``:
        ``d`` is minimal there and, by the mirror symmetry, maximal at
        ``t5 + Tmin`` (``Tmax = Tmin``).
    int_v_case1, int_v_case2a, int_v_case2b, int_v_case3 : sympy.Expr
        ``int v dt`` over ``[t1,t2]``, ``[t2,t2+Tmin]``, ``[t2+Tmin,t3]``, ``[t3,t4]``.
    E : sympy.Expr
        ``E(T) = 2(-int_{t1}^{t2+Tmin} v + int_{t2+Tmin}^{t4} v)`` in terms of the
        integrals ``J_H, J_Ga, J_Gb, J_I`` of ``H, G, I``.
    h : sympy.Expr
        ``h(T1, u1, v1, Tmin)``: ``E = 2h + 2(J_I - J_H) - 2(J_Ga - J_Gb)``.
    D_IH : sympy.Expr
        ``J_I - J_H`` solved from ``E(T) = L`` (``eqn_excursion_compute_final_L``).
    """

    v_t2: sp.Expr
    v_t3: sp.Expr
    int_v_case1: sp.Expr
    int_v_case2a: sp.Expr
    int_v_case2b: sp.Expr
    int_v_case3: sp.Expr
    E: sp.Expr
    h: sp.Expr
    D_IH: sp.Expr


@cache
def derive() -> ExcursionResult:
    """Integrate ``v`` over the half period and split off ``h``."""
    p1, p2, p3 = boundary.half_period()
    bc = boundary.derive()
    dur = gait.durations()
    sub = {H1: bc.H_end, G_end: bc.G_end}
    tm = p2.start + Tmin
    i1 = integrate_piece(p1.v, p1.fn, p1.start, p1.end, JH)
    i2a = integrate_piece(p2.v.subs(sub), p2.fn, p2.start, tm, JGa)
    i2b = integrate_piece(p2.v.subs(sub), p2.fn, tm, p2.end, JGb)
    i3 = integrate_piece(p3.v.subs(sub), p3.fn, p3.start, p3.end, JI)
    i1, i2a, i2b, i3 = (sp.expand(e.subs(dur)) for e in (i1, i2a, i2b, i3))
    E = sp.expand(2 * (-(i1 + i2a) + (i2b + i3)))
    h = sp.expand((E - 2 * (JI - JH) + 2 * (JGa - JGb)) / 2)
    assert not h.has(JI, JH, JGa, JGb), h
    dih = linear_root(E.subs(JI, D_IH + JH) - L, D_IH)  # E is linear in J_I
    return ExcursionResult(
        v_t2=bc.v_t2,
        v_t3=bc.v_t3,
        int_v_case1=i1,
        int_v_case2a=i2a,
        int_v_case2b=i2b,
        int_v_case3=i3,
        E=tidy(E),
        h=tidy(h),
        D_IH=tidy(dih),
    )
