"""STEP 3 and STEP 5: the Pontryagin solution for ``G`` and ``P_u`` as a function of ``Tmin``.

Paper: the Hamiltonians ``eqn_G_ham``, the bang-bang force ``eqn_optimal_G`` with
switching times ``tau1``, ``tau2``, and STEP 5 ("a long computation shows that
``P_u`` ends up with a quadratic equation of ``Tmin``"), derived here explicitly.

Local time ``s = t - t2`` on case 2. The reduced problem is
``min J = int_0^Tmin G ds - int_Tmin^T2 G ds`` with ``G' = F``, ``F in [f_bw, f_u]``,
``G(0) = 0``, ``G(Tmin) = G_mid`` (``eqn_G_internal``) and ``G(T2) = G_end``
(``eqn_G_bound_final``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from wormsym.derive import boundary, bounds, excursion, gait, performance
from wormsym.derive.calculus import cancel, fraction_polys, linear_root, poly_integral, tidy
from wormsym.derive.excursion import D_IH
from wormsym.model.symbols import (
    JH,
    JI,
    T1,
    T2,
    T3,
    JGa,
    JGb,
    T,
    Tmin,
    f_bw,
    f_fw,
    f_u,
    tau1,
    tau2,
    u1,
)

s_loc = sp.Symbol("s", real=True)
_lam = sp.Symbol("lambda", real=True)
_G = sp.Symbol("G", real=True)
_Fs = sp.Symbol("F", positive=True)


@dataclass(frozen=True)
class OptimalResult:
    """Derived optimal control of case 2.

    Attributes
    ----------
    hamiltonian1, hamiltonian2 : sympy.Expr
        ``G + lambda F`` (running cost ``+G`` on ``[0, Tmin]``) and ``-G + lambda F``
        (running cost ``-G`` on ``[Tmin, T2]``).
    lambda1_rate, lambda2_rate : sympy.Expr
        ``-dH/dG``: ``-1`` and ``+1``, so the co-states are linear in ``s`` and each
        changes sign at most once: one switch per phase.
    F_low_when_lambda_positive : bool
        Minimising ``H`` over ``F`` gives ``F = f_bw`` where ``lambda > 0`` and
        ``F = f_u`` where ``lambda < 0`` (the coefficient of ``F`` is ``lambda``).
    tau1 : sympy.Expr
        Length of the initial ``f_bw`` arc on ``[0, Tmin]``.
    tau2 : sympy.Expr
        Length of the ``f_u`` arc that starts at ``Tmin``.
    tau1_Tmin_range, tau2_Tmin_range : tuple
        ``(lo, hi)`` in ``Tmin`` for ``0 <= tau1 <= Tmin`` and ``0 <= tau2 <= T2 - Tmin``.
    force : sympy.Piecewise
        The optimal ``F(s)`` on ``[0, T2]``: ``f_bw, f_u, f_bw`` with switches at
        ``tau1`` and ``Tmin + tau2`` (``eqn_optimal_G``).
    J_Ga, J_Gb : sympy.Expr
        ``int G`` over the two phases for the optimal ``G``.
    W_T : sympy.Expr
        ``W_{T,T1}`` for the optimal ``G`` with ``E(T) = L``.
    P_u : sympy.Expr
        ``W_T / (T X)``.
    P_u_coeffs : tuple
        ``(a, b, c)`` with ``P_u = a Tmin^2 + b Tmin + c``.
    Tmin_vertex : sympy.Expr
        ``-b / (2 a)``.
    """

    hamiltonian1: sp.Expr
    hamiltonian2: sp.Expr
    lambda1_rate: sp.Expr
    lambda2_rate: sp.Expr
    F_low_when_lambda_positive: bool
    tau1: sp.Expr
    tau2: sp.Expr
    tau1_Tmin_range: tuple[sp.Expr, sp.Expr]
    tau2_Tmin_range: tuple[sp.Expr, sp.Expr]
    force: sp.Piecewise
    J_Ga: sp.Expr
    J_Gb: sp.Expr
    W_T: sp.Expr
    P_u: sp.Expr
    P_u_coeffs: tuple[sp.Expr, sp.Expr, sp.Expr]
    Tmin_vertex: sp.Expr


def _range_in_Tmin(expr: sp.Expr, upper: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """``Tmin`` interval on which ``0 <= expr <= upper``; ``expr - upper`` linear in Tmin."""
    slope = sp.cancel(sp.diff(expr - upper, Tmin))
    slope0 = sp.cancel(sp.diff(expr, Tmin))
    a = linear_root(expr, Tmin)
    b = linear_root(expr - upper, Tmin)
    # with f_u > f_bw: expr increases in Tmin; expr - upper increases in Tmin
    assert sp.ask(sp.Q.positive(slope0.subs(f_u, f_bw + sp.Symbol("e", positive=True))))
    assert sp.ask(sp.Q.positive(slope.subs(f_u, f_bw + sp.Symbol("e", positive=True))))
    return tidy(a), tidy(b)


@cache
def derive() -> OptimalResult:
    """Pontryagin's minimum principle on the two phases of case 2, then STEP 5."""
    ham1 = _G + _lam * _Fs
    ham2 = -_G + _lam * _Fs
    rate1 = -sp.diff(ham1, _G)
    rate2 = -sp.diff(ham2, _G)
    # H is linear in F with coefficient lambda: the minimiser is at the lower bound
    # where lambda > 0
    low_when_pos = sp.diff(ham1, _Fs) == _lam and sp.diff(ham2, _Fs) == _lam
    b = boundary.derive()
    dur = gait.durations()
    T2e = dur[T2]
    # phase 1: lambda1 = tau1 - s > 0 first -> f_bw on [0, tau1], f_u on [tau1, Tmin]
    tau1_e = linear_root(f_bw * tau1 + f_u * (Tmin - tau1) - b.G_mid, tau1)
    # phase 2: lambda2 = s - (Tmin + tau2) < 0 first -> f_u on [Tmin, Tmin+tau2]
    tau2_e = linear_root(f_u * tau2 + f_bw * (T2e - Tmin - tau2) - (b.G_end - b.G_mid), tau2)
    tau1_e, tau2_e = tidy(tau1_e), tidy(tau2_e)
    r1 = _range_in_Tmin(tau1_e, Tmin)
    r2 = _range_in_Tmin(tau2_e, T2e - Tmin)
    s = s_loc
    force = sp.Piecewise(
        (f_bw, s < tau1_e),
        (f_u, s < Tmin + tau2_e),
        (f_bw, True),
    )
    # G(s) on each arc and its integrals
    g1 = f_bw * s
    g2 = f_bw * tau1_e + f_u * (s - tau1_e)
    g3 = b.G_mid + f_u * (s - Tmin)
    g4 = b.G_mid + f_u * tau2_e + f_bw * (s - Tmin - tau2_e)
    JGa_e = poly_integral(g1, s, 0, tau1_e) + poly_integral(g2, s, tau1_e, Tmin)
    JGb_e = poly_integral(g3, s, Tmin, Tmin + tau2_e) + poly_integral(g4, s, Tmin + tau2_e, T2e)
    JGa_e, JGb_e = tidy(JGa_e), tidy(JGb_e)
    perf = performance.derive()
    W_T = tidy(perf.W_T_L.subs({JGa: JGa_e, JGb: JGb_e}))
    P_u = tidy(W_T / (T * perf.X))
    # the reduced fraction: a numerator quadratic in Tmin over a denominator free of it
    num, den = fraction_polys(P_u)
    x = num.ring(Tmin)
    assert den.degree(x) == 0 and num.degree(x) == 2, (den.degree(x), num.degree(x))
    a2, a1, a0 = (tidy(num.coeff_wrt(x, k).as_expr() / den.as_expr()) for k in (2, 1, 0))
    vertex = tidy(-a1 / (2 * a2))
    return OptimalResult(
        hamiltonian1=ham1,
        hamiltonian2=ham2,
        lambda1_rate=rate1,
        lambda2_rate=rate2,
        F_low_when_lambda_positive=bool(low_when_pos),
        tau1=tau1_e,
        tau2=tau2_e,
        tau1_Tmin_range=r1,
        tau2_Tmin_range=r2,
        force=force,
        J_Ga=JGa_e,
        J_Gb=JGb_e,
        W_T=W_T,
        P_u=P_u,
        P_u_coeffs=(a2, a1, a0),
        Tmin_vertex=vertex,
    )


