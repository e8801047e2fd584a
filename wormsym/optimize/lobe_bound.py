"""Per-lobe inequalities for every admissible periodic gait, and their relaxation (numeric).

The per-lobe inequalities are proved in the module docstring of
:mod:`wormsym.optimize.bounds` (*per-lobe inequalities*) and in ``derivations/10-optimality.md``;
:func:`run_measures` measures them on a simulated motion, and the tests check every one of
them on random admissible periodic forces and on the best gaits known.

Their consequence is a finite-dimensional *relaxation* (:func:`lobe_relaxation`): the largest
``sum C_k / (f_fw T)`` over sets of runs that satisfy them. Every gait is a point of it, so its
supremum bounds ``V``. What this module computes is **not** that supremum: it is the best
point a multi-start local search (SLSQP) finds, a *lower* estimate of the supremum. It is
not a proved bound and is kept out of :func:`wormsym.optimize.bounds.speed_bound_all`; the
certified outer maximisation (over the number of runs and every split of time, impulse and
excursion) is open. Unit masses throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Run", "run_measures", "run_slacks", "lobe_relaxation"]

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
    """

    sign: int
    tau: float
    e: float
    P: float
    C: float
    u_a: float
    u_b: float
    D: float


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
            out += [(t0, tm, u0, um, v0, 0.0), (tm, t1, um, u1, 0.0, v1)]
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
        else:
            ua = ub = D = 0.0
        e = float(np.sum(np.abs(v0[idx] + v1[idx]) * dt[idx]))
        runs.append(Run(int(sign), float(np.sum(dt[idx])), e, P, C, ua, ub, D))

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
    k = 1.0 / (1.0 / f_u + 1.0 / (f_u + alpha))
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
    T: float, L: float, f_bw: float, f_fw: float, f_u: float, runs: int = 4, starts: int = 40
) -> float:
    """Best point found of the per-lobe relaxation: ``max sum C_k / (f_fw T)`` (not certified).

    Over ``runs`` runs of alternating sign, run ``k`` with impulse ``P_k``, ``u_a``, a gap
    ``g_k = D_k - P_k/alpha >= 0`` and an excursion ``e_k`` above its lower bound:
    ``0 <= C_k <= (u_a + beta P_k/(2 alpha)) P_k``, ``u_b = u_a + beta P_k/alpha - f_fw g_k >= 0``,
    ``e_k >= (u_a^2 + u_b^2)/f_u + 2 C_k/alpha``, ``e_k <= min(L, kappa tau_k^2)``,
    ``tau_k = (u_a + u_b)/f_u + P_k/alpha + g_k``; ``sum tau_k <= T``,
    ``sum P_k <= f_fw T``, rises equal falls. Runs without impulse are the runs with
    ``P_k = u_a = 0``. Every gait with ``E <= L`` and at most ``runs`` runs is a point of it.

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

    Returns
    -------
    float
        The best value of ``starts`` SLSQP starts: a lower estimate of the relaxation's
        supremum, **not** a proved bound.
    """
    from scipy.optimize import minimize

    n = runs
    alpha, beta = (f_fw + f_bw) / 2, (f_bw - f_fw) / 2
    b, c = beta / (2 * alpha), beta / alpha
    k = 1.0 / (1.0 / f_u + 1.0 / (f_u + alpha))
    signs = np.array([(-1) ** i for i in range(n)], dtype=float)

    def parts(x):
        ua, P, g, xx, short = x.reshape(n, 5).T
        ub = ua + c * P - f_fw * g
        C = (ua + b * P) * P - short  # C at most its bound (1)
        e = (ua**2 + ub**2) / f_u + 2 * C / alpha + xx
        tau = (ua + ub) / f_u + P / alpha + g
        return C, e, tau, ub, P

    def ineq(x):
        C, e, tau, ub, P = parts(x)
        return np.concatenate([L - e, ub, C, k * tau**2 - e, [T - tau.sum(), f_fw * T - P.sum()]])

    cons = [
        {"type": "ineq", "fun": ineq},
        {"type": "eq", "fun": lambda x: float(np.dot(signs, parts(x)[1]))},
    ]
    rng = np.random.default_rng(0)
    top = math.sqrt(f_u * L)
    best = 0.0
    for _ in range(starts):
        x0 = np.column_stack([
            rng.uniform(0.2, 1.0, n) * top, rng.uniform(0, 2 * f_fw * T / n, n),
            rng.uniform(0, 0.3, n), rng.uniform(0, 0.2 * L, n), np.zeros(n),
        ]).ravel()  # fmt: skip
        res = minimize(lambda x: -float(parts(x)[0].sum()), x0, constraints=cons,
                       bounds=[(0, None)] * (5 * n), method="SLSQP",
                       options={"maxiter": 1000})  # fmt: skip
        if res.success and np.all(ineq(res.x) >= -1e-9):
            best = max(best, -float(res.fun))
    return best / (f_fw * T)
