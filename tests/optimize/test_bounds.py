"""wormsym.optimize.bounds: the certified bounds against random periodic forces."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from wormsym.optimize import bounds
from wormsym.simulate import PiecewiseConstant, periodic_orbit
from wormsym.simulate.result import summary


# -- the bounds against random admissible periodic forces -----------------------------------
def random_force_verdict(T, ff, fb, fu, values, fracs):
    """A random symmetric force ``f(t + T/2) = -f(t)`` (so ``d`` returns), its periodic
    orbit, and its value against the bounds at its *own* excursion. None if no orbit."""
    d = np.array(fracs) / np.sum(fracs) * T / 2
    br = np.concatenate([[0.0], np.cumsum(d), T / 2 + np.cumsum(d)])
    vals = tuple(values) + tuple(-v for v in values)
    force = PiecewiseConstant(tuple(br), vals, periodic=True)
    try:
        orb = periodic_orbit((ff, fb), force, tol=1e-12)
    except RuntimeError:
        return None
    s = summary(orb.result, T)
    if abs(orb.d_drift) > 1e-9 * max(1.0, s["E"]):
        return None
    E = s["E"]
    assert E <= bounds.max_excursion(T, fb, ff, fu) * (1 + 1e-9)
    if E > 0:
        assert s["V"] <= bounds.speed_bound(E, fb, ff, fu) * (1 + 1e-9)
        assert s["V"] <= bounds.speed_bound_period(T, fb, ff, fu) * (1 + 1e-9)
    if s["X"] > 1e-9:
        assert s["W"] / (T * s["X"]) >= bounds.energy_floor(T, ff) * (1 - 1e-9)
    return s


@given(
    data=st.data(),
    n=st.integers(1, 6),
)
@settings(max_examples=300)
def test_bounds_hold_for_random_periodic_forces(data, n):
    """300 random forces in the suite; ``bench/bench_optimize.py`` runs 1000."""
    fu = 5.0
    values = data.draw(st.lists(st.floats(-fu, fu), min_size=n, max_size=n))
    fracs = data.draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n))
    random_force_verdict(10.0, 0.1, 1.0, fu, values, fracs)


def test_random_forces_are_mostly_admissible():
    """The random-force test is not vacuous: most symmetric forces have a d-periodic orbit."""
    rng = np.random.default_rng(11)
    n_ok = 0
    for _ in range(40):
        n = int(rng.integers(1, 7))
        s = random_force_verdict(
            10.0, 0.1, 1.0, 5.0, rng.uniform(-5, 5, n), rng.uniform(0.05, 1, n)
        )
        n_ok += s is not None
    assert n_ok >= 30
