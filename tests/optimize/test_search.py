"""wormsym.optimize.search: the lean period map against the exact simulator."""

from __future__ import annotations

import numpy as np

from wormsym.simulate import PiecewiseConstant, simulate
from wormsym.simulate.result import summary


def test_lean_period_map_equals_the_exact_simulator():
    from wormsym.optimize.search import lean_period

    rng = np.random.default_rng(3)
    for k in range(100):
        n = int(rng.integers(1, 8))
        d, v, w = rng.uniform(0.1, 2, n), rng.uniform(-5, 5, n), rng.uniform(-3, 8, 2)
        if k % 3 == 0:
            v[rng.integers(n)] = 1.0  # exactly at the static threshold f_bw
        br = np.concatenate([[0.0], np.cumsum(d)])
        r = simulate(
            (0.1, 1.0), PiecewiseConstant(tuple(br), tuple(v)), (0, 0, *w), t_span=(0, br[-1])
        )
        s = summary(r)
        ref = (*r.final_state[2:], *r.final_state[:2], s["d_min"], s["d_max"], r.actuator_work)
        got = lean_period(0.1, 1.0, list(d), list(v), *w)
        for a, b in zip(got, ref, strict=True):
            assert abs(a - b) <= 1e-12 * max(1.0, abs(b))
