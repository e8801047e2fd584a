"""Modeling: the friction law, Newton's equations and the eight modes.

Paper section "Modeling": ``eqn_dyn`` (Newton's equations for two unit masses),
``eqn_friction`` (asymmetric Coulomb friction), ``tbl_cases`` (the eight modes),
``eqn_cases_v``, ``eqn_cases_u`` and ``eqn_cases_d`` (closed forms per case).

Everything here is derived: each mode's accelerations come from substituting the
friction law for the mode's velocity signs into Newton's equations, and the
closed forms come from integrating those accelerations.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from wormsym.model.cases import CASE_SIGNS  # TABLE I (tbl_cases): the paper's numbering
from wormsym.model.symbols import F, alpha, beta, f_0, f_bw, f_fw, s, t, to_primary


def friction(
    xdot: sp.Expr, fw: sp.Expr = f_fw, bw: sp.Expr = f_bw, static: sp.Expr = f_0
) -> sp.Piecewise:
    """The asymmetric Coulomb friction law ``eqn_friction`` on one block.

    Parameters
    ----------
    xdot : sympy.Expr
        The block's velocity.
    fw, bw, static : sympy.Expr, optional
        The block's own ``f_fw``, ``f_bw`` and value at rest (default: the paper's
        shared ``f_fw, f_bw, f_0``).

    Returns
    -------
    sympy.Piecewise
        ``-fw`` if ``xdot > 0``, ``bw`` if ``xdot < 0``, ``static`` at rest.
    """
    return sp.Piecewise((-fw, xdot > 0), (bw, xdot < 0), (static, True))


def newton(
    force: sp.Expr, fr1: sp.Expr, fr2: sp.Expr, m1: sp.Expr = 1, m2: sp.Expr = 1
) -> tuple[sp.Expr, sp.Expr]:
    """Newton's equations ``eqn_dyn``: ``(x1'', x2'')``.

    ``-f + f_1 = m_1 x1''`` and ``f + f_2 = m_2 x2''``; the paper's ``m_1 = m_2 = 1``
    by default.
    """
    return (-force + fr1) / m1, (force + fr2) / m2


@dataclass(frozen=True)
class Mode:
    """One of the eight modes of ``tbl_cases``, with its derived dynamics.

    Attributes
    ----------
    case : int
        The paper's case number, 1-8.
    sign_f, sign_x1, sign_x2 : int
        Signs of the actuator force and of the two block velocities.
    x1dd, x2dd : sympy.Expr
        Accelerations of the blocks in terms of ``F = |f|``.
    udot, vdot : sympy.Expr
        ``u' = (x1''+x2'')/2`` and ``v' = (x2''-x1'')/2``.
    """

    case: int
    sign_f: int
    sign_x1: int
    sign_x2: int
    x1dd: sp.Expr
    x2dd: sp.Expr
    udot: sp.Expr
    vdot: sp.Expr


def _derive_mode(case: int, Fval: sp.Expr) -> Mode:
    sf, s1, s2 = CASE_SIGNS[case]
    # a velocity of the given sign: a positive symbol times the sign
    w = sp.Symbol("w", positive=True)
    fr1 = friction(s1 * w).subs(w, 1)
    fr2 = friction(s2 * w).subs(w, 1)
    x1dd, x2dd = newton(sf * Fval, fr1, fr2)
    udot = sp.expand((x1dd + x2dd) / 2)
    vdot = sp.expand((x2dd - x1dd) / 2)
    return Mode(case, sf, s1, s2, x1dd, x2dd, udot, vdot)


@cache
def modes(Fval: sp.Expr | None = None) -> dict[int, Mode]:
    """All eight modes, derived from ``eqn_friction`` and ``eqn_dyn``.

    Parameters
    ----------
    Fval : sympy.Expr, optional
        The actuator magnitude ``F``; default a plain symbol ``F``.
    """
    Fval = sp.Symbol("F", positive=True) if Fval is None else Fval
    return {c: _derive_mode(c, Fval) for c in CASE_SIGNS}


def in_paper_terms(expr: sp.Expr) -> sp.Expr:
    """Rewrite ``f_fw, f_bw`` combinations as the paper's ``alpha, beta``."""
    a, b = sp.symbols("a b")
    sol = sp.solve([sp.Eq(a, to_primary(alpha)), sp.Eq(b, to_primary(beta))], [f_fw, f_bw])
    return sp.expand(sp.sympify(expr).subs(sol)).subs({a: alpha, b: beta})


