"""Per-lobe inequalities for every admissible periodic gait, their relaxation and the bound.

The per-lobe inequalities are proved in the module docstring of
:mod:`wormsym.optimize.bounds` (*per-lobe inequalities*) and in ``derivations/10-optimality.md``;
:func:`run_measures` measures them on a simulated motion, and the tests check every one of
them on random admissible periodic forces and on the best gaits known.

Their consequence is a finite-dimensional *relaxation*: the largest ``sum C_k / (f_fw T)``
over sets of runs that satisfy them. Every gait is a point of it, so its supremum bounds
``V``. :func:`lobe_relaxation` is a multi-start local search over it (SLSQP): a *lower*
estimate of the supremum, not a bound. :func:`speed_bound_lobes` bounds the supremum from
above (the impulse priced, time and the rises-equal-falls balance kept exact on a grid, each
run bounded in closed form on its cell): a proved bound (*per-lobe bound* in
:mod:`wormsym.optimize.bounds`). :func:`speed_bound_problem`, the bound of every speed
verdict, is the least of it and the closed-form bounds; ``bench/lobe_bound.py`` tabulates
both at the paper's constants. Unit masses throughout.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from wormsym.optimize.bounds import kappa, speed_bound_all, speed_bound_closed

__all__ = [
    "Run",
    "run_measures",
    "run_slacks",
    "lobe_relaxation",
    "chain_relaxation",
    "run_value_table",
    "knapsack_value",
    "side_capacity",
    "speed_bound_lobes",
    "speed_bound_problem",
]

#: ``rho`` above this counts as impulse (``rho`` is a difference quotient of ``u``)
RHO_TOL = 1e-9


@dataclass(frozen=True)
class Run:
    """One run of a periodic motion: a maximal interval where ``v`` keeps a (weak) sign.

    Attributes
    ----------
    sign : int
        ``+1`` where ``d`` rises, ``-1`` where it falls.
    tau : float
        The run's length.
    e : float
        ``|d|``'s monotone move over it, ``2 int |v| dt``.
    P, C : float
        ``int rho dt`` and ``int u rho dt`` over it (``rho = u' + f_fw``).
    u_a, u_b : float
        ``u`` at the first and the last instant of impulse (``rho > 0``); 0 without impulse.
    D : float
        ``t_b - t_a``, from the first to the last instant of impulse (0 without impulse).
    head : float
        From the run's start to ``t_a`` (0 without impulse): with ``tau - head - D`` after
        ``t_b``, the run's share of the gaps between impulse windows.
    """

    sign: int
    tau: float
    e: float
    P: float
    C: float
    u_a: float
    u_b: float
    D: float
    head: float = 0.0


def _subpieces(pieces):
    """``(t0, t1, u0, u1, v0, v1)`` arrays, pieces split where ``v`` (linear) changes sign."""
    out = []
    for p in pieces:
        if not p.t1 > p.t0:
            continue
        t0, t1 = p.t0, p.t1
        u0, u1 = (p.y0[2] + p.y0[3]) / 2, (p.y1[2] + p.y1[3]) / 2
        v0, v1 = (p.y0[3] - p.y0[2]) / 2, (p.y1[3] - p.y1[2]) / 2
        if v0 * v1 < 0:
            s = v0 / (v0 - v1)
            tm, um = t0 + s * (t1 - t0), u0 + s * (u1 - u0)
            # a zero of v that rounds onto an end leaves an empty part: drop it (its rho is 0/0)
            parts = ((t0, tm, u0, um, v0, 0.0), (tm, t1, um, u1, 0.0, v1))
            out += [q for q in parts if q[1] > q[0]]
        else:
            out.append((t0, t1, u0, u1, v0, v1))
    return np.array(out, dtype=float)


def run_measures(pieces, f_fw: float) -> list[Run]:
    """The runs of one period of a periodic motion made of pieces (``u``, ``v`` linear on each).

    Parameters
    ----------
    pieces : sequence of ``wormsym.simulate.result.Piece``
        One period of a periodic orbit of a piecewise-constant force.
    f_fw : float
        Forward friction.

    Returns
    -------
    list of Run
        In time order, starting at a change of sign of ``v``; empty if ``v`` never changes
        sign.
    """
    a = _subpieces(pieces)
    t0, t1, u0, u1, v0, v1 = a.T
    dt = t1 - t0
    sgn = np.sign(v0 + v1)
    nz = np.nonzero(sgn)[0]
    if len(nz) == 0:
        return []
    changes = [i for j, i in enumerate(nz) if sgn[i] != sgn[nz[j - 1]]]
    if not changes:
        return []
    order = np.roll(np.arange(len(a)), -changes[0])
    rho = (u1 - u0) / dt + f_fw
    runs, cur = [], []
    current = sgn[order[0]]

    def close(idx, sign):
        idx = np.array(idx)
        imp = idx[rho[idx] > RHO_TOL]
        P = float(np.sum(rho[idx] * dt[idx]))
        C = float(np.sum(rho[idx] * (u0[idx] + u1[idx]) / 2 * dt[idx]))
        if len(imp):
            ua, ub = float(u0[imp[0]]), float(u1[imp[-1]])
            # times measured along the rotated order (the run may wrap the period's end)
            pos = {int(i): k for k, i in enumerate(idx)}
            D = float(np.sum(dt[idx[pos[int(imp[0])] : pos[int(imp[-1])] + 1]]))
            head = float(np.sum(dt[idx[: pos[int(imp[0])]]]))
        else:
            ua = ub = D = head = 0.0
        e = float(np.sum(np.abs(v0[idx] + v1[idx]) * dt[idx]))
        runs.append(Run(int(sign), float(np.sum(dt[idx])), e, P, C, ua, ub, D, head))

    for i in order:
        if sgn[i] != 0 and sgn[i] != current:
            close(cur, current)
            cur, current = [], sgn[i]
        cur.append(i)
    close(cur, current)
    return runs


def run_slacks(run: Run, f_bw: float, f_fw: float, f_u: float) -> dict[str, float]:
    """The per-lobe inequalities on one run, each as a slack that is ``>= 0`` when it holds.

    With ``alpha = (f_fw + f_bw)/2``, ``beta = (f_bw - f_fw)/2``, ``kappa`` of
    :func:`wormsym.optimize.bounds.kappa`:

    - ``contribution``: ``C <= (u_a + beta P / (2 alpha)) P``;
    - ``excursion``: ``e >= (u_a^2 + u_b^2)/f_u + 2 C / alpha``;
    - ``time``: ``tau >= (u_a + u_b)/f_u + D``;
    - ``impulse_time``: ``D >= P / alpha``;
    - ``u_balance``: ``u_b - u_a = P - f_fw D`` (an identity: the slack is ``-|difference|``,
      0 up to round-off);
    - ``swing``: ``e <= kappa tau^2``.

    Parameters
    ----------
    run : Run
        One run of :func:`run_measures`.
    f_bw, f_fw, f_u : float
        Friction coefficients and the actuator bound.

    Returns
    -------
    dict of str to float
    """
    alpha, beta = (f_fw + f_bw) / 2, (f_bw - f_fw) / 2
    k = kappa(f_bw, f_fw, f_u)
    r = run
    return {
        "contribution": (r.u_a + beta * r.P / (2 * alpha)) * r.P - r.C,
        "excursion": r.e - (r.u_a**2 + r.u_b**2) / f_u - 2 * r.C / alpha,
        "time": r.tau - (r.u_a + r.u_b) / f_u - r.D,
        "impulse_time": r.D - r.P / alpha,
        "u_balance": -abs(r.u_b - r.u_a - (r.P - f_fw * r.D)),
        "swing": k * r.tau**2 - r.e,
    }


def lobe_relaxation(
    T: float, L: float, f_bw: float, f_fw: float, f_u: float, runs: int = 4, starts: int = 40,
    exact: bool = False,
) -> float:  # fmt: skip
    """Best point found of the relaxation ``max sum C_k / (f_fw T)``: a lower estimate, no bound.

    Over ``runs`` runs of alternating sign, run ``k`` with impulse ``P_k``, ``u_a``, a gap
    ``g_k = D_k - P_k/alpha >= 0`` and an excursion ``e_k`` above its lower bound:
    ``0 <= C_k <= (u_a + beta P_k/(2 alpha)) P_k``, ``u_b = u_a + beta P_k/alpha - f_fw g_k >= 0``,
    ``e_k >= (u_a^2 + u_b^2)/f_u + 2 C_k/alpha``, ``e_k <= min(L, kappa tau_k^2)``,
    ``tau_k = (u_a + u_b)/f_u + P_k/alpha + g_k``; ``sum tau_k <= T``,
    ``sum P_k <= f_fw T`` (with ``exact``, both with equality, as on every gait: the runs
    fill the period and the momentum returns), rises equal falls. Runs without impulse are
    the runs with ``P_k = u_a = 0``. Every gait with ``E <= L`` and at most ``runs`` runs is
    a point of it.

    Parameters
    ----------
    T, L : float
        Period and excursion bound.
    f_bw, f_fw, f_u : float
        Friction coefficients and the actuator bound.
    runs : int
        The number of runs (even: they alternate).
    starts : int
        Random SLSQP starts (seeded).
    exact : bool
        The sums of the lengths and of the impulses as equalities (a smaller relaxation,
        harder for the local search with many runs).

    Returns
    -------
    float
        The best value of ``starts`` SLSQP starts: a lower estimate of the relaxation's
        supremum, **not** a proved bound.
    """
    n = runs
    alpha, beta = (f_fw + f_bw) / 2, (f_bw - f_fw) / 2
    b, c = beta / (2 * alpha), beta / alpha
    k = kappa(f_bw, f_fw, f_u)
    signs = np.array([(-1) ** i for i in range(n)], dtype=float)

    def parts(x):
        ua, P, g, xx, short = x.reshape(n, 5).T
        ub = ua + c * P - f_fw * g
        C = (ua + b * P) * P - short  # C at most its bound (1)
        e = (ua**2 + ub**2) / f_u + 2 * C / alpha + xx
        tau = (ua + ub) / f_u + P / alpha + g
        return C, e, tau, ub, P

    def sums(x):
        C, e, tau, ub, P = parts(x)
        return np.array([T - tau.sum(), f_fw * T - P.sum()])

    def ineq(x):
        C, e, tau, ub, P = parts(x)
        own = np.concatenate([L - e, ub, C, k * tau**2 - e])
        return own if exact else np.concatenate([own, sums(x)])

    def eq(x):
        balance = np.array([float(np.dot(signs, parts(x)[1]))])
        return np.concatenate([balance, sums(x)]) if exact else balance

    top = math.sqrt(f_u * L)

    def start(rng):
        return np.column_stack([
            rng.uniform(0.2, 1.0, n) * top, rng.uniform(0, 2 * f_fw * T / n, n),
            rng.uniform(0, 0.3, n), rng.uniform(0, 0.2 * L, n), np.zeros(n),
        ]).ravel()  # fmt: skip

    best = _best_of_starts(lambda x: float(parts(x)[0].sum()), ineq, eq, start, starts, 1e-9)
    return best / (f_fw * T)


def _best_of_starts(value, ineq, eq, start, starts: int, ineq_tol: float) -> float:
    """The largest ``value`` SLSQP reaches from ``starts`` seeded starts: no bound.

    Starts from ``start(rng)``; only points with ``ineq >= -ineq_tol``, ``|eq| <= 1e-8`` and
    every variable ``>= 0`` count; 0 if none converges to such a point.
    """
    from scipy.optimize import minimize

    cons = [{"type": "ineq", "fun": ineq}, {"type": "eq", "fun": eq}]
    rng = np.random.default_rng(0)
    best = 0.0
    for _ in range(starts):
        x0 = start(rng)
        res = minimize(lambda x: -value(x), x0, constraints=cons,
                       bounds=[(0, None)] * len(x0), method="SLSQP",
                       options={"maxiter": 1000})  # fmt: skip
        ok = np.all(ineq(res.x) >= -ineq_tol) and np.all(np.abs(eq(res.x)) <= 1e-8)
        if res.success and ok:
            best = max(best, -float(res.fun))
    return best


def chain_relaxation(
    T: float, L: float, f_bw: float, f_fw: float, f_u: float, runs: int = 4, starts: int = 40
) -> float:
    """Best point found of the relaxation with ``u`` chained through the runs: no bound.

    :func:`lobe_relaxation` with each run's entry level tied to the last run's exit, as the
    impulse-windows bound ties them (module docstring of :mod:`wormsym.optimize.bounds`):
    run ``k`` starts (where ``v`` vanishes) at ``u = w_k``, falls at ``f_fw`` for a head
    ``pre_k >= u_a/f_u`` to ``u_a = w_k - f_fw pre_k``, takes its impulse
    (``u_b = u_a + beta P/alpha - f_fw g'``, ``g' >= 0``), and falls for a tail
    ``post_k >= u_b/f_u`` to ``w_(k+1) = u_b - f_fw post_k``; ``w`` returns after the last
    run. The per-lobe inequalities hold on every run, the lengths add up to ``T`` (so the
    impulses to ``f_fw T``), rises equal falls and ``e <= L``. Every gait with ``runs``
    runs, *all of which take impulse*, is a point of it.

    Returns
    -------
    float
        The best value of ``starts`` SLSQP starts (seeded): a lower estimate of the
        supremum, **not** a proved bound.
    """
    n = runs
    alpha, beta = (f_fw + f_bw) / 2, (f_bw - f_fw) / 2
    b, c = beta / (2 * alpha), beta / alpha
    k = kappa(f_bw, f_fw, f_u)
    signs = np.array([(-1) ** i for i in range(n)], dtype=float)

    def parts(x):
        w, pre, P, g, post, short, xx = x.reshape(n, 7).T
        ua = w - f_fw * pre
        ub = ua + c * P - f_fw * g
        C = (ua + b * P) * P - short  # C at most its bound (1)
        e = (ua**2 + ub**2) / f_u + 2 * C / alpha + xx
        tau = pre + P / alpha + g + post
        return w, ua, ub, ub - f_fw * post, C, e, tau, pre, post

    def ineq(x):
        w, ua, ub, _, C, e, tau, pre, post = parts(x)
        return np.concatenate([L - e, ua, ub, C, k * tau**2 - e, pre - ua / f_u,
                               post - ub / f_u])  # fmt: skip

    def eq(x):
        w, _, _, w_end, _, e, tau, _, _ = parts(x)
        return np.concatenate([np.roll(w_end, 1) - w, [float(np.dot(signs, e)), T - tau.sum()]])

    top = math.sqrt(f_u * L)

    def start(rng):
        return np.column_stack([
            rng.uniform(0.2, 1.0, n) * top, rng.uniform(0, 0.3, n),
            rng.uniform(0, 2 * f_fw * T / n, n), rng.uniform(0, 0.3, n), rng.uniform(0, 0.3, n),
            np.zeros(n), rng.uniform(0, 0.2 * L, n),
        ]).ravel()  # fmt: skip

    best = _best_of_starts(lambda x: float(parts(x)[4].sum()), ineq, eq, start, starts, 1e-8)
    return best / (f_fw * T)


#: ``(time cells, excursion cells)`` of :func:`speed_bound_lobes`
LOBE_GRID = (400, 24)
#: the coarse grid on which :func:`speed_bound_lobes` chooses the impulse price ``mu``
LOBE_PRICE_GRID = (80, 16)
#: golden-section steps of the price search, over ``[PRICE_SPLIT, 1]`` and over
#: ``[-1, PRICE_SPLIT]`` times the reference bound
PRICE_STEPS = (8, 12)
#: where the price search splits its range (the best price lies above it at the paper's
#: constants, below it towards isotropy), and the step of the probe that decides the side
PRICE_SPLIT, PRICE_PROBE = 0.45, 0.05
#: the largest ``M^2 (T/sqrt(L/kappa) + 1)`` of :func:`speed_bound_lobes` (its knapsack's
#: work per time cell, up to the factor ``N``): at the paper's constants the default grid
#: is kept for ``L >= 1.58``
LOBE_WORK = 8000


def _cell_upper(tau, ell, s0, s1, f_fw: float, f_u: float, alpha: float, mu: float):
    """The largest ``C - mu P`` of a run with time ``<= tau``, ``lo <= ell``, ``s in [s0, s1]``.

    ``C <= a P - k P^2`` with ``a = (s1 (1 - f_fw/f_u) + f_fw tau)/2``, ``k = f_fw/(2 alpha)``,
    and ``C <= B = alpha (ell - s0^2/(2 f_u))/2``, for ``0 <= P <= alpha (tau - s0/f_u)``: the
    least of the two less ``mu P`` is concave in ``P`` (for every real ``mu``), so its largest
    value is at a candidate: the parabola's clipped stationary point, the two points where
    the parabola meets ``B`` (the kinks), or the end ``P = alpha (tau - s0/f_u)`` (module
    docstring of :mod:`wormsym.optimize.bounds`, *per-lobe bound*).
    """
    a = (s1 * (1 - f_fw / f_u) + f_fw * tau) / 2
    k = f_fw / (2 * alpha)
    B = alpha * (ell - s0**2 / (2 * f_u)) / 2
    p_max = np.maximum(alpha * (tau - s0 / f_u), 0.0)
    disc = a * a - 4 * k * B
    root = np.sqrt(np.maximum(disc, 0.0))
    den = a + root  # the smaller root as 2B/den: no cancellation
    with np.errstate(invalid="ignore", divide="ignore"):
        p_cross = np.where(disc >= 0, np.where(den > 0, 2 * B / den, 0.0), np.inf)
    p_top = np.where(disc >= 0, (a + root) / (2 * k), np.inf)  # the larger root (mu < 0)

    def value(P):
        return np.minimum(a * P - k * P * P, B) - mu * P

    if mu >= 0:  # past the first kink the function falls: the clipped stationary point
        best = value(np.clip((a - mu) / (2 * k), 0.0, np.minimum(p_cross, p_max)))
    else:
        best = value(np.clip((a - mu) / (2 * k), 0.0, p_max))
        for P in (np.minimum(p_cross, p_max), np.minimum(p_top, p_max), p_max):
            best = np.maximum(best, value(P))
    return np.where(B >= 0, best, 0.0)


#: the search over ``s`` of :func:`run_value_table`: ``n0`` cells, then ``(split, keep)``
#: per level: the ``keep`` cells of largest bound are each split in ``split``
RUN_CELLS = (96, (6, 16), (6, 16), (6, 8))
#: the same, for the coarse tables of the price search (they only place ``mu``)
PRICE_CELLS = (48, (6, 8), (6, 8))


def run_value_table(
    T: float, L: float, f_bw: float, f_fw: float, f_u: float, mu: float, grid: tuple[int, int],
    cells: tuple = RUN_CELLS,
) -> np.ndarray:  # fmt: skip
    """``W[i, j]``: at least ``C - mu P`` of every run with ``tau <= i h`` and ``lo <= j delta``.

    ``h = T/N``, ``delta = L/M`` (``grid = (N, M)``); ``lo = (u_a^2 + u_b^2)/f_u + 2C/alpha``,
    the run's least excursion. The sum ``s = u_a + u_b`` runs over
    ``[0, min(f_u tau, sqrt(2 f_u ell))]``, covered by ``cells[0]`` cells each bounded by
    ``_cell_upper``; at each further level ``(split, keep)`` the ``keep`` cells of largest
    bound are split into ``split`` cells, the others keep their bound. The largest bound
    over the final cover is an upper bound by construction (a branch and bound without
    pruning: every cell of the cover is bounded).

    Returns
    -------
    numpy.ndarray
        Shape ``(N + 1, M + 1)``, ``>= 0`` (a run without impulse has value 0).
    """
    N, M = grid
    alpha = (f_fw + f_bw) / 2
    kap = kappa(f_bw, f_fw, f_u)
    tau = (T / N) * np.arange(N + 1)[:, None, None]
    ell = (L / M) * np.arange(M + 1)[None, :, None]
    ell = np.minimum(np.minimum(ell, L), kap * tau**2)  # lo <= e <= min(L, kappa tau^2)
    top = np.minimum(f_u * tau, np.sqrt(2 * f_u * ell))
    k = np.arange(cells[0] + 1) / cells[0]
    shape = (N + 1, M + 1, cells[0])
    s0, s1 = np.broadcast_to(top * k[:-1], shape), np.broadcast_to(top * k[1:], shape)
    best = np.zeros((N + 1, M + 1))
    for split, keep in cells[1:]:
        U = _cell_upper(tau, ell, s0, s1, f_fw, f_u, alpha, mu)
        order = np.argpartition(-U, keep, axis=2)
        rest = np.take_along_axis(U, order[..., keep:], axis=2)
        best = np.maximum(best, rest.max(axis=2))  # the cells not split keep their bound
        a0 = np.take_along_axis(s0, order[..., :keep], axis=2)[..., None]
        a1 = np.take_along_axis(s1, order[..., :keep], axis=2)[..., None]
        q = np.arange(split + 1) / split
        edges = a0 + (a1 - a0) * q
        edges[..., -1] = a1[..., 0]  # the last sub-cell ends exactly where its parent does
        s0 = edges[..., :-1].reshape(N + 1, M + 1, keep * split)
        s1 = edges[..., 1:].reshape(N + 1, M + 1, keep * split)
    U = _cell_upper(tau, ell, s0, s1, f_fw, f_u, alpha, mu)
    return np.maximum(np.maximum(best, U.max(axis=2)), 0.0)


def side_capacity(t: float, L: float, kap: float) -> float:
    """The largest ``sum min(L, kappa tau_k^2)`` over runs with ``sum tau_k <= t``.

    Whole runs of ``sqrt(L/kappa)`` and one remainder (``min(L, kappa tau^2)`` is convex up to
    there and flat after: two short runs merge into a longer one without losing capacity).
    """
    t_full = math.sqrt(L / kap)
    q = math.floor(t / t_full)
    return q * L + min(L, kap * (t - q * t_full) ** 2)


#: elements of one block of the knapsack's dynamic programme (it stays in the cache)
DP_BLOCK = 1 << 17


def _floor(x: float) -> int:
    return math.floor(x * (1 + 1e-12) + 1e-12)  # never below the exact floor by round-off


def _lobe_value(T, L, f_bw, f_fw, f_u, mu, grid, cells=RUN_CELLS) -> float:
    """``mu f_fw T`` plus the grid's largest sum of run values (an upper bound of ``sum C``)."""
    alpha = (f_fw + f_bw) / 2
    W = run_value_table(T, L, f_bw, f_fw, f_u, mu, grid, cells)
    # runs with tau <= h (not in the knapsack) are worth at most (f_u h/2 - mu) P <= c tau,
    # c = alpha (f_u h/2 - mu)_+
    c = alpha * max(f_u * (T / grid[0]) / 2 - mu, 0.0)
    return mu * f_fw * T + knapsack_value(T, L, f_bw, f_fw, f_u, W, grid, c)


def knapsack_value(
    T: float, L: float, f_bw: float, f_fw: float, f_u: float, W: np.ndarray,
    grid: tuple[int, int], c: float,
) -> float:  # fmt: skip
    """The per-lobe knapsack: the largest sum of run values ``W`` over both signs' runs.

    Module docstring of :mod:`wormsym.optimize.bounds`, *per-lobe bound*, steps (3) and (4):
    ``W[i, j]`` bounds a run with ``tau <= i h`` and ``lo <= j delta`` (``grid = (N, M)``,
    ``h = T/N``, ``delta = L/M``), which uses more than ``(i - 1) h`` of time and ``(j - 1)
    delta`` of ``lo``; each sign's runs are an unbounded knapsack over time and ``lo``, the
    rises' ``lo`` within the falls' capacity and conversely, and the runs shorter than a time
    cell are worth at most ``c`` per unit of their time.

    Returns
    -------
    float
        The largest total (without the price term ``mu f_fw T``).
    """
    N, M = grid
    kap = kappa(f_bw, f_fw, f_u)
    h, dl = T / N, L / M
    NA = _floor(side_capacity(T, L, kap) / dl)
    G = np.zeros((N + 1, NA + 1))
    R = np.zeros((N + 1, NA + 1))  # R[N - m] = G[m]: the rows G[n - 1], G[n - 2], ... contiguous
    # a run cell longer than the last one that adds value is dominated by that one
    grows = np.nonzero((W[1:, 1:] > W[:-1, 1:]).any(axis=1))[0]
    i_top = max(int(grows[-1]) + 1 if len(grows) else 1, 2)
    # run cells i >= 2 (they use i - 1 >= 1 time cells), j >= 1 (j - 1 excursion cells)
    items = W[2 : i_top + 1, 1 : min(M, NA + 1) + 1]
    for n in range(1, N + 1):
        k = min(n, len(items))
        best = G[n - 1].copy()
        if k:
            rows = R[N - n + 1 : N - n + 1 + k]  # G[n - 1 - q] for q = 0 .. k - 1
            step = max(1, DP_BLOCK // (k * (NA + 1)))  # excursion columns per block
            for j0 in range(0, items.shape[1], step):
                blk = items[:k, j0 : j0 + step]
                reach = (blk[:, :, None] + rows[:, None, :]).max(axis=0)
                for dj in range(blk.shape[1]):
                    j = j0 + dj
                    np.maximum(best[j:], reach[dj, : NA + 1 - j], out=best[j:])
        G[n] = np.maximum.accumulate(best)
        R[N - n] = G[n]
    # with q = floor(t/h) for the total time t of one sign's runs shorter than a cell, they
    # are worth less than c h (q + 1), and the other runs of that sign use at most n - q cells
    if c > 0:
        for n in range(1, N + 1):
            np.maximum(G[n], G[n - 1] + c * h, out=G[n])
        G += c * h
    total = 0.0
    for n_r in range(N + 1):
        a_r = min(NA, _floor(side_capacity(max(T - n_r * h, 0.0), L, kap) / dl))
        a_f = min(NA, _floor(side_capacity(min(T, (n_r + 1) * h), L, kap) / dl))
        total = max(total, G[n_r, a_r] + G[N - n_r, a_f])
    return total


@functools.lru_cache(maxsize=256)
def _speed_bound_lobes(T, L, f_bw, f_fw, f_u, v_b, grid, price_grid, steps) -> float:
    g = (math.sqrt(5) - 1) / 2

    def coarse(mu: float) -> float:
        return _lobe_value(T, L, f_bw, f_fw, f_u, mu, price_grid, PRICE_CELLS)

    # every real mu is a valid price, and the value is convex in mu: if it still falls below
    # PRICE_SPLIT * v_b the best price lies below (towards isotropy, negative), else above
    edge = PRICE_SPLIT * v_b
    if coarse(edge - PRICE_PROBE * v_b) < coarse(edge):
        a, b, steps = -v_b, edge, steps[1]
    else:
        a, b, steps = edge, v_b, steps[0]

    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = coarse(c), coarse(d)
    for _ in range(steps):  # the value is convex in mu (a largest of affine functions)
        if fc <= fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = coarse(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = coarse(d)
    mu = (a + b) / 2
    return (1 + 1e-12) * _lobe_value(T, L, f_bw, f_fw, f_u, mu, grid) / (f_fw * T)


def speed_bound_lobes(
    T: float, L: float, f_bw: float, f_fw: float, f_u: float, reference: float | None = None,
    grid: tuple[int, int] = LOBE_GRID, price_grid: tuple[int, int] = LOBE_PRICE_GRID,
) -> float:  # fmt: skip
    """The per-lobe speed bound: ``V`` of every periodic gait with ``E <= L`` is at most this.

    The per-lobe inequalities summed over the runs of both signs, with the impulse priced at
    ``mu`` and the time and the rises-equal-falls balance kept exact on a grid (module
    docstring of :mod:`wormsym.optimize.bounds`, *per-lobe bound*, where it is proved). Every
    real ``mu`` gives a bound (below ``f_u h/2`` the runs shorter than a time cell are
    charged by their time); ``mu`` is chosen by golden section on ``price_grid``, over
    ``[0.45, 1] * reference`` or, where the value still falls below ``0.45 * reference``
    (it is convex in ``mu``), over ``[-1, 0.45] * reference``: the best price is near ``0.66``
    of it at the paper's constants and negative towards isotropy. The choice only makes the
    bound tighter; the bound is computed on ``grid``.

    The knapsack's excursion budget has about ``M (T/sqrt(L/kappa) + 1)`` cells, so its work
    grows like ``M^2 T/sqrt(L/kappa)``: where ``L`` is small against ``kappa T^2``, ``M`` is
    lowered to keep ``M^2 (T/sqrt(L/kappa) + 1) <= LOBE_WORK`` (a coarser grid is still a
    bound), and where even ``M = 1`` exceeds it the result is ``inf`` (no bound from this
    argument: the closed-form bounds stand alone). At the paper's constants that is
    ``L < 1.58`` for the first and ``L < 4.1e-6`` for the second.

    Parameters
    ----------
    T, L : float
        Period and excursion bound. The proof bounds every gait with ``E <= L`` directly
        (each run's excursion is at most ``L``); the computed values on different ``L``
        (different grids) need not be monotone in ``L``.
    f_bw, f_fw, f_u : float
        Friction coefficients and the actuator bound.
    reference : float, optional
        Any proved upper bound of ``V``, default :func:`wormsym.optimize.bounds.speed_bound_all`:
        it places the price search, not the bound.
    grid, price_grid : tuple of int
        ``(N, M)``: ``N`` time cells of ``T/N`` and ``M`` excursion cells of ``L/M``.

    Returns
    -------
    float
        The bound, or ``inf``.
    """
    c = T / math.sqrt(L / kappa(f_bw, f_fw, f_u)) + 1  # run lengths of a full run per period
    m_top = math.floor(math.sqrt(LOBE_WORK / c))
    if m_top < 1:
        return math.inf
    grid = (grid[0], min(grid[1], m_top))
    price_grid = (price_grid[0], min(price_grid[1], m_top))
    if reference is None:
        reference = speed_bound_all(T, L, f_bw, f_fw, f_u)
    args = (float(T), float(L), float(f_bw), float(f_fw), float(f_u), float(reference))
    return _speed_bound_lobes(*args, tuple(grid), tuple(price_grid), PRICE_STEPS)


def speed_bound_problem(
    T: float, L: float, f_bw: float, f_fw: float, f_u: float, excursion: str = "equal"
) -> float:
    """The proved speed bound of the speed problem (``E = L`` or ``E <= L``): every verdict's.

    The least of the closed-form bounds
    (:func:`wormsym.optimize.bounds.speed_bound_closed`) and the per-lobe bound
    :func:`speed_bound_lobes` at ``L`` (it bounds every gait with ``E <= L``, so also
    ``E = L``). The per-lobe bound needs ``f_fw > 0`` (it divides by the impulse
    ``f_fw T``); without it the closed-form bounds stand alone. Two equal unit masses.

    Parameters
    ----------
    T, L : float
        Period and excursion.
    f_bw, f_fw, f_u : float
        Friction coefficients and the actuator bound.
    excursion : {"equal", "at-most"}
        ``E = L`` or ``E <= L``.

    Returns
    -------
    float
    """
    closed = speed_bound_closed(T, L, f_bw, f_fw, f_u, excursion)
    if not (f_fw > 0 and L > 0):
        return closed
    return min(closed, speed_bound_lobes(T, L, f_bw, f_fw, f_u))
