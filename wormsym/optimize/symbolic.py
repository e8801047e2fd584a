"""Closed forms of ``wormsym.optimize``, derived with SymPy (tests compare the numeric code).

* :func:`relay_closed_form`: the relay gait (no backward sliding) from Newton's equations
  piece by piece: periodicity, ``p + q = T/2``, the excursion ``E``, the distance ``X`` and
  ``P_u = f_fw / T`` (the dissipation is ``f_fw`` times the distance both blocks slide).
* :func:`lobe_closed_form`: one relay-type lobe (:mod:`wormsym.optimize.lobes`) from the
  block equations arc by arc: the stop of the rear block, the hold, the hand-over, the coast.
* :func:`speed_bound`: the layer-cake integral of :mod:`wormsym.optimize.bounds`.
* :func:`max_excursion`: the bang-bang swing of ``|v|``.
* :func:`speed_bound_windows`: the impulse-windows bound's case of two windows, from the
  chained ``u`` (the weights that remove the gap, and the identity they certify), and
  :func:`speed_bound_windows_share` the same at a given split of the impulse.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from wormsym.model.symbols import L, T, f_bw, f_fw, f_u

__all__ = [
    "RelayClosedForm",
    "relay_closed_form",
    "LobeClosedForm",
    "lobe_closed_form",
    "speed_bound",
    "speed_bound_period",
    "max_excursion",
    "kappa",
    "speed_bound_windows",
    "speed_bound_windows_share",
    "share",
]

c, F, t, h, tau = sp.symbols("c F t h tau", positive=True)


@dataclass(frozen=True)
class RelayClosedForm:
    """The relay gait in closed form (symbols ``c`` pump force, ``F`` relay force)."""

    S: sp.Expr
    s: sp.Expr
    p: sp.Expr
    q: sp.Expr
    E: sp.Expr
    X: sp.Expr
    P_u: sp.Expr


@cache
def relay_closed_form() -> RelayClosedForm:
    """Derive the relay gait from the block equations ``x_i'' = push_i - friction_i``.

    Pump (duration ``p``): block 1 at rest (push ``-c`` in the static band), block 2:
    ``x2'' = c - f_fw``. Relay (``q``): ``f = -F``; block 2 ``x2'' = -F - f_fw`` to rest,
    block 1 ``x1'' = F - f_fw`` from rest. Then the blocks exchange roles.
    """
    s_, p_, q_ = sp.symbols("s p q", positive=True)
    S_ = s_ + (c - f_fw) * p_
    sol = sp.solve(
        [sp.Eq(S_ - (F + f_fw) * q_, 0), sp.Eq((F - f_fw) * q_, s_), sp.Eq(p_ + q_, T / 2)],
        [s_, p_, q_],
        dict=True,
    )[0]
    S = sp.factor(S_.subs(sol))
    s, p, q = (sp.factor(sol[k]) for k in (s_, p_, q_))
    # velocities during this stroke's relay (time t from its start)
    w2 = S - (F + f_fw) * t
    w1 = (F - f_fw) * t
    t_star = sp.solve(sp.Eq(w1, w2), t)[0]  # d is maximal here
    # d gains: rest of the previous relay (blocks exchanged) after its crossing, the pump,
    # and this relay up to its crossing
    gain_prev = sp.integrate(w1 - w2, (t, t_star, q_))
    gain_pump = sp.integrate(s_ + (c - f_fw) * t, (t, 0, p_))
    gain_relay = sp.integrate(w2 - w1, (t, 0, t_star))
    E = sp.factor(sp.expand((gain_prev + gain_pump + gain_relay).subs(sol).subs(q_, q)))
    # block 2 over one period: pump, its relay (to rest), stuck, the other relay (from rest)
    X2 = gain_pump + sp.integrate(w2, (t, 0, q_)) + sp.integrate(w1, (t, 0, q_))
    X = sp.factor(sp.expand(X2.subs(sol).subs(q_, q)))
    D = f_fw * 2 * X  # both blocks slide forward only, each the distance X
    P_u = sp.cancel(D / 2 / (T * X))
    return RelayClosedForm(S, s, p, q, E, X, P_u)


@dataclass(frozen=True)
class LobeClosedForm:
    """One lobe in closed form: symbols ``u0`` (entry), ``s`` (hold), ``tc`` (coast), ``F``, ``c``.

    Attributes
    ----------
    t1, t3 : sp.Expr
        Lengths of the bang arcs (the rear block's stop; the hand-over).
    u_out, e, area : sp.Expr
        ``u`` at exit, the move of ``d`` and ``int u dt`` over the lobe.
    """

    t1: sp.Expr
    t3: sp.Expr
    u_out: sp.Expr
    e: sp.Expr
    area: sp.Expr


u0_, s_h, tc_ = sp.symbols("u0 s t_c", positive=True)


@cache
def lobe_closed_form() -> LobeClosedForm:
    """Derive a positive lobe from ``x1'' = -f - F1``, ``x2'' = f - F2`` (unit masses).

    Entry: both blocks at ``x' = u0``. Arc 1, ``f = F``: both slide forward
    (``F1 = F2 = f_fw``) until block 1 stops. Arc 2, ``f = c <= f_bw``: block 1 at rest (its
    push ``-c`` lies in the static band ``[-f_bw, f_fw]``), block 2 ``x2'' = c - f_fw``.
    Arc 3, ``f = -F``: block 1 leaves rest forward (``x1'' = F - f_fw > 0``), block 2 slows
    until the velocities meet. Arc 4, ``f = 0`` for ``tc``: both glide at ``-f_fw``.
    """
    w1, w2 = u0_, u0_
    area = sp.Integer(0)
    e = sp.Integer(0)

    def arc(w1, w2, a1, a2, dur):
        w1t, w2t = w1 + a1 * t, w2 + a2 * t
        return (
            w1t.subs(t, dur),
            w2t.subs(t, dur),
            sp.integrate((w1t + w2t) / 2, (t, 0, dur)),
            sp.integrate(w2t - w1t, (t, 0, dur)),
        )

    t1 = sp.solve(sp.Eq(w1 + (-F - f_fw) * t, 0), t)[0]
    w1, w2, a_, e_ = arc(w1, w2, -F - f_fw, F - f_fw, t1)
    area, e = area + a_, e + e_
    w1, w2, a_, e_ = arc(w1, w2, 0, c - f_fw, s_h)
    area, e = area + a_, e + e_
    t3 = sp.solve(sp.Eq(w1 + (F - f_fw) * t, w2 + (-F - f_fw) * t), t)[0]
    w1, w2, a_, e_ = arc(w1, w2, F - f_fw, -F - f_fw, t3)
    area, e = area + a_, e + e_
    w1, w2, a_, e_ = arc(w1, w2, -f_fw, -f_fw, tc_)
    area, e = area + a_, e + e_
    return LobeClosedForm(
        sp.factor(t1),
        sp.factor(t3),
        sp.factor(sp.expand((w1 + w2) / 2)),
        sp.factor(sp.expand(e)),
        sp.expand(area),
    )


@cache
def kappa() -> sp.Expr:
    """``kappa``: peak ``|v|`` per unit time of a swing (rise ``f_u``, fall ``f_u + alpha``)."""
    alpha = (f_fw + f_bw) / 2
    return sp.factor(sp.solve(sp.Eq(h / f_u + h / (f_u + alpha), tau), h)[0] / tau)


@cache
def max_excursion() -> sp.Expr:
    """``kappa T^2/4``: ``d``'s largest move in a swing of length ``T/2`` (``2 * peak * tau/2``)."""
    peak = kappa() * tau
    return sp.factor((2 * peak * tau / 2).subs(tau, T / 2))


@cache
def speed_bound_period() -> sp.Expr:
    """``kappa' T / (2 (1 + rho)^2)``, the speed bound from the period.

    Forward stretches as triangles, the stop time from the momentum balance
    (:mod:`wormsym.optimize.bounds`).
    """
    l, s_ = sp.symbols("l s", positive=True)
    a, b = f_u - f_fw, f_u + f_fw
    peak = sp.solve(sp.Eq(h / a + h / b, l), h)[0]
    dist = sp.factor(peak * l / 2)  # the triangle's area: the most a forward stretch moves
    S_min = sp.solve(sp.Eq(f_fw * (2 * T - s_) - f_bw * s_, 0), s_)[0]
    X = dist.subs(l, T - S_min / 2)
    return sp.factor(X / T)


@cache
def speed_bound() -> sp.Expr:
    """``int_0^{sqrt(kappa L)} min(1, phi(h)/theta) dh`` in closed form."""
    k = kappa()
    alpha = (f_fw + f_bw) / 2
    theta = f_fw / alpha
    x = sp.symbols("x", positive=True)  # x = h / sqrt(kappa L)
    phi = (1 - x**2) / (1 + x**2)
    x1 = sp.sqrt((1 - theta) / (1 + theta))
    assert sp.simplify(phi.subs(x, x1) - theta) == 0
    integral = x1 + sp.integrate(phi / theta, (x, x1, 1))
    return sp.sqrt(k * L) * integral


#: the first window's share of the impulse in :func:`speed_bound_windows_share`
share = sp.Symbol("s")


@cache
def speed_bound_windows_share() -> sp.Expr:
    """The windows bound's two-window case at the first window's share ``s`` of the impulse.

    From two windows chained through ``u`` (:mod:`wormsym.optimize.bounds`, *the
    impulse-windows bound*): window 1 enters at ``u_a = x`` with impulse ``P_1 = s f_fw T``,
    window 2 at ``u_a = x + c P_1 - f_fw gamma`` with the rest; the gaps are ``gamma`` and
    ``c T - gamma``. The objective ``sum P_k (u_a(k) + b P_k) / (f_fw T)`` plus ``lambda`` and
    ``1 - lambda`` times the two turn inequalities' slacks is made free of ``gamma``; what is
    left, ``T beta (f_u^2 + f_fw^2) / (4 alpha f_u) - (beta T / alpha) f_fw^2 s (1 - s) / f_u``,
    is checked identically, so it bounds every gait whose two windows have the shares ``s``
    and ``1 - s``, where ``lambda = (f_u + f_fw (1 - 2 s)) / (2 f_u)`` lies in ``[0, 1]``
    (``f_u >= f_fw``). The windows bound with the excursion takes it at its least share.
    """
    s, x, g, lam = share, *sp.symbols("x gamma lambda")
    alpha, beta = (f_fw + f_bw) / 2, (f_bw - f_fw) / 2
    c_, b_ = beta / alpha, beta / (2 * alpha)
    F_ = f_fw * T  # the impulse of a period
    P1, P2 = s * F_, (1 - s) * F_
    ua1 = x
    ub1 = ua1 + c_ * P1  # no slack inside the windows (the worst case)
    ua2 = ub1 - f_fw * g
    ub2 = ua2 + c_ * P2
    objective = (P1 * (ua1 + b_ * P1) + P2 * (ua2 + b_ * P2)) / F_
    slack1 = f_u * g - (ub1 + ua2)  # the turn in gap 1: u_b(1) + u_a(2) <= f_u gamma
    slack2 = f_u * (c_ * T - g) - (ub2 + ua1)  # and in gap 2
    assert sp.cancel(ua1 - (ub2 - f_fw * (c_ * T - g))) == 0  # u returns over the period
    comb = objective + lam * slack1 / 2 + (1 - lam) * slack2 / 2
    assert sp.cancel(sp.diff(comb, x)) == 0  # x drops out
    lam_sol = sp.solve(sp.diff(comb, g), lam)[0]
    assert sp.cancel(lam_sol - (f_u + f_fw * (1 - 2 * s)) / (2 * f_u)) == 0
    rest = sp.cancel(comb.subs(lam, lam_sol))
    assert not rest.has(x) and not rest.has(g)
    lead = T * beta * (f_u**2 + f_fw**2) / (4 * alpha * f_u)
    assert sp.cancel(rest - lead + c_ * T * f_fw**2 * s * (1 - s) / f_u) == 0
    return rest


@cache
def speed_bound_windows() -> sp.Expr:
    """``T beta (f_u^2 + f_fw^2) / (4 alpha f_u)``: the windows bound with two windows.

    :func:`speed_bound_windows_share` at ``s = 0``, its largest value over ``0 <= s <= 1``.
    """
    return sp.factor(speed_bound_windows_share().subs(share, 0))
