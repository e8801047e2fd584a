"""wormsym.optimize.relay: the relay gait in the simulator."""

from __future__ import annotations

import math

import numpy as np

from wormsym.optimize.relay import relay as relay_gait
from wormsym.simulate import PiecewiseConstant, simulate
from wormsym.simulate.result import summary


def test_relay_gait_is_exactly_the_closed_form_in_the_simulator():
    T, fb, ff = 10.0, 1.0, 0.1
    for c, F in ((0.3, 2.0), (1.0, 5.0), (0.6, 4.0)):
        g = relay_gait(T, fb, ff, F, c)
        br = np.concatenate([[0.0], np.cumsum([s[0] for s in g.segments])])
        f = PiecewiseConstant(tuple(br), tuple(s[1] for s in g.segments), periodic=True)
        r = simulate((ff, fb), f, (0, 0, *g.state0), periods=1)
        s = summary(r, T)
        assert math.isclose(s["E"], g.E, rel_tol=1e-12)
        assert math.isclose(s["X"], g.X, rel_tol=1e-12)
        assert math.isclose(s["W"] / (T * s["X"]), ff / T, rel_tol=1e-12)
        assert all(reg >= 0 for p in r.pieces for reg in p.regime)  # never backward
