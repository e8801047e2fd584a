"""wormsym.optimize.bounds: the proved bounds against random periodic forces.

Admissible forces judged at their own excursion: half-wave symmetric forces (``d``
returns by symmetry) and forces of 2-5 such strokes per period (several d-swings per
period). Random forces without any symmetry almost never have a periodic orbit with
``d`` periodic (a scan of a free level found none in 12 tries); the non-symmetric gaits
checked against the bounds are the local search's (every ``optimize`` answer is).
"""

from __future__ import annotations

from fractions import Fraction as Fr

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wormsym.optimize import bounds
from wormsym.simulate import PiecewiseConstant, periodic_orbit
from wormsym.simulate.result import summary


# -- the bounds against random admissible periodic forces -----------------------------------
def check_impulse_identity(result, T, ff, V):
    """``int rho = f_fw T`` and ``int u rho / (f_fw T) = V`` on one periodic orbit."""
    ps = [p for p in result.pieces if p.t1 > p.t0]
    t0 = [p.t0 for p in ps]
    t1 = [p.t1 for p in ps]
    u0 = [(p.y0[2] + p.y0[3]) / 2 for p in ps]
    u1 = [(p.y1[2] + p.y1[3]) / 2 for p in ps]
    total, weighted = bounds.impulse_mean(t0, t1, u0, u1, ff)
    scale = max(1.0, abs(V), max(abs(np.array(u0))))
    assert total == pytest.approx(ff * T, rel=1e-9, abs=1e-9 * scale)
    assert weighted == pytest.approx(V, rel=1e-8, abs=1e-8 * scale)


def random_force_verdict(T, ff, fb, fu, values, fracs, strokes=1, lengths=None):
    """A random force of period ``T``, its periodic orbit, and its value against the bounds
    at its *own* excursion. None if no orbit.

    The force repeats ``strokes`` times a stroke of length ``T/strokes`` that is half-wave
    symmetric (``f(t + T/(2 strokes)) = -f(t)``, so ``d`` returns); with ``strokes > 1`` it
    has several d-swings per period and is judged against the bounds of period ``T``.
    ``lengths`` (one weight per stroke) makes the strokes unequal: stroke ``k`` lasts
    ``T lengths[k] / sum(lengths)`` (each still half-wave symmetric, so ``d`` returns after
    each), hence lobes of unequal size in one period.
    """
    w = np.ones(strokes) if lengths is None else np.asarray(lengths, dtype=float)
    Tk = w / w.sum() * T
    fr = np.array(fracs) / np.sum(fracs)
    br_list, start = [0.0], 0.0
    for k in range(strokes):
        d = fr * Tk[k] / 2
        half = np.concatenate([np.cumsum(d), Tk[k] / 2 + np.cumsum(d)])
        br_list.extend(start + half)
        start += Tk[k]
    br = np.array(br_list)
    br[-1] = T
    vals = (tuple(values) + tuple(-v for v in values)) * strokes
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
        assert s["V"] <= bounds.speed_bound_swings(T, E, fb, ff, fu) * (1 + 1e-9)
        # the combined bound (the one Problem.bound and every verdict use)
        assert s["V"] <= bounds.speed_bound_all(T, E, fb, ff, fu) * (1 + 1e-9)
    check_impulse_identity(orb.result, T, ff, s["V"])
    if s["X"] > 1e-9:
        assert s["W"] / (T * s["X"]) >= bounds.energy_floor(T, ff) * (1 - 1e-9)
    smp = orb.result.sample(np.linspace(0, T, 401))
    w = max(np.abs(smp["x1dot"]).max(), np.abs(smp["x2dot"]).max())
    assert w <= bounds.velocity_bound(T, max(E, 1e-300), fb, ff, fu) * (1 + 1e-9)
    return s


@pytest.mark.slow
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


@given(
    data=st.data(),
    n=st.integers(1, 5),
    strokes=st.integers(2, 5),
)
@settings(max_examples=80)
def test_bounds_hold_for_random_multi_stroke_forces(data, n, strokes):
    """2-5 strokes per period (several d-swings): no such force beats a bound of period T."""
    fu = 5.0
    values = data.draw(st.lists(st.floats(-fu, fu), min_size=n, max_size=n))
    fracs = data.draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n))
    random_force_verdict(10.0, 0.1, 1.0, fu, values, fracs, strokes)


def _near_band(fu, fb, ff):
    """Force levels at and near the edges of the sticking band and the actuator bound."""
    edges = [fu, fb, ff, (fb + ff) / 2]
    return st.one_of(
        st.floats(-fu, fu),
        st.sampled_from([sg * e for e in edges for sg in (1, -1)]),
        st.builds(
            lambda e, sg, eps: max(-fu, min(fu, sg * e + eps)),
            st.sampled_from(edges), st.sampled_from([1, -1]), st.floats(-0.02, 0.02),
        ),
    )  # fmt: skip


