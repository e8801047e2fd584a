"""STEP 2: the performance indices ``X, V`` and the work ``W1..W3, W_const, W_T``.

Paper: ``eqn_X_P``, ``eqn_V_T``, ``eqn_P_U``, ``eqn_V_final``, ``eqn_work`` and
``eqn_work_final_L``.

Work convention
---------------
The paper's work is ``W_{T,T1} = int_{t1}^{t1+T} f(t) v(t) dt = 2 int_{t1}^{t4} F v dt``
(``eqn_work``: ``W_T = 2 W_{T/2}``). The actuator pushes block 2 with ``+f`` and
block 1 with ``-f``, so its mechanical power is ``f (x2' - x1') = 2 f v``: the
paper's ``W`` is **half** the mechanical work of the actuator. Over one period the
kinetic energy returns to its value, so the mechanical work equals the energy that
friction dissipates, ``D``; hence ``W_paper = D / 2``. :func:`derive` checks
``2 W_{T/2} = D_{T/2}`` as a symbolic identity on the boundary conditions.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from wormsym.derive import boundary, excursion, gait
from wormsym.derive.calculus import integrate_against_derivative, integrate_piece, tidy
from wormsym.model.modes import modes
from wormsym.model.symbols import H1, I3, JH, JI, G_end, JGa, JGb, T, Tmin

_ZERO_J = {JH: 0, JGa: 0, JGb: 0, JI: 0}


@dataclass(frozen=True)
class PerformanceResult:
    """Derived performance indices and work.

    Attributes
    ----------
    X, V : sympy.Expr
        Distance of the centre of mass over one period and average velocity
        (``eqn_X_P``, ``eqn_V_final``).
    W1, W2, W3 : sympy.Expr
        ``int F v`` over cases 1-3 in terms of the end values ``H_end, G_end, I_end``
        and the integrals ``J_H, J_I`` (before the boundary values are inserted).
    W1_const, W2_const, W3_const : sympy.Expr
        Their parts free of the integrals, with the boundary values inserted.
    W_const : sympy.Expr
        ``W1_const + W2_const + W3_const`` as a function of ``(T1, T, u1, v1)``.
    W_T : sympy.Expr
        ``2 (W1 + W2 + W3)`` with the boundary values inserted.
    W_T_L : sympy.Expr
        ``W_T`` after ``E(T) = L`` (``eqn_work_final_L``).
    dissipation_half : sympy.Expr
        Energy dissipated by friction on ``[t1, t4]``.
    energy_balance : sympy.Expr
        ``2 W_{T/2} - D_{T/2}`` (mechanical work minus dissipation); zero.
    P_u : sympy.Expr
        ``P/X = W_T_L / (T X)`` (``eqn_P_U``, ``P = W/T``).
    """

    X: sp.Expr
    V: sp.Expr
    W1: sp.Expr
    W2: sp.Expr
    W3: sp.Expr
    W1_const: sp.Expr
    W2_const: sp.Expr
    W3_const: sp.Expr
    W_const: sp.Expr
    W_T: sp.Expr
    W_T_L: sp.Expr
    dissipation_half: sp.Expr
    energy_balance: sp.Expr
    P_u: sp.Expr


@cache
def derive() -> PerformanceResult:
    """Compute ``X, V``, the work of each case and the energy balance."""
    pieces = boundary.half_period()
    bvals = boundary.boundary_values()
    dur = gait.durations()
    # centre of mass: X = int_0^T u = 2 int_{t1}^{t4} u (u(t + T/2) = u(t))
    X = 2 * sum(sp.integrate(p.u, (sp.Symbol("t", real=True), p.start, p.end)) for p in pieces)
    X = tidy(sp.expand(X.subs(dur)))
    V = tidy(X / T)
    # work of each case: int F v = int fn'(t) v(t) dt
    Jsym = {1: JH, 2: sp.Symbol("J_G", real=True), 3: JI}
    W = []
    for p in pieces:
        end_value = {1: H1, 2: G_end, 3: I3}[p.case]
        W.append(
            integrate_against_derivative(p.v, p.fn, p.start, p.end, 0, end_value, Jsym[p.case])
        )
    W1, W2, W3 = W
    assert not W2.has(Jsym[2])  # W2 has no integral of G: W2 = W2_const
    consts = [tidy(sp.expand(w.subs(_ZERO_J).subs(bvals).subs(dur))) for w in W]
    W_const = tidy(sum(consts))
    W_T = tidy(sp.expand((2 * (W1 + W2 + W3)).subs(bvals).subs(dur)))
    # excursion constraint: J_I - J_H = D_IH(L, ...)
    ex = excursion.derive()
    W_T_L = tidy(sp.expand(W_T.subs(JI, ex.D_IH + JH)))
    # energy balance over the half period: friction power is -f_i x_i'
    Fs = sp.Symbol("F", positive=True)
    diss = sp.Integer(0)
    tm = pieces[1].start + Tmin
    for p in pieces:
        m = modes()[p.case]
        fr1 = sp.expand(m.x1dd + m.sign_f * Fs)  # friction on block 1: x1'' = -f + f1
        fr2 = sp.expand(m.x2dd - m.sign_f * Fs)  # friction on block 2: x2'' = f + f2
        power = -(fr1 * (p.u - p.v) + fr2 * (p.u + p.v))
        sub = {H1: bvals[H1], G_end: bvals[G_end]}
        if p.case == 2:  # split at t2 + Tmin, as the integrals of G are named
            diss += integrate_piece(power.subs(sub), p.fn, p.start, tm, JGa)
            diss += integrate_piece(power.subs(sub), p.fn, tm, p.end, JGb)
        else:
            diss += integrate_piece(power.subs(sub), p.fn, p.start, p.end, Jsym[p.case])
    diss = tidy(sp.expand(diss.subs(bvals).subs(dur)))
    # mechanical work on [t1, t4] is int F (x2' - x1') = 2 (W1 + W2 + W3) = W_T
    balance = tidy(sp.expand(W_T - diss))
    P_u = W_T_L / (T * X)
    return PerformanceResult(
        X=X,
        V=V,
        W1=W1,
        W2=W2,
        W3=W3,
        W1_const=consts[0],
        W2_const=consts[1],
        W3_const=consts[2],
        W_const=W_const,
        W_T=W_T,
        W_T_L=W_T_L,
        dissipation_half=diss,
        energy_balance=balance,
        P_u=P_u,
    )
