"""STEP 1 (second part): the excursion ``E(T)``, the function ``h`` and the constraint.

Paper: ``eqn_excursion_compute``, ``eqn_excursion_compute_final`` and
``eqn_excursion_compute_final_L``. The paper only names ``h(T1, u1, v1, Tmin)``
("collects the constant terms"); here it is derived in closed form.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from . import boundary, gait
from .calculus import integrate_piece, tidy
from .symbols import H1, JH, JI, G_end, JGa, JGb, L, Tmin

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
    dih = sp.solve(sp.Eq(E.subs(JI, D_IH + JH), L), D_IH)[0]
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


@dataclass(frozen=True)
class AttainableResult:
    """The excursion interval that admissible ``H`` and ``I`` reach, and a choice meeting L.

    With ``F in [f_bw, f_u]`` and the end value ``H(t1+T1)`` fixed, ``J_H = int H dt =
    int_0^T1 (T1 - s) F(t1 + s) ds`` is largest when ``F = f_u`` comes first and
    smallest when it comes last (the weight ``T1 - s`` decreases); the same holds for
    ``J_I``. A single ``f_u`` arc of length ``sigma`` starting at ``p`` spans the whole
    range, linearly in ``p``.

    Attributes
    ----------
    sigma_H, sigma_I : sympy.Expr
        Lengths of the ``f_u`` arcs of case 1 and case 3 (the rest is ``f_bw``).
    J_H_of_p, J_I_of_p : sympy.Expr
        ``J_H`` and ``J_I`` as functions of the arc start ``p`` (symbol ``p``).
    D_min, D_max : sympy.Expr
        Range of ``J_I - J_H``.
    E_min, E_max : sympy.Expr
        Range of ``E(T)`` for the bang-bang ``G`` of STEP 3 (``J_Ga, J_Gb`` inserted).
    lam : sympy.Expr
        ``lambda in [0, 1]`` with ``E = L`` for ``p_H = lambda (T1 - sigma_H)``,
        ``p_I = (1 - lambda)(T3 - sigma_I)``.
    p_H, p_I : sympy.Expr
        The arc starts (relative to ``t1`` and ``t3``) that meet ``E(T) = L``.
    """

    sigma_H: sp.Expr
    sigma_I: sp.Expr
    J_H_of_p: sp.Expr
    J_I_of_p: sp.Expr
    D_min: sp.Expr
    D_max: sp.Expr
    E_min: sp.Expr
    E_max: sp.Expr
    lam: sp.Expr
    p_H: sp.Expr
    p_I: sp.Expr


p_arc = sp.Symbol("p", real=True)


def _J_one_arc(length: sp.Expr, sigma: sp.Expr, p: sp.Expr) -> sp.Expr:
    """``int_0^length X(s) ds`` for ``X' = f_bw + (f_u - f_bw) 1[p, p + sigma]``, ``X(0) = 0``."""
    from .symbols import f_bw, f_u

    s = sp.Symbol("s", real=True)
    k = f_u - f_bw
    x1 = f_bw * s
    x2 = f_bw * s + k * (s - p)
    x3 = f_bw * s + k * sigma
    return sp.expand(
        sp.integrate(x1, (s, 0, p))
        + sp.integrate(x2, (s, p, p + sigma))
        + sp.integrate(x3, (s, p + sigma, length))
    )


@cache
def attainable() -> AttainableResult:
    """Derive the attainable ``E`` interval and an ``(H, I)`` pair with ``E(T) = L``."""
    from . import optimal
    from .symbols import T1, T3, f_bw, f_u

    b = boundary.derive()
    dur = gait.durations()
    T3e = dur[T3]
    sH = tidy((b.H_end - f_bw * T1) / (f_u - f_bw))
    sI = tidy((b.I_end - f_bw * T3e) / (f_u - f_bw))
    JHp = tidy(_J_one_arc(T1, sH, p_arc))
    JIp = tidy(_J_one_arc(T3e, sI, p_arc))
    # J decreases in p: the f_u arc first gives the largest J
    assert sp.cancel(sp.diff(JHp, p_arc) + (f_u - f_bw) * sH) == 0
    D_min = tidy(JIp.subs(p_arc, T3e - sI) - JHp.subs(p_arc, 0))
    D_max = tidy(JIp.subs(p_arc, 0) - JHp.subs(p_arc, T1 - sH))
    e = derive()
    op = optimal.derive()
    E_of_D = e.E.subs(JI, D_IH + JH).subs({JGa: op.J_Ga, JGb: op.J_Gb})
    assert not sp.expand(E_of_D).has(JH)
    E_min = tidy(E_of_D.subs(D_IH, D_min))
    E_max = tidy(E_of_D.subs(D_IH, D_max))
    lam = sp.Symbol("lambda", real=True)
    pH, pI = lam * (T1 - sH), (1 - lam) * (T3e - sI)
    D_lam = JIp.subs(p_arc, pI) - JHp.subs(p_arc, pH)
    D_need = e.D_IH.subs({JGa: op.J_Ga, JGb: op.J_Gb})
    lam_e = tidy(sp.solve(sp.Eq(D_lam, D_need), lam)[0])
    return AttainableResult(
        sigma_H=sH,
        sigma_I=sI,
        J_H_of_p=JHp,
        J_I_of_p=JIp,
        D_min=D_min,
        D_max=D_max,
        E_min=E_min,
        E_max=E_max,
        lam=lam_e,
        p_H=tidy(pH.subs(lam, lam_e)),
        p_I=tidy(pI.subs(lam, lam_e)),
    )