@dataclass(frozen=True)
class Problem2Result:
    """The second optimisation problem and the energy floor.

    Attributes
    ----------
    dV_dT1 : sympy.Expr
        ``dV/dT1`` at fixed ``u1`` (``beta > 0``: the paper's argument).
    V_at_u1_upper : sympy.Expr
        ``V`` with ``u1`` at its upper bound (``eqn_bound_final_u``): free of ``T1``.
    V_max : sympy.Expr
        The supremum of ``V`` over all feasible ``(T1, u1)``, ``T beta f_u / (4 alpha)``.
    dissipation_floor_per_distance : sympy.Expr
        ``D / X >= 2 f_fw`` for any periodic gait (mechanical work per unit distance).
    P_u_floor : sympy.Expr
        The same floor in the paper's normalisation: ``P_u >= f_fw / T``.
    """

    dV_dT1: sp.Expr
    V_at_u1_upper: sp.Expr
    V_max: sp.Expr
    dissipation_floor_per_distance: sp.Expr
    P_u_floor: sp.Expr


@cache
def problem2() -> Problem2Result:
    """V over the feasible set, and the friction floor on the work per unit distance.

    Energy floor: over one period of any periodic gait, block ``i`` slides forward a
    distance ``a_i`` and backward ``b_i``; ``d`` periodic gives ``a_i - b_i = X`` for
    both blocks. Friction dissipates ``D = sum_i f_fw a_i + f_bw b_i``, which is linear
    in ``b_i >= 0`` with positive coefficients, so ``D >= 2 f_fw X`` with equality iff
    neither block slides backward (an inchworm gait). The actuator's mechanical work
    equals ``D`` (the kinetic energy returns), and the paper's ``W`` is half of it.
    """
    pf = performance.derive()
    dV = sp.diff(pf.V, T1)
    V_up = tidy(pf.V.subs(u1, bounds.derive().u1_upper[0]))
    assert not V_up.has(T1)
    X, b1, b2 = sp.symbols("X b1 b2", nonnegative=True)
    D = sum(f_fw * (X + bi) + f_bw * bi for bi in (b1, b2))
    # D is increasing in b1, b2 (positive coefficients): the minimum is at b = 0
    assert all(sp.diff(D, bi).is_positive for bi in (b1, b2))
    floor = sp.cancel(D.subs({b1: 0, b2: 0}) / X)

    return Problem2Result(
        dV_dT1=sp.factor(dV),
        V_at_u1_upper=V_up,
        V_max=V_up,
        dissipation_floor_per_distance=floor,
        P_u_floor=sp.cancel(floor / 2 / T),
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
    s = sp.Symbol("s", real=True)
    k = f_u - f_bw
    x1 = f_bw * s
    x2 = f_bw * s + k * (s - p)
    x3 = f_bw * s + k * sigma
    return sp.expand(
        poly_integral(x1, s, 0, p)
        + poly_integral(x2, s, p, p + sigma)
        + poly_integral(x3, s, p + sigma, length)
    )


@cache
def attainable() -> AttainableResult:
    """Derive the attainable ``E`` interval and an ``(H, I)`` pair with ``E(T) = L``."""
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
    e = excursion.derive()
    op = derive()
    E_of_D = e.E.subs(JI, D_IH + JH).subs({JGa: op.J_Ga, JGb: op.J_Gb})
    assert not cancel(E_of_D).has(JH)  # the reduced fraction: free of J_H identically
    E_min = tidy(E_of_D.subs(D_IH, D_min))
    E_max = tidy(E_of_D.subs(D_IH, D_max))
    lam = sp.Symbol("lambda", real=True)
    pH, pI = lam * (T1 - sH), (1 - lam) * (T3e - sI)
    D_lam = JIp.subs(p_arc, pI) - JHp.subs(p_arc, pH)
    D_need = e.D_IH.subs({JGa: op.J_Ga, JGb: op.J_Gb})
    # D_lam is linear in lam (J is linear in the arc's position): one root, taken from
    # the coefficients (sp.solve simplified the large expression: ~40 % of derive's time)
    lam_e = tidy(linear_root(D_lam - D_need, lam))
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
