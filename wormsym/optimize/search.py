"""Local improvement of a gait by a general piecewise-constant force (no structure assumed).

The unknowns are the durations and forces of the gait's ``N`` segments and the velocities
at ``t = 0``; the constraints (sum of durations ``T``, velocities periodic, ``d``
periodic, ``E = L`` or ``E <= L``, ``|f| <= f_u``) and the objective are evaluated by the
exact simulator. SLSQP (finite differences) moves the gait; a Newton polish
(``scipy.optimize.root`` on the periodicity and excursion equations in the velocities,
the first segment's force and one duration) restores the constraints to round-off. The
result is a feasible gait (a *restriction*: its value is an achieved value, not a bound).
"""

from __future__ import annotations

import sys
import time

import numpy as np
from scipy.optimize import minimize, root

from ..simulate import PiecewiseConstant, simulate
from ..simulate.result import summary

__all__ = ["improve"]


def _run(prob, durs, vals, w0):
    br = np.concatenate([[0.0], np.cumsum(durs)])
    f = PiecewiseConstant(tuple(br), tuple(vals), periodic=True)
    r = simulate((prob.f_fw, prob.f_bw), f, (0.0, 0.0, w0[0], w0[1]), periods=1)
    s = summary(r, float(br[-1]))
    y1 = r.final_state
    return {
        "w": (y1[2] - w0[0], y1[3] - w0[1]),
        "drift": y1[1] - y1[0],
        "E": s["E"],
        "X": s["X"],
        "W": s["W"],
    }


def improve(gait, prob, progress: bool = False, maxiter: int = 60, budget: float = 40.0):
    """A better admissible gait near ``gait``, or None.

    Parameters
    ----------
    gait : wormsym.optimize.core.Gait
        The starting gait (admissible).
    prob : wormsym.optimize.core.Problem
        The instance.
    progress : bool
        Print progress to stderr.
    maxiter : int
        SLSQP iterations.
    budget : float
        Wall-time budget in seconds.
    """
    from .core import Gait, admissible, measure

    t0 = time.perf_counter()
    N = len(gait.segments)
    x0 = np.array([s[0] for s in gait.segments] + [s[1] for s in gait.segments] + list(gait.state0))
    T, L = prob.T, prob.L
    cache: dict = {}

    def ev(x):
        key = x.tobytes()
        if key not in cache:
            durs, vals, w0 = x[:N], x[N : 2 * N], x[2 * N :]
            if np.any(durs <= 0):
                cache[key] = None
            else:
                try:
                    cache[key] = _run(prob, durs, vals, w0)
                except Exception:  # noqa: BLE001 (an infeasible trial point)
                    cache[key] = None
        return cache[key]

    def obj(x):
        if time.perf_counter() - t0 > budget:
            raise TimeoutError
        r = ev(x)
        if r is None or r["X"] <= 0:
            return 1e3
        return r["W"] / (T * r["X"]) / prob.floor if prob.problem == "energy" else -r["X"] / T

    def eqs(x):
        r = ev(x)
        if r is None:
            return np.full(4 if prob.excursion == "equal" else 3, 1e3)
        out = [r["w"][0], r["w"][1], r["drift"]]
        if prob.excursion == "equal":
            out.append((r["E"] - L) / L)
        return np.array(out)

    cons = [
        {"type": "eq", "fun": eqs},
        {"type": "eq", "fun": lambda x: np.sum(x[:N]) - T},
    ]
    if prob.excursion == "at-most":
        cons.append({"type": "ineq", "fun": lambda x: (L - (ev(x) or {"E": 2 * L})["E"]) / L})
    bnds = [(1e-6, T)] * N + [(-prob.f_u, prob.f_u)] * N + [(None, None)] * 2
    try:
        res = minimize(
            obj,
            x0,
            method="SLSQP",
            bounds=bnds,
            constraints=cons,
            options={"maxiter": maxiter, "ftol": 1e-12, "eps": 1e-7},
        )
        x = res.x
    except TimeoutError:
        return None
    if progress:
        print(
            f"wormsym optimize: local search {time.perf_counter() - t0:.1f} s, "
            f"{len(cache)} simulations",
            file=sys.stderr,
            flush=True,
        )
    # Newton polish: velocities, the first force and the first/last durations
    x = x.copy()
    x[N : 2 * N] = np.clip(x[N : 2 * N], -prob.f_u, prob.f_u)
    x[:N] *= T / np.sum(x[:N])
    free = [2 * N, 2 * N + 1, N]
    if prob.excursion == "equal":
        free.append(N + 1)

    def polish(z):
        y = x.copy()
        y[free] = z
        r = ev(y)
        if r is None:
            return np.full(len(free), 1e3)
        out = [r["w"][0], r["w"][1], r["drift"]]
        if prob.excursion == "equal":
            out.append(r["E"] - L)
        return np.array(out)

    sol = root(polish, x[free], method="hybr", options={"xtol": 1e-14})
    x[free] = sol.x
    if np.any(np.abs(x[N : 2 * N]) > prob.f_u) or np.any(x[:N] <= 0):
        return None
    g = Gait(
        [[float(a), float(b)] for a, b in zip(x[:N], x[N : 2 * N], strict=True)],
        (float(x[2 * N]), float(x[2 * N + 1])),
        gait.source if gait.source.startswith("local") else f"local improvement of: {gait.source}",
    )
    g = measure(g, prob)
    return g if admissible(g, prob) else None
