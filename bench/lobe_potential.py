"""What a potential on the entry level of ``u`` does to the per-lobe bound: an estimate.

Usage: ``.venv/bin/python bench/lobe_potential.py [--out bench/lobe_potential.csv]``

The per-lobe bound (``wormsym.optimize.lobe_bound.speed_bound_lobes``) leaves each run's
level of ``u`` free. Chaining it through a potential is the Lagrangian dual of the chain: for
any ``phi``, ``sum (phi(w_end) - phi(w_start)) = 0`` over the runs of a period (``w`` the level
where a run starts, ``w_end = w + P - f_fw tau`` where it ends), so each run's value may be
``max over w of C - mu P + phi(w_end) - phi(w_start)`` and the knapsack stays separable. This
script estimates the best bound that route gives at the map's worst speed points (``E = L``,
``bench/gap_map.csv``) for three families: no potential, ``phi = gamma w^2`` (``gamma`` on a
grid) and a non-decreasing six-piece linear ``phi`` (Nelder-Mead from the best quadratic), with
``mu`` on a grid. Each run's value is *sampled* on a grid of ``(w, P)`` and the knapsack is
the per-lobe one on a coarse grid (80 time cells, 12 excursion cells), so the numbers are
estimates of the route's reach, **not** bounds, and the search over ``phi`` is local.
Chapter 10 reads the committed ``bench/lobe_potential.csv``.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np
from csv_table import write_table

from wormsym.optimize.bounds import kappa, speed_bound_all
from wormsym.optimize.lobe_bound import knapsack_value
from wormsym.optimize.study import read_gap_map

COLUMNS = ["ratio", "L", "best_found", "bound", "none", "quadratic", "piecewise", "seconds"]
RATIOS = (0.5, 0.7, 0.9)
GRID, SAMPLES = (80, 12), (40, 40)
T, FB, FU = 10.0, 1.0, 5.0


def table(L, ff, mu, phi):
    """Each run's value ``C - mu P + phi(w_end) - phi(w)``, sampled over ``(w, P)``."""
    N, M = GRID
    alpha, beta = (ff + FB) / 2, (FB - ff) / 2
    b, r, kap = beta / (2 * alpha), ff / FU, kappa(FB, ff, FU)
    w = np.linspace(0, math.sqrt(FU * L) * (1 + r), SAMPLES[0])[:, None]
    W = np.zeros((N + 1, M + 1))
    for i in range(1, N + 1):
        tau = i * T / N
        P = np.linspace(0, alpha * tau, SAMPLES[1])[None, :]
        w_end = w + P - ff * tau
        ub = np.maximum(w_end / (1 - r), 0)  # the tail climbs down from u_b at rate f_u
        ua_hi, ua_lo = w / (1 + r), np.maximum(0, ub - 2 * b * P)
        ok0 = (w_end >= 0) & (ua_hi >= ua_lo)
        pot = phi(np.maximum(w_end, 0)) - phi(w)
        for j in range(1, M + 1):
            ell = min(L * j / M, L, kap * tau * tau)

            def C(ua, ell=ell, P=P, ub=ub):
                return np.minimum((ua + b * P) * P, alpha * (ell - (ua**2 + ub**2) / FU) / 2)

            disc = P * P - 4 * alpha / (2 * FU) * (b * P * P - alpha * (ell - ub**2 / FU) / 2)
            ux = (-P + np.sqrt(np.maximum(disc, 0))) / (alpha / FU)
            best = np.maximum(C(ua_hi), C(ua_lo))
            best = np.maximum(best, np.where(disc >= 0, C(np.clip(ux, ua_lo, ua_hi)), -np.inf))
            v = np.where(ok0 & (best >= 0), best - mu * P + pot, -np.inf)
            W[i, j] = max(float(v.max()), 0.0)
    return W


def value(L, ff, mu, phi):
    alpha = (ff + FB) / 2
    c = alpha * max(FU * (T / GRID[0]) / 2 - mu, 0.0)
    W = table(L, ff, mu, phi)
    return (mu * ff * T + knapsack_value(T, L, FB, ff, FU, W, GRID, c)) / (ff * T)


def best_over_mu(L, ff, phi, ref):
    return min(value(L, ff, m * ref, phi) for m in np.linspace(-1, 1, 21))


def main() -> int:
    from scipy.optimize import minimize

    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="bench/lobe_potential.csv")
    a = ap.parse_args()
    gmap = read_gap_map(Path(__file__).with_name("gap_map.csv"))
    rows = []
    for ff in RATIOS:
        t = time.perf_counter()
        pts = [r for r in gmap if r.ratio == ff and r.problem == "speed"
               and r.excursion == "equal" and r.gap == r.gap]  # fmt: skip
        p = max(pts, key=lambda r: r.gap)
        ref = speed_bound_all(T, p.L, FB, ff, FU)
        none = best_over_mu(p.L, ff, lambda w: 0 * w, ref)
        quad = {g: best_over_mu(p.L, ff, lambda w, g=g: g * w * w, ref)
                for g in (0.2, 0.5, 1.0, 2.0, 3.0, 4.0)}  # fmt: skip
        g0 = min(quad, key=quad.get)
        knots = np.linspace(0, math.sqrt(FU * p.L) * (1 + ff / FU), 7)

        def pwl(x, knots=knots, L=p.L, ff=ff, ref=ref):
            vals = np.concatenate([[0], np.cumsum(np.abs(x[1:]) * np.diff(knots))])
            return value(L, ff, x[0] * ref, lambda w: np.interp(w, knots, vals))

        mid = (knots[:-1] + knots[1:]) / 2
        x0 = np.r_[0.5, 2 * g0 * mid]
        res = minimize(pwl, x0, method="Nelder-Mead", options={"maxfev": 300, "xatol": 1e-3})
        rows.append([ff, p.L, p.value, p.bound, none, min(quad.values()), min(res.fun, pwl(x0)),
                     round(time.perf_counter() - t, 1)])  # fmt: skip
        print(",".join(str(x) for x in rows[-1]), flush=True)
    write_table(a.out, COLUMNS, rows)
    print(f"{len(rows)} points -> {a.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