@given(
    data=st.data(),
    n=st.integers(1, 4),
    strokes=st.integers(1, 4),
)
@settings(max_examples=60)
def test_bounds_hold_for_forces_near_the_band(data, n, strokes):
    """Force levels at and near the sticking band's edges, 1-4 strokes per period: no such
    force beats a bound, the combined one included. (Strokes of unequal length rarely keep
    ``d`` periodic: of 30 seeded tries none did; the unequal lobes are checked by the lobe
    gaits, tests/optimize/test_lobes.py.)"""
    fu, fb, ff = 5.0, 1.0, 0.1
    values = data.draw(st.lists(_near_band(fu, fb, ff), min_size=n, max_size=n))
    fracs = data.draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n))
    random_force_verdict(10.0, ff, fb, fu, values, fracs, strokes)


@pytest.mark.parametrize(("ff", "gap"), [(Fr(1, 20), 0.003), (Fr(1, 10), 0.0097)])
def test_relay_gait_nearly_meets_the_combined_bound(ff, gap):
    """The relay gait at full pump (c = f_bw, F = f_u), simulated exactly in rationals:
    its V is below ``Problem.bound()`` at its own excursion and within ``gap`` of it
    (at f_fw/f_bw = 1/20 the period bound is within 0.24 %: a bound 0.5 % too tight fails
    here, at 1/10 within 0.96 %)."""
    from wormsym.model.params import Constants
    from wormsym.optimize.problem import Problem
    from wormsym.simulate import Block, simulate_chain

    T, fb, F = Fr(10), Fr(1), Fr(5)
    c = fb
    S = T / 2 * (F + ff) * (c - ff) / (c + ff)  # relay.py's closure, checked below
    q = S / (F + ff)
    p = T / 2 - q
    s0 = (F - ff) * q
    assert s0 + (c - ff) * p == S
    br = (0, p, p + q, 2 * p + q, T)
    force = PiecewiseConstant(br, (c, -F, -c, F), periodic=True)
    r = simulate_chain([Block(1, ff, fb)] * 2, [force], [0, 0], [0, s0], (0, T))
    (x0, v0), (x1, v1) = r.initial_state, r.final_state
    assert list(v1) == list(v0) and x1[1] - x1[0] == x0[1] - x0[0]  # exactly periodic
    ext = r.excursion_extrema(0)
    E = float(ext["d_max"] - ext["d_min"])
    V = float(r.com_distance / T)
    prob = Problem("speed", "equal", Constants(10.0, 1.0, float(ff), 5.0, E))
    assert V <= prob.bound()
    assert V >= (1 - gap) * prob.bound()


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


def test_multi_stroke_forces_are_mostly_admissible():
    """Not vacuous either: most multi-stroke forces have a d-periodic orbit."""
    rng = np.random.default_rng(12)
    n_ok = 0
    for k in range(30):
        n = int(rng.integers(1, 6))
        s = random_force_verdict(
            10.0, 0.1, 1.0, 5.0, rng.uniform(-5, 5, n), rng.uniform(0.05, 1, n), 2 + k % 4
        )
        n_ok += s is not None
    assert n_ok >= 20


# -- the bound with whole swings ---------------------------------------------------------
@pytest.mark.parametrize("L", [0.5, 2.5, 10.0, 17.5, 30.0, 60.0])
def test_swings_bound_is_between_its_sums_and_below_the_layer_cake(L):
    """An upper Riemann sum: above a finer sum, both within the stated slack, never above
    V_B (its real-n relaxation), and strictly below it where few swings fit."""
    T, fb, ff, fu = 10.0, 1.0, 0.1, 5.0
    coarse = bounds.speed_bound_swings(T, L, fb, ff, fu, n_grid=1 << 12)
    fine = bounds.speed_bound_swings(T, L, fb, ff, fu, n_grid=1 << 17)
    slack = bounds.v_max(L, fb, ff, fu) / (1 << 12)
    assert fine <= coarse <= fine + slack
    assert coarse <= bounds.speed_bound(L, fb, ff, fu)
    if 17.5 <= L <= 30:  # one or two swings per period: the integer count binds
        assert fine < 0.99 * bounds.speed_bound(L, fb, ff, fu)


def test_swings_bound_by_direct_quadrature():
    """Independent of the Riemann sum: the integrand written directly (a loop over every
    integer n) and integrated by the trapezoid rule on a fine grid."""
    T, fb, ff, fu, L = 10.0, 1.0, 0.1, 5.0, 20.0
    alpha = (ff + fb) / 2
    k = 1 / (1 / fu + 1 / (fu + alpha))
    theta = ff / alpha
    h = np.linspace(1e-9, np.sqrt(k * L), 200001)
    X = (L - h**2 / k) / (2 * h)
    M = np.max([np.minimum(n * X, T - n * h / k) for n in range(0, 40)], axis=0)
    y = np.minimum(T, np.maximum(M, 0) / theta)
    direct = float(np.sum((y[1:] + y[:-1]) / 2 * np.diff(h)) / T)
    assert bounds.speed_bound_swings(T, L, fb, ff, fu) == pytest.approx(direct, rel=2e-4)


@given(
    L=st.floats(0.1, 65.0),
    dL=st.floats(0.0, 10.0),
)
@settings(max_examples=60, deadline=None)
def test_swings_bound_increases_with_L(L, dL):
    """Monotone in L, so it also bounds the variant E <= L."""
    a = bounds.speed_bound_swings(10.0, L, 1.0, 0.1, 5.0)
    b = bounds.speed_bound_swings(10.0, L + dL, 1.0, 0.1, 5.0)
    assert b >= a * (1 - 1e-4)
