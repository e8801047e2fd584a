"""Pontryagin's conditions for the two-block worm, contact mode by contact mode (SymPy).

The speed problem: maximise ``X = int u dt`` (``u = (x1' + x2')/2``) over ``T``-periodic
forces ``|f| <= f_u`` with ``max d - min d = L`` (or ``<= L``), ``d = x2 - x1``. The energy
problem (minimise ``P_u = W/(T X)``) is taken in Dinkelbach's form: at the optimal level
``P``, the optimum minimises ``W - P T X`` with ``W = int f v dt`` (the paper's ``W``, half
the actuator's work), ``v = (x2' - x1')/2``.

Per contact mode ``(r1, r2)`` (``+1`` sliding forward, ``-1`` backward, ``0`` stuck: then the
block's velocity is no state, its push lies in the static band) the free states are the
sliding blocks' velocities and ``d``; the dynamics are Newton's equations ``eqn_dyn`` with
the friction law ``eqn_friction`` (:func:`wormsym.model.modes.newton`,
:func:`wormsym.model.modes.friction`), affine in ``f``. :func:`mode_conditions` derives the
Hamiltonian ``H = p0 l + sum p_i w_i' + p3 d'``, the adjoint equations ``p' = -dH/dx``, the
switching function ``sigma = dH/df`` and its rate along the mode. The other functions derive
what follows from them:

* :func:`switching_rates`: off the state constraint, ``p3`` is constant (``d`` does not enter
  the dynamics) and in every mode ``sigma`` is *affine in time* (speed problem): one switch
  at most per mode arc, and a singular arc (``sigma = 0`` on an interval) only where its
  slope vanishes (:func:`singular_conditions`; both sliding: ``p3 = 0``).
* :func:`stop_jump`: where a block stops and sticks (a state event), continuity of ``H``
  gives its costate ``p_i = 0`` just before the stop.
* :func:`edge_corner`: the hold at the edge of sticking (block 1 at rest, ``f = f_bw``) is
  no singular arc but a *corner* of the Hamiltonian in ``f``: ``H`` is continuous there, with
  slope ``p2`` on the stuck side and ``p2 - p1`` on the backward-sliding side; it maximises
  ``H`` iff ``p2 >= 0 >= p2 - p1``.
* :func:`boundary_arc`: ``d <= min d + L`` is a state constraint of order 2 (``d'' = 2 f``
  with both blocks sliding forward); on a boundary arc ``f = 0`` (the coast), entered with
  ``v = 0``; the constraint's multiplier ``nu >= 0`` enters ``p3' = nu`` on the upper
  boundary (``-nu`` on the lower; the window's position is free, so the two measures are
  equal over a period).
* :func:`force_levels`: hence the only force levels off singular arcs: ``+-f_u``, the edges
  of the static band, and 0 on a boundary arc; singular arcs need ``p3`` in ``{0, +-1/2}``.
* :func:`lobe_order`: what this says about the order of arcs in a lobe
  (:func:`wormsym.optimize.symbolic.lobe_closed_form`), and :func:`lobe_jacobian`, the
  lobe's closed form differentiated (the finite problem that
  :mod:`wormsym.optimize.necessary` checks numerically).
* :func:`equal_lobe_sensitivity`: for ``2 m`` equal lobes (closed by ``u`` periodic, the
  period and ``e = L``) the sensitivity ``dV/dL`` in closed form, the excursion multiplier
  of the check where that gait is the answer (:func:`equal_lobe_multiplier` at a gait).
* :func:`switching_gradient`: the adjoint gradient ``dJ/df_k = int_k sigma dt`` of
  ``J = X + c d(T)`` along a simulated motion, from the derived expressions (tests compare
  it with finite differences of the exact simulator).

What is proved and what is not: the mode-wise formulas are derivations; that an optimum
obeys them presumes the hybrid maximum principle with state constraints for this
non-smooth system (modes switching at state events, sticking as a constraint), whose
hypotheses are not verified here. The corner condition uses the backward-sliding costate
``p1`` at ``w1 = 0``; that the lobe gaits are optimal is a conjecture consistent with
these conditions, not a consequence of them.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from wormsym.model.modes import friction, newton
from wormsym.model.symbols import T, f_bw, f_fw, f_u
from wormsym.model.symbols import T as T_
from wormsym.model.symbols import f_fw as f_fw_
from wormsym.optimize import symbolic as sy

__all__ = [
    "REGIMES",
    "ModeConditions",
    "mode_conditions",
    "switching_rates",
    "singular_conditions",
    "stop_jump",
    "edge_corner",
    "BoundaryArc",
    "boundary_arc",
    "lobe_order",
    "force_levels",
    "lobe_jacobian",
    "equal_lobe_sensitivity",
    "equal_lobe_multiplier",
    "switching_gradient",
]

w1, w2, d = sp.symbols("w1 w2 d", real=True)
p0 = sp.Symbol("p_0", nonnegative=True)
p1, p2, p3 = sp.symbols("p1 p2 p3", real=True)
f = sp.Symbol("f", real=True)
P = sp.Symbol("P", positive=True)  #: the energy level (Dinkelbach)
nu = sp.Symbol("nu", nonnegative=True)  #: the state constraint's multiplier

#: contact modes ``(r1, r2)``: +1 sliding forward, -1 backward, 0 stuck
REGIMES = tuple((a, b) for a in (1, 0, -1) for b in (1, 0, -1))


@dataclass(frozen=True)
class ModeConditions:
    """Pontryagin's conditions in one contact mode.

    Attributes
    ----------
    regime : tuple
        ``(r1, r2)``.
    dynamics : dict
        State symbol (``w1``, ``w2`` of the sliding blocks, ``d``) to its rate.
    hamiltonian : sp.Expr
        ``p0 l + sum p_i w_i' + p3 d'``.
    costate : dict
        Costate symbol to ``-dH/dx``.
    switching : sp.Expr
        ``sigma = dH/df``.
    switching_rate : sp.Expr
        ``d sigma / dt`` along the mode (off the state constraint).
    """

    regime: tuple[int, int]
    dynamics: dict
    hamiltonian: sp.Expr
    costate: dict
    switching: sp.Expr
    switching_rate: sp.Expr


def _running(problem: str, x1d: sp.Expr, x2d: sp.Expr) -> sp.Expr:
    """The running reward: ``u`` (speed) or ``-(f v - P u)`` (energy, Dinkelbach)."""
    u_, v_ = (x1d + x2d) / 2, (x2d - x1d) / 2
    if problem == "speed":
        return u_
    if problem == "energy":
        return -(f * v_ - P * u_)
    raise ValueError(f"problem must be 'speed' or 'energy', got {problem!r}")


@cache
def mode_conditions(regime: tuple[int, int], problem: str = "speed") -> ModeConditions:
    """Derive the Hamiltonian, adjoint and switching function of one contact mode.

    ``eqn_dyn`` with ``eqn_friction`` at the mode's signs; a stuck block has velocity 0
    (no state, no costate) and its push in the static band.
    """
    vel = [w1 if regime[0] else sp.Integer(0), w2 if regime[1] else sp.Integer(0)]
    acc = newton(f, *(friction(sp.Integer(r)) for r in regime))
    costates = (p1, p2)
    dyn = {}
    H = p0 * _running(problem, *vel)
    for i in range(2):
        if regime[i]:
            dyn[vel[i]] = acc[i]
            H += costates[i] * acc[i]
    dyn[d] = vel[1] - vel[0]
    H += p3 * dyn[d]
    cost = {costates[i]: -sp.diff(H, vel[i]) for i in range(2) if regime[i]}
    cost[p3] = -sp.diff(H, d)
    sigma = sp.expand(sp.diff(H, f))
    rate = sum(sp.diff(sigma, x) * r for x, r in dyn.items())
    rate += sum(sp.diff(sigma, p) * r for p, r in cost.items())
    return ModeConditions(regime, dyn, sp.expand(H), cost, sigma, sp.expand(rate))


@cache
def switching_rates(problem: str = "speed") -> dict:
    """``{regime: (sigma, d sigma/dt)}``; for the speed problem every rate is constant."""
    return {
        r: (mode_conditions(r, problem).switching, mode_conditions(r, problem).switching_rate)
        for r in REGIMES
    }


@cache
def singular_conditions(problem: str = "speed") -> dict:
    """``{regime: condition}`` for a singular arc (``sigma = sigma' = 0`` on an interval).

    For the speed problem ``sigma'`` does not depend on the state, so ``sigma' = 0`` is a
    condition on ``p3`` alone (``None`` where ``f`` does not enter: both blocks stuck).
    """
    out = {}
    for r, (sigma, rate) in switching_rates(problem).items():
        if sigma == 0:
            out[r] = None
        else:
            sol = sp.solve(sp.Eq(rate, 0), p3, dict=True)
            out[r] = sp.Eq(p3, sol[0][p3]) if sol else sp.false
    return out


@cache
def stop_jump(block: int = 0) -> sp.Expr:
    """The stopping block's costate just before it stops and sticks (``H`` continuous).

    Block ``block`` slides forward (the other too) until ``w = 0``, then sticks: at the
    event the states agree, so ``H^- = H^+`` leaves ``p_i a_i = 0`` with ``a_i != 0``.
    """
    before = mode_conditions((1, 1))
    after = mode_conditions((0, 1) if block == 0 else (1, 0))
    wi, pi = (w1, p1) if block == 0 else (w2, p2)
    gap = sp.expand(before.hamiltonian.subs(wi, 0) - after.hamiltonian)
    return sp.solve(sp.Eq(gap, 0), pi)[0]


@cache
def edge_corner() -> dict:
    """The hold at the edge of sticking (block 1 at rest, block 2 forward, ``f = f_bw``).

    Returns ``jump`` (``H`` of the stuck mode minus ``H`` of the backward-sliding mode at
    ``w1 = 0``, ``f = f_bw``: 0), the slopes ``dH/df`` on the stuck side (``f <= f_bw``)
    and on the sliding side (``f > f_bw``) and ``condition``: the corner maximises ``H``.
    """
    stuck, back = mode_conditions((0, 1)), mode_conditions((-1, 1))
    jump = sp.simplify((stuck.hamiltonian - back.hamiltonian.subs(w1, 0)).subs(f, f_bw))
    left, right = stuck.switching, back.switching
    return {
        "jump": jump,
        "slope_stuck": left,
        "slope_sliding": right,
        "condition": sp.And(left >= 0, right <= 0),
    }


@dataclass(frozen=True)
class BoundaryArc:
    """The state constraint ``S = d - d_top <= 0`` on a coast (both blocks forward).

    Attributes
    ----------
    order : int
        How many time derivatives until ``f`` appears.
    derivatives : tuple
        ``S', S''`` in mode ``(+1, +1)``.
    control : sp.Expr
        The force that keeps ``S'' = 0``.
    p3_rate : sp.Expr
        ``p3'`` on the boundary arc with the multiplier ``nu`` of ``S <= 0``.
    """

    order: int
    derivatives: tuple[sp.Expr, ...]
    control: sp.Expr
    p3_rate: sp.Expr


@cache
def boundary_arc() -> BoundaryArc:
    """Derive the order of ``d <= min d + L``, the boundary control and ``p3'`` there."""
    m = mode_conditions((1, 1))
    S1 = m.dynamics[d]
    S2 = sp.expand(sum(sp.diff(S1, x) * r for x, r in m.dynamics.items()))
    order = 1 if S1.has(f) else (2 if S2.has(f) else 3)
    ctrl = sp.solve(sp.Eq(S2, 0), f)[0]
    H_nu = m.hamiltonian - nu * d  # the constraint d - d_top <= 0 adjoined
    return BoundaryArc(order, (S1, S2), ctrl, -sp.diff(H_nu, d))


def lobe_order() -> list[tuple[str, str, sp.Basic, sp.Basic]]:
    """The arcs of a positive lobe and what each needs (speed problem, ``p0 = 1``).

    ``[(arc, mode, condition, rate)]``: the condition on the costates and the rate of the
    quantity it constrains, from :func:`switching_rates`, :func:`stop_jump`,
    :func:`edge_corner` and :func:`boundary_arc`. Between two contacts ``p3`` is constant;
    block 2 slides forward on the whole lobe, so ``p2`` is *one* affine function over arcs
    1-3 (slope ``-(1/2 + p3)`` in both modes it crosses). ``sigma`` is affine on each
    ``(+1, +1)`` arc (slope ``-2 p3``), but block 1's costate is reset at its stop
    (``p1 = 0``) and is free again when it leaves rest, so the signs of ``sigma`` on arcs 1
    and 3 are not linked through the hold: the conditions below are consistent with the
    lobe, they do not force it.
    """
    sigma, rate_pp = (x.subs(p0, 1) for x in switching_rates()[(1, 1)])
    hold = mode_conditions((0, 1)).costate[p2].subs(p0, 1)
    ba = boundary_arc()
    return [
        ("1: +f_u to the stop", "(1, 1)", sigma >= 0, rate_pp),
        ("stop of block 1", "event", sp.Eq(p1, stop_jump(0)), sp.Integer(0)),
        ("2: hold at f_bw", "(0, 1)", edge_corner()["condition"], hold),
        ("3: -f_u until v = 0", "(1, 1)", sigma <= 0, rate_pp),
        ("4: coast on the bound", "(1, 1)", sp.Eq(f, ba.control), ba.p3_rate),
    ]


@cache
def force_levels() -> dict:
    """The force levels Pontryagin's conditions leave, mode by mode (speed problem).

    ``H`` is linear in ``f`` inside a mode, so off the state constraint ``f`` is at an end
    of the mode's admissible interval (``+-f_u`` sliding; the edge of the static band,
    ``f = f_bw`` or ``-f_fw`` for block 1 at rest, ``-f_bw`` or ``f_fw`` for block 2, where
    the mode changes) unless ``sigma = 0`` on an interval: a singular arc, possible only at
    the exceptional ``p3`` of :func:`singular_conditions`. On a boundary arc ``f`` is
    :func:`boundary_arc`'s control. Returns ``{"bang": ..., "edges": ..., "boundary": ...,
    "singular_p3": ...}``.
    """
    exceptional = sorted(
        {c.rhs.subs(p0, 1) for c in singular_conditions().values() if isinstance(c, sp.Eq)},
        key=float,
    )
    return {
        "bang": (-f_u, f_u),
        "edges": {"block 1 at rest": (-f_fw, f_bw), "block 2 at rest": (-f_bw, f_fw)},
        "boundary": boundary_arc().control,
        "singular_p3": tuple(exceptional),
    }


@cache
def lobe_jacobian() -> sp.Matrix:
    """``d(t1, t3, u_out, e, area)/d(u0, s, t_c, F, c)`` of one lobe, in closed form.

    From :func:`wormsym.optimize.symbolic.lobe_closed_form` (the same symbols).
    """
    lc = sy.lobe_closed_form()
    outs = sp.Matrix([lc.t1, lc.t3, lc.u_out, lc.e, lc.area])
    return outs.jacobian([sy.u0_, sy.s_h, sy.tc_, sy.F, sy.c])


@cache
def equal_lobe_sensitivity() -> sp.Expr:
    """``dV/dL`` along the gait of ``2 m`` equal lobes, in closed form (symbols ``m``, ``T``).

    The lobe's parameters ``x = (u0, s, t_c)`` are fixed by three closure conditions,
    ``g(x) = (u_out - u0, 2 m D - T, e - L) = 0`` (``u`` periodic, the lengths ``D`` filling
    the period, the move equal to ``L``), so ``dx/dL = J_g^{-1} (0, 0, 1)`` and
    ``dV/dL = grad V . dx/dL`` with ``V = 2 m area / T``, from :func:`lobe_jacobian`.
    Where this gait is the optimum and stays so as ``L`` moves, it is the excursion
    multiplier the first-order check reports (the envelope theorem).
    """
    m = sp.Symbol("m", positive=True, integer=True)
    J = lobe_jacobian()[:, :3]  # rows t1, t3, u_out, e, area; columns u0, s, t_c
    dD = J[0, :] + J[1, :] + sp.Matrix([[0, 1, 1]])
    Jg = sp.Matrix.vstack(J[2, :] - sp.Matrix([[1, 0, 0]]), 2 * m * dD, J[3, :])
    dx = Jg.LUsolve(sp.Matrix([0, 0, 1]))
    grad_V = 2 * m * J[4, :] / T
    return (grad_V * dx)[0, 0]


def equal_lobe_multiplier(segments, state0, strokes: int, T: float, f_fw: float) -> float:
    """:func:`equal_lobe_sensitivity` at a gait of equal lobes (its first lobe read off).

    ``segments`` start with the lobe's four arcs ``[t1, F], [s, c], [t3, -F], [t_c, 0]``
    (:func:`wormsym.optimize.lobes.to_segments`) and ``state0`` is ``(u0, u0)``.

    Raises
    ------
    ValueError
        If the segments do not start with such a lobe.
    """
    (_, F), (s, c), (_, F3), (tc, z) = segments[:4]
    if not (F > 0 and F3 == -F and 0 < c < F and z == 0 and state0[0] == state0[1]):
        raise ValueError("the gait does not start with a lobe [F, c, -F, 0]")
    m = sp.Symbol("m", positive=True, integer=True)
    sub = {sy.u0_: state0[0], sy.s_h: s, sy.tc_: tc, sy.F: F, sy.c: c, f_fw_: f_fw, T_: T}
    return float(equal_lobe_sensitivity().subs(sub).subs(m, strokes))


def switching_gradient(result, breaks, c_d: float = 0.0) -> list[float]:
    """``dJ/df_k = int_{segment k} sigma dt`` of ``J = X(T) + c_d d(T)`` (speed problem).

    ``result`` is a simulation (:func:`wormsym.simulate.simulate`) over the horizon
    ``[breaks[0], breaks[-1]]``; ``breaks`` are the force's breakpoints. The costates
    are integrated backward from ``p(T) = (., ., c_d)`` mode by mode with
    :func:`mode_conditions` (``p0 = 1``), reset by :func:`stop_jump` where a block stops
    and sticks. Pieces where a block leaves rest, or slides backward, are covered by the
    same mode equations (the backward mode's); a block that reverses without sticking is
    not (a jump not derived here) and raises ``ValueError``.
    """
    rate = {}
    sig = {}
    for r in REGIMES:
        m = mode_conditions(r)
        rate[r] = {k: sp.lambdify((p3,), v.subs(p0, 1)) for k, v in m.costate.items()}
        sig[r] = sp.lambdify((p1, p2), m.switching.subs(p0, 1))
    q = {p1: 0.0, p2: 0.0, p3: float(c_d)}
    grad = [0.0] * (len(breaks) - 1)
    pieces = list(result.pieces)
    for k, pc in reversed(list(enumerate(pieces))):
        r = tuple(int(x) for x in pc.regime)
        nxt = tuple(int(x) for x in pieces[k + 1].regime) if k + 1 < len(pieces) else r
        for i, ps in enumerate((p1, p2)):
            if r[i] and not nxt[i]:
                q[ps] = 0.0  # the block stops and sticks at the end of this piece
            elif r[i] and nxt[i] and r[i] != nxt[i]:
                raise ValueError("a block reverses without sticking")
        h = pc.t1 - pc.t0
        if h <= 0:
            continue
        slope = {ps: float(rate[r][ps](q[p3])) if ps in rate[r] else 0.0 for ps in (p1, p2)}
        # p affine on the piece: p(t) = p(t1) - slope (t1 - t); sigma is linear in p
        end = sig[r](q[p1], q[p2])
        start = sig[r](q[p1] - slope[p1] * h, q[p2] - slope[p2] * h)
        a, b = pc.t0, pc.t1
        for j in range(len(breaks) - 1):
            lo, hi = max(a, breaks[j]), min(b, breaks[j + 1])
            if hi > lo:  # the integral of the linear sigma over [lo, hi]
                s_lo = start + (end - start) * (lo - a) / h
                s_hi = start + (end - start) * (hi - a) / h
                grad[j] += (s_lo + s_hi) / 2 * (hi - lo)
        q[p1] -= slope[p1] * h
        q[p2] -= slope[p2] * h
    return grad