@dataclass(frozen=True)
class ImpossibleCase:
    """Why a case cannot occur in a forward gait.

    Attributes
    ----------
    case : int
        7 or 8.
    u_expr : sympy.Expr
        ``u`` written with positive speeds ``a, b``.
    u_is_negative : bool
        SymPy's verdict that ``u < 0``.
    udot : sympy.Expr
        ``u'`` in that case (``f_bw``: the worm would slide backward).
    """

    case: int
    u_expr: sp.Expr
    u_is_negative: bool
    udot: sp.Expr


@cache
def impossible_cases() -> tuple[ImpossibleCase, ...]:
    """Show symbolically that cases 7 and 8 contradict ``u >= 0``.

    In both cases both velocities are negative, ``x1' = -a``, ``x2' = -b`` with
    ``a, b > 0``; then ``u = (x1'+x2')/2 = -(a+b)/2 < 0``, which SymPy decides
    from the assumptions alone. Cases 1-6 each have velocities of both signs or
    both positive, so no such contradiction arises for them.
    """
    a, b = sp.symbols("a b", positive=True)
    out = []
    for case, m in modes().items():
        if m.sign_x1 < 0 and m.sign_x2 < 0:
            uexpr = (m.sign_x1 * a + m.sign_x2 * b) / 2
            out.append(ImpossibleCase(case, uexpr, bool(uexpr.is_negative), m.udot))
    return tuple(out)


@dataclass(frozen=True)
class ClosedForm:
    """Closed forms of one case (``eqn_cases_v``, ``eqn_cases_u``, ``eqn_cases_d``).

    Attributes
    ----------
    v, u, d : sympy.Expr
        Functions of ``t`` on ``[t_i, t_i + T_i]`` with initial values
        ``v_i, u_i, d_i``, for a general ``F(t)`` (as integrals of ``F``).
    v_const, u_const, d_const : sympy.Expr
        The same for constant ``F``.
    """

    case: int
    v: sp.Expr
    u: sp.Expr
    d: sp.Expr
    v_const: sp.Expr
    u_const: sp.Expr
    d_const: sp.Expr


@cache
def closed_form(case: int) -> ClosedForm:
    """Integrate the mode's ``u'`` and ``v'`` from ``t_i`` with a general ``F(t)``.

    ``d' = 2 v`` (``d = x2 - x1``), so ``d = d_i + 2 int_{t_i}^t v``
    (``eqn_cases_d``).
    """
    ti, vi, ui, di = sp.symbols(f"t{case} v{case} u{case} d{case}", real=True)
    sig = sp.Symbol("sigma", real=True)
    Fc = sp.Symbol("F", positive=True)
    m = modes()[case]

    def integrate_rate(rate: sp.Expr, initial: sp.Expr) -> sp.Expr:
        # rate = k F + c with k, c constants: split so that the F part stays an
        # Integral of the undefined function F and the rest integrates exactly
        k, c = rate.coeff(Fc), rate.subs(Fc, 0)
        return initial + k * sp.Integral(F(sig), (sig, ti, t)) + c * (t - ti)

    v_gen = integrate_rate(m.vdot, vi)
    u_gen = integrate_rate(m.udot, ui)
    sig2 = sp.Symbol("sigma2", real=True)
    k, c = m.vdot.coeff(Fc), m.vdot.subs(Fc, 0)
    inner = sp.Integral(F(sig), (sig, ti, sig2))
    d_gen = (
        di
        + 2 * sp.integrate(vi + c * (sig2 - ti), (sig2, ti, t))
        + 2 * k * sp.Integral(inner, (sig2, ti, t))
    )
    v_c = sp.expand(vi + sp.integrate(m.vdot, (s, ti, t)))
    u_c = sp.expand(ui + sp.integrate(m.udot, (s, ti, t)))
    d_c = sp.expand(di + 2 * sp.integrate(v_c.subs(t, s), (s, ti, t)))
    return ClosedForm(case, v_gen, u_gen, d_gen, v_c, u_c, d_c)


# --- one block of mass m with its own friction pair (the N-block generalisation) ---

