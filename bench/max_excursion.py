"""The largest excursion found over half-wave-symmetric forces, at the paper's constants.

Usage: ``.venv/bin/python bench/max_excursion.py``

Maximises ``E`` (the periodic orbit's excursion, exact-event simulator) over forces with
``f(t + T/2) = -f(t)`` and ``n = 2, 3, 4`` levels per half period (levels in
``[-f_u, f_u]``, durations free), by Nelder-Mead from 4 seeded starts each, the first the
square wave ``f = +-f_u``. Prints each run's ``E`` and the best, beside the square wave's and
the proved limit (``bounds.excursion_limit``). Chapter 10 quotes the result: every run ends
at the square wave (62.43409), a local maximum of the family, 3.2 % below the limit 64.528.
About a minute.
"""

from __future__ import annotations

import sys
import time

import numpy as np
from scipy.optimize import minimize

from wormsym.optimize import Problem
from wormsym.optimize.bounds import excursion_limit
from wormsym.optimize.core import orbit_excursion, square_wave_excursion
from wormsym.paper.reproduce import PAPER
from wormsym.simulate import PiecewiseConstant


def excursion(levels, weights, prob: Problem) -> float:
    """``E`` of the half-wave-symmetric force (0 where it has no periodic orbit)."""
    T = prob.T
    w = np.abs(weights) + 1e-6
    d = w / w.sum() * T / 2
    breaks = [0.0, *np.cumsum(d), *(T / 2 + np.cumsum(d))]
    breaks[-1] = T
    force = PiecewiseConstant(tuple(breaks), (*levels, *(-v for v in levels)), periodic=True)
    return orbit_excursion(prob, force) or 0.0


def main() -> int:
    prob = Problem("speed", "at-most", PAPER)
    T, fb, ff, fu = PAPER.T, PAPER.f_bw, PAPER.f_fw, PAPER.f_u
    rng = np.random.default_rng(0)
    square = square_wave_excursion(prob)
    best, t0 = 0.0, time.perf_counter()
    for n in (2, 3, 4):
        for start in range(4):
            x0 = np.concatenate([fu * (1 - 0.3 * rng.random(n)), rng.uniform(0.2, 1, n)])
            if start == 0:
                x0[:n] = fu

            def loss(x, n=n):
                return -excursion(np.clip(x[:n], -fu, fu), x[n:], prob)

            r = minimize(loss, x0, method="Nelder-Mead",
                         options={"maxiter": 400, "xatol": 1e-6, "fatol": 1e-9})  # fmt: skip
            best = max(best, -r.fun)
            print(f"n = {n}, start {start}: E = {-r.fun:.10g} ({time.perf_counter() - t0:.0f} s)")
    limit = excursion_limit(T, fb, ff, fu)
    print(f"best {best:.10g}; square wave {square:.10g}; proved limit {limit:.10g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