#: the applied force on a block (sum of the actuator forces acting on it)
applied_force = sp.Symbol("a", real=True)
#: start time, position and velocity of a closed form
t_start, x_start, v_start = sp.symbols("t_0 x_0 v_0", real=True)

#: block states: sliding forward, sliding backward, stuck (static friction)
FORWARD, BACKWARD, STUCK = 1, -1, 0


@dataclass(frozen=True)
class BlockMode:
    """One block of mass ``m`` in one state, under a constant applied force ``a``.

    Derived from Newton's law ``m x'' = a + f_i`` and the friction law
    ``eqn_friction`` with the block's own ``(f_fw, f_bw)``; the two-block modes of
    ``tbl_cases`` are pairs of these (see :func:`modes_general`).

    Attributes
    ----------
    state : int
        ``FORWARD`` (+1), ``BACKWARD`` (-1) or ``STUCK`` (0).
    friction : sympy.Expr
        The friction force on the block (``-f_fw``, ``f_bw``; ``-a`` when stuck).
    acceleration : sympy.Expr
        ``x''``.
    v, x : sympy.Expr
        Velocity and position at time ``t`` from ``(x_0, v_0)`` at ``t_0``.
    dissipation_rate : sympy.Expr
        ``-f_i x'`` (power dissipated by friction), as a function of ``t``.
    start_condition : sympy.Relational or bool
        The condition on ``a`` for a block *at rest* to enter this state
        (breaks away forward if ``a > f_fw``, backward if ``a < -f_bw``, sticks
        if ``-f_bw <= a <= f_fw``).
    """

    state: int
    friction: sp.Expr
    acceleration: sp.Expr
    v: sp.Expr
    x: sp.Expr
    dissipation_rate: sp.Expr
    start_condition: sp.Basic


def block_mode(
    state: int,
    m: sp.Expr = 1,
    fw: sp.Expr = f_fw,
    bw: sp.Expr = f_bw,
    a: sp.Expr = applied_force,
) -> BlockMode:
    """The closed form of one block of mass ``m`` with friction ``(fw, bw)`` in ``state``.

    The velocity sign of the state is substituted into :func:`friction`; the
    acceleration is integrated from ``(t_0, x_0, v_0)`` (constant ``a``).
    """
    if state not in (FORWARD, BACKWARD, STUCK):
        raise ValueError(f"state must be +1, -1 or 0, got {state!r}")
    w = sp.Symbol("w", positive=True)
    if state == STUCK:
        fr = -a
        cond = sp.And(a >= -bw, a <= fw)
    else:
        fr = friction(state * w, fw, bw).subs(w, 1)
        cond = (a > fw) if state == FORWARD else (a < -bw)
    acc = sp.cancel((a + fr) / m)
    v = v_start + acc * (t - t_start) if state != STUCK else sp.Integer(0)
    x = x_start + sp.integrate(v.subs(t, s), (s, t_start, t))
    return BlockMode(state, fr, acc, sp.expand(v), sp.expand(x), sp.expand(-fr * v), cond)


@cache
def modes_general(
    m1: sp.Expr = 1,
    m2: sp.Expr = 1,
    fw1: sp.Expr = f_fw,
    bw1: sp.Expr = f_bw,
    fw2: sp.Expr = f_fw,
    bw2: sp.Expr = f_bw,
    Fval: sp.Expr | None = None,
) -> dict[int, Mode]:
    """The eight cases of ``tbl_cases`` for masses ``m1, m2`` and per-block friction.

    Block 1 feels ``-f``, block 2 ``+f`` (``eqn_dyn``); each block's acceleration is
    :func:`block_mode` with its own mass and friction. ``udot, vdot`` keep the
    paper's kinematic definitions ``(x1''+x2'')/2`` and ``(x2''-x1'')/2``; with the
    defaults this is :func:`modes` exactly.
    """
    Fval = sp.Symbol("F", positive=True) if Fval is None else Fval
    out = {}
    for case, (sf, s1, s2) in CASE_SIGNS.items():
        a1 = block_mode(s1, m1, fw1, bw1).acceleration.subs(applied_force, -sf * Fval)
        a2 = block_mode(s2, m2, fw2, bw2).acceleration.subs(applied_force, sf * Fval)
        out[case] = Mode(
            case, sf, s1, s2, a1, a2, sp.expand((a1 + a2) / 2), sp.expand((a2 - a1) / 2)
        )
    return out
