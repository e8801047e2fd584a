"""wormsym.optimize.bounds: the proved bounds against random periodic forces.

Admissible forces judged at their own excursion: half-wave symmetric forces (``d``
returns by symmetry) and forces of 2-5 such strokes per period (several d-swings per
period). Random forces without any symmetry almost never have a periodic orbit with
``d`` periodic (a scan of a free level found none in 12 tries); the non-symmetric gaits
checked against the bounds are the local search's (every ``optimize`` answer is).
"""

from __future__ import annotations

import math
from fractions import Fraction as Fr

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

from wormsym.optimize import bounds, lobe_bound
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


def check_turn_area(result, T, E, fb, ff, fu, s):
    """The steps of ``energy_bound_turns`` on one orbit: ``sum b_i >= E - X + int_F
    min(x_1', x_2')`` (``F``: both blocks slide forward), and that integral is at least
    ``k (V - c)_+^2``, ``k = (f_u + f_fw)/(f_u (f_u - f_fw))``, ``c = beta f_fw T/(2 alpha)``,
    twice that above the one-window speed."""
    area = back = 0.0
    for p in result.pieces:
        dt = p.t1 - p.t0
        if not dt > 0:
            continue
        w = np.array([[p.y0[2], p.y0[3]], [p.y1[2], p.y1[3]]])  # x1', x2' at the ends
        for i in range(2):  # backward travel of block i (linear velocity on the piece)
            a0, a1 = w[0, i], w[1, i]
            if a0 < 0 or a1 < 0:
                if a0 <= 0 and a1 <= 0:
                    back += -(a0 + a1) / 2 * dt
                else:  # one sign change: the negative triangle
                    neg, pos = (a0, a1) if a0 < 0 else (a1, a0)
                    back += neg * neg / (2 * (pos - neg)) * dt
        m0, m1 = w[0].min(), w[1].min()  # min(x1', x2') is linear unless they cross
        if w[0, 0] - w[0, 1] != 0 and (w[0, 0] - w[0, 1]) * (w[1, 0] - w[1, 1]) < 0:
            sub = 40  # they cross inside the piece: integrate finely
            t = np.linspace(0, 1, sub + 1)
            mins = np.minimum(w[0, 0] + (w[1, 0] - w[0, 0]) * t, w[0, 1] + (w[1, 1] - w[0, 1]) * t)
            pos = np.maximum(mins, 0.0)
            area += float(np.sum(pos[:-1] + pos[1:]) / 2) * dt / sub
        elif m0 >= 0 and m1 >= 0:
            area += (m0 + m1) / 2 * dt
        elif m0 > 0 or m1 > 0:
            pos, neg = max(m0, m1), min(m0, m1)
            area += pos * pos / (2 * (pos - neg)) * dt
    scale = 1e-8 * max(1.0, E, s["X"])
    assert back >= E - s["X"] + area - scale * 10
    alpha, beta = (ff + fb) / 2, (fb - ff) / 2
    if fu > ff:
        c0 = beta / (2 * alpha) * ff * T
        turns = max(s["V"] - c0, 0.0) ** 2
        if s["V"] > bounds._one_window(T, alpha, beta, ff, fu):  # two runs take impulse
            turns *= 2
        assert area >= (fu + ff) / (fu * (fu - ff)) * turns - scale * 10


#: the excursions at which the verdicts' bound (``E <= L``) is checked: the paper's grid
VERDICT_L_STEP = 2.5


def stroke_orbit(T, ff, fb, values, fracs, strokes=1, lengths=None):
    """``(orbit, summary)`` of the force of :func:`random_force_verdict` (``strokes``
    half-wave symmetric strokes, of lengths in the ratio ``lengths``), or None where it has
    no periodic orbit with ``d`` periodic."""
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
    return orb, s


def random_force_verdict(
    T, ff, fb, fu, values, fracs, strokes=1, lengths=None, verdict=True, verdict_at_E=False,
    verdict_step=VERDICT_L_STEP,
):  # fmt: skip
    """A random force of period ``T``, its periodic orbit, and its value against the bounds
    at its *own* excursion. None if no orbit.

    The force repeats ``strokes`` times a stroke of length ``T/strokes`` that is half-wave
    symmetric (``f(t + T/(2 strokes)) = -f(t)``, so ``d`` returns); with ``strokes > 1`` it
    has several d-swings per period and is judged against the bounds of period ``T``.
    ``lengths`` (one weight per stroke) makes the strokes unequal: stroke ``k`` lasts
    ``T lengths[k] / sum(lengths)`` (each still half-wave symmetric, so ``d`` returns after
    each), hence lobes of unequal size in one period.

    The verdicts' bound (``lobe_bound.speed_bound_problem``, what ``Problem.bound`` returns,
    the per-lobe bound included) is checked for ``E <= L`` at the next ``L`` above ``E`` of
    a grid of step ``verdict_step`` (its proof bounds every gait with ``E <= L``; the grid
    keeps the number of per-lobe bounds computed small), and with ``verdict_at_E`` also for
    ``E = L`` at the force's own ``E``; ``verdict=False`` leaves it out (the tests near
    isotropy, where each ratio would compute its own and the per-lobe bound is far above the
    others; it is checked away from the paper's friction by
    ``test_the_verdicts_bound_holds_away_from_the_paper_friction``).
    """
    got = stroke_orbit(T, ff, fb, values, fracs, strokes, lengths)
    if got is None:
        return None
    orb, s = got
    E = s["E"]
    assert E <= bounds.max_excursion(T, fb, ff, fu) * (1 + 1e-9)
    assert E <= bounds.excursion_limit(T, fb, ff, fu) * (1 + 1e-9)  # cached per constants
    if E > 0:
        assert s["V"] <= bounds.speed_bound(E, fb, ff, fu) * (1 + 1e-9)
        assert s["V"] <= bounds.speed_bound_period(T, fb, ff, fu) * (1 + 1e-9)
        assert s["V"] <= bounds.speed_bound_swings(T, E, fb, ff, fu) * (1 + 1e-9)
        assert s["V"] <= bounds.speed_bound_slow_u(T, E, fb, ff, fu) * (1 + 1e-9)
        # the least of the level-set bounds
        assert s["V"] <= bounds.speed_bound_all(T, E, fb, ff, fu) * (1 + 1e-9)
        assert s["V"] <= bounds.speed_bound_anisotropy(T, fb, ff, fu) * (1 + 1e-9) + 1e-12
        assert s["V"] <= bounds.speed_bound_turns(T, E, fb, ff, fu) * (1 + 1e-9) + 1e-12
        assert s["V"] <= bounds.speed_bound_windows(T, fb, ff, fu) * (1 + 1e-9) + 1e-12
        # the closed-form bounds of the speed problem, E = L at its own E, E <= L above it
        assert s["V"] <= bounds.speed_bound_closed(T, E, fb, ff, fu) * (1 + 1e-9) + 1e-12
        L_above = E * 1.37 + 0.5
        got = bounds.speed_bound_closed(T, L_above, fb, ff, fu, "at-most")
        assert s["V"] <= got * (1 + 1e-9) + 1e-12
        # the verdicts' bound (Problem.bound), the per-lobe bound included
        if verdict:
            L_grid = verdict_step * math.ceil(E / verdict_step * (1 + 1e-12))
            got = lobe_bound.speed_bound_problem(T, L_grid, fb, ff, fu, "at-most")
            assert s["V"] <= got * (1 + 1e-9) + 1e-12
        if verdict_at_E:
            got = lobe_bound.speed_bound_problem(T, E, fb, ff, fu)
            assert s["V"] <= got * (1 + 1e-9) + 1e-12
    check_impulse_identity(orb.result, T, ff, s["V"])
    if s["X"] > 1e-9:
        assert s["W"] / (T * s["X"]) >= bounds.energy_floor(T, ff) * (1 - 1e-9)
        v_max = bounds.speed_bound_closed(T, E, fb, ff, fu)
        assert s["W"] / (T * s["X"]) >= bounds.energy_bound_speed(T, E, fb, ff, v_max) * (1 - 1e-9)
        if fu > ff:
            got = bounds.energy_bound_turns(T, E, fb, ff, fu, v_max)
            assert s["W"] / (T * s["X"]) >= got * (1 - 1e-9)
        check_turn_area(orb.result, T, E, fb, ff, fu, s)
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


@given(
    data=st.data(),
    n=st.integers(1, 4),
    strokes=st.integers(1, 4),
)
@settings(max_examples=12, deadline=None)
def test_no_random_force_beats_the_verdicts_bound_at_its_own_excursion(data, n, strokes):
    """``E = L`` at the force's own excursion: the verdicts' bound (``Problem.bound``, the
    per-lobe bound included) computed at each force's ``E``, not on the paper's grid (a
    per-lobe bound a force, so 12 forces: levels anywhere and near the bands, 1-4 strokes)."""
    fu, fb, ff = 5.0, 1.0, 0.1
    values = data.draw(st.lists(_near_band(fu, fb, ff), min_size=n, max_size=n))
    fracs = data.draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n))
    s = random_force_verdict(10.0, ff, fb, fu, values, fracs, strokes, verdict_at_E=True)
    assume(s is not None and s["E"] > 0)  # a gait that moves d: the check above ran


@pytest.mark.parametrize(("ratio", "fu"), [(0.3, 5.0), (0.7, 2.0), (0.5, 1.05)])
@given(data=st.data(), n=st.integers(1, 4), strokes=st.integers(1, 3))
@settings(max_examples=10, deadline=None)
def test_the_verdicts_bound_holds_away_from_the_paper_friction(ratio, fu, data, n, strokes):
    """f_fw/f_bw = 0.3, 0.7, 0.5 with f_u/f_bw = 5, 2, 1.05: no random periodic force beats
    the verdicts' bound (the per-lobe bound included, which decides the gap map at 0.3),
    checked on a grid of step 5 in ``L`` above each force's excursion."""
    fb = 1.0
    ff = ratio * fb
    values = data.draw(st.lists(_near_band(fu, fb, ff), min_size=n, max_size=n))
    fracs = data.draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n))
    s = random_force_verdict(10.0, ff, fb, fu, values, fracs, strokes, verdict_step=5.0)
    assume(s is not None and s["E"] > 0)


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


# -- the N-block speed bound -------------------------------------------------------------
@given(
    T=st.floats(0.5, 50.0),
    ff=st.floats(0.01, 2.0),
    extra=st.floats(0.0, 3.0),
    fu=st.floats(0.05, 10.0),
)
@settings(max_examples=80, deadline=None)
def test_chain_bound_is_the_period_bound_for_two_unit_blocks(T, ff, extra, fu):
    """N = 2, unit masses, one friction: the N-block bound is the two-block V_T."""
    fb = ff + extra
    got = bounds.speed_bound_chain(T, [1.0, 1.0], [ff, ff], [fb, fb], [fu])
    if fu <= ff:  # a block sliding forward cannot speed up: nothing moves forward
        assert got == 0.0
    else:
        assert got == pytest.approx(bounds.speed_bound_period(T, fb, ff, fu), rel=1e-12)


def _chain_root_by_bisection(T, m, ff, fb, fu):
    """``X*/T`` found independently: the defining inequality written out in mpmath at 50
    digits and bisected on ``X`` (not the function's piecewise-linear scan)."""
    import mpmath

    mp = mpmath.mp.clone()
    mp.dps = 50
    n = len(m)
    g = [(fu[i - 1] if i else 0) + (fu[i] if i < n - 1 else 0) for i in range(n)]
    kap = [
        mp.mpf(g[i] ** 2 - ff[i] ** 2) / (2 * g[i] * m[i]) if g[i] > ff[i] else 0 for i in range(n)
    ]
    need = T * mp.fsum(ff)

    def lhs(X):
        tot = mp.mpf(0)
        for i in range(n):
            if kap[i] > 0:
                tot += (ff[i] + fb[i]) * max(0, T - mp.sqrt(2 * X / kap[i]))
        return tot

    lo, hi = mp.mpf(0), mp.mpf(10) ** 6
    for _ in range(200):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if lhs(mid) >= need else (lo, mid)
    return float(lo / T)


@given(data=st.data(), n=st.integers(2, 5))
@settings(max_examples=60, deadline=None)
def test_chain_bound_equals_its_root_found_by_bisection(data, n):
    """Random masses, frictions (some blocks frictionless) and force bounds."""
    T = data.draw(st.floats(1.0, 20.0))
    m = data.draw(st.lists(st.floats(0.2, 5.0), min_size=n, max_size=n))
    ff = data.draw(st.lists(st.one_of(st.just(0.0), st.floats(0.02, 1.0)), min_size=n, max_size=n))
    extra = data.draw(st.lists(st.floats(0.0, 2.0), min_size=n, max_size=n))
    fb = [0.0 if f == 0 else f + e for f, e in zip(ff, extra, strict=True)]
    fu = data.draw(st.lists(st.floats(0.05, 6.0), min_size=n - 1, max_size=n - 1))
    got = bounds.speed_bound_chain(T, m, ff, fb, fu)
    if sum(ff) == 0:
        assert got == float("inf")
        return
    want = _chain_root_by_bisection(T, m, ff, fb, fu)
    assert got == pytest.approx(want, rel=1e-9, abs=1e-12)


def test_the_relay_gait_meets_the_chain_bound_when_f_u_is_f_bw():
    """Tightness: with ``f_u = f_bw`` the relay gait at full pump and relay force
    (``c = F = f_bw``), simulated exactly, moves at the N-block bound (two blocks; unit
    masses). A bound 1 % too tight fails here."""
    from wormsym.simulate import Block, simulate_chain

    T, fb, ff = Fr(10), Fr(1), Fr(1, 10)
    c = F = fb
    S = T / 2 * (F + ff) * (c - ff) / (c + ff)
    q = S / (F + ff)
    p = T / 2 - q
    s0 = (F - ff) * q
    force = PiecewiseConstant((0, p, p + q, 2 * p + q, T), (c, -F, -c, F), periodic=True)
    r = simulate_chain([Block(1, ff, fb)] * 2, [force], [0, 0], [0, s0], (0, T))
    (x0, v0), (x1, v1) = r.initial_state, r.final_state
    assert list(v1) == list(v0) and x1[1] - x1[0] == x0[1] - x0[0]  # exactly periodic
    V = float(r.com_distance / T)
    bound = bounds.speed_bound_chain(10.0, [1.0, 1.0], [0.1, 0.1], [1.0, 1.0], [1.0])
    assert V == pytest.approx(bound, rel=1e-12)


def chain_velocity_orbit(m, ff, fb, fu, halves):
    """A crawler of masses ``m`` and friction ``ff``, ``fb`` under zero-mean forces: actuator
    ``k`` applies ``halves[k] = (cuts, values)`` over the first half period and the negated
    values over the second. Run from rest for 60 periods in doubles; None unless the
    velocities of the last period return (to 1e-9). Returns ``(min_i X_i / T, bound)``, ``X_i``
    block ``i``'s distance over the last period: the bound's proof needs only the velocities
    to return (``d`` may drift)."""
    from wormsym.simulate import Block, simulate_chain

    T, n = 10.0, len(m)
    forces = []
    for cuts, vals in halves:
        br = [0.0, *cuts, T / 2, *(T / 2 + c for c in cuts), T]
        if any(b <= a for a, b in zip(br, br[1:], strict=False)):
            return None
        forces.append(PiecewiseConstant(tuple(br), (*vals, *(-v for v in vals)), periodic=True))
    P = 60
    r = simulate_chain(
        [Block(*b) for b in zip(m, ff, fb, strict=True)], forces, list(range(n)), [0.0] * n,
        (0.0, P * T), exact=False,
    )  # fmt: skip
    xa, va = r.state_at((P - 1) * T)
    xb, vb = r.state_at(P * T)
    if max(abs(a - b) for a, b in zip(va, vb, strict=True)) > 1e-9 * max(1.0, *map(abs, vb)):
        return None
    X = min(b - a for a, b in zip(xa, xb, strict=True))
    return X / T, bounds.speed_bound_chain(T, m, ff, fb, fu)


@given(data=st.data(), n=st.sampled_from([3, 4]))
@settings(max_examples=120, deadline=None)
def test_chain_bound_holds_for_random_forces_on_three_and_four_blocks(data, n):
    """Random masses, frictions, force bounds and forces (levels at and near the sticking
    bands and the bounds, 1-5 per half period): no motion beats the N-block bound."""
    draw = data.draw
    m = draw(st.lists(st.floats(0.3, 3.0), min_size=n, max_size=n))
    ff = draw(st.lists(st.floats(0.03, 0.6), min_size=n, max_size=n))
    extra = draw(st.lists(st.floats(0.02, 1.5), min_size=n, max_size=n))
    fb = [f + e for f, e in zip(ff, extra, strict=True)]
    fu = draw(st.lists(st.floats(0.3, 5.0), min_size=n - 1, max_size=n - 1))
    halves = []
    for k in range(n - 1):
        j = draw(st.integers(1, 5))
        cuts = sorted(draw(st.lists(st.floats(0.01, 4.99), min_size=j - 1, max_size=j - 1)))
        vals = draw(st.lists(_near_band(fu[k], fb[k], ff[k]), min_size=j, max_size=j))
        # admissible: |f_k| <= f_u,k (the band's edges may lie beyond the bound)
        halves.append((cuts, [max(-fu[k], min(fu[k], v)) for v in vals]))
    got = chain_velocity_orbit(m, ff, fb, fu, halves)
    if got is not None:
        V, bound = got
        assert V <= bound * (1 + 1e-9) + 1e-12


def test_random_chain_forces_mostly_return_and_some_come_near_the_bound():
    """Not vacuous: most random chain forces reach returning velocities, and some reach a
    fair fraction of the bound (seeded; measured: 40 of 40 return, the best at 0.39)."""
    rng = np.random.default_rng(1)
    ok = []
    for _ in range(40):
        n = int(rng.integers(3, 5))
        m = rng.uniform(0.5, 2, n)
        ff = rng.uniform(0.05, 0.5, n)
        fb = ff + rng.uniform(0.05, 1.5, n)
        fu = rng.uniform(0.5, 5, n - 1)
        halves = []
        for k in range(n - 1):
            j = int(rng.integers(2, 6))
            halves.append((sorted(rng.uniform(0, 5, j - 1)), list(rng.uniform(-fu[k], fu[k], j))))
        got = chain_velocity_orbit(list(m), list(ff), list(fb), list(fu), halves)
        if got is not None:
            ok.append(got[0] / got[1])
    assert len(ok) >= 30
    assert max(ok) > 0.2


# -- the bounds that carry the anisotropy ------------------------------------------------
@pytest.mark.parametrize("ratio", [0.9, 0.99, 0.999])
@given(data=st.data(), n=st.integers(1, 5), strokes=st.integers(1, 3))
@settings(max_examples=40, deadline=None)
def test_anisotropy_bounds_hold_for_random_forces_near_isotropy(ratio, data, n, strokes):
    """f_fw/f_bw = 0.9, 0.99, 0.999: no random periodic force beats the anisotropy speed
    bound or the energy bound built on it (``random_force_verdict`` checks both, with every
    other bound), levels at and near the bands included."""
    fu, fb = 5.0, 1.0
    ff = ratio * fb
    values = data.draw(st.lists(_near_band(fu, fb, ff), min_size=n, max_size=n))
    fracs = data.draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n))
    random_force_verdict(10.0, ff, fb, fu, values, fracs, strokes, verdict=False)


def test_anisotropy_bound_vanishes_linearly_and_the_energy_bound_grows_like_its_inverse():
    """``V_A / beta`` is the same at every ratio near 1 (linear in ``beta``), below the other
    bounds there; ``(P - f_fw/T)`` of the energy bound at ``E = L`` grows like ``1/beta``."""
    T, fb, fu, L = 10.0, 1.0, 5.0, 28.0
    rows = []
    for ratio in (0.9, 0.99, 0.999, 0.9999):
        ff = ratio * fb
        beta = (fb - ff) / 2
        va = bounds.speed_bound_anisotropy(T, fb, ff, fu)
        rest = min(
            bounds.speed_bound(L, fb, ff, fu),
            bounds.speed_bound_swings(T, L, fb, ff, fu),
            bounds.speed_bound_period(T, fb, ff, fu),
        )
        assert va < rest
        e = bounds.energy_bound_speed(T, L, fb, ff, bounds.speed_bound_all(T, L, fb, ff, fu))
        rows.append((va / beta, (e - ff / T) * beta))
    slopes = [r[0] for r in rows[1:]]  # -> T (1/2 + kappa/alpha) at alpha = f_bw
    assert max(slopes) / min(slopes) < 1.01
    # beta (P - f_fw/T) -> (1/T) L / (T^2 (1/2 + kappa)) at alpha = f_bw = 1: 1/beta growth
    k1 = 1 / (1 / fu + 1 / (fu + 1))
    limit = L / (T**3 * (0.5 + k1))
    inv = [r[1] for r in rows]
    assert inv == sorted(inv) and inv[-1] == pytest.approx(limit, rel=1e-3)


def test_anisotropy_bound_by_hand_at_one_point():
    """At T = 10, f_bw = 1, f_fw = 9/10, f_u = 5: alpha = 19/20, beta = 1/20,
    kappa = 1/(1/5 + 20/119) = 595/219 (by hand), so V_A = beta T (1/2 + kappa/alpha)."""
    want = Fr(1, 2) * (Fr(1, 2) + Fr(595, 219) / Fr(19, 20))
    got = bounds.speed_bound_anisotropy(10.0, 1.0, 0.9, 5.0)
    assert got == pytest.approx(float(want), rel=1e-14)


# -- the bound with a slow centre of mass ------------------------------------------------
def test_slow_u_bound_by_direct_quadrature():
    """Independent of the function's grid: h* found by bisection on the whole-swing
    measure (a loop over every integer n), the integrand written out and integrated by the
    trapezoid rule on a finer grid."""
    T, fb, ff, fu = 10.0, 1.0, 0.1, 5.0
    alpha, beta = (ff + fb) / 2, (fb - ff) / 2
    k = 1 / (1 / fu + 1 / (fu + alpha))
    theta = ff / alpha
    for L in (10.0, 20.0, 45.0):

        def M(h, L=L):
            X = (L - h**2 / k) / (2 * h)
            return max(0.0, max(min(n * X, T - n * h / k) for n in range(1, 60)))

        lo, hi = 1e-12, np.sqrt(k * L)
        for _ in range(100):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if M(mid) >= theta * T else (lo, mid)
        h = np.linspace(1e-9, np.sqrt(k * L), 100001)
        Mh = np.array([M(x) for x in h])
        y_s = np.minimum(T, Mh / theta)  # the whole-swing bound's integrand
        y = np.maximum(np.minimum(y_s, T - np.maximum(h - hi, 0) * (1 / beta + 1 / ff)), 0)
        direct = float(np.sum((y[1:] + y[:-1]) / 2 * np.diff(h)) / T)
        direct_s = float(np.sum((y_s[1:] + y_s[:-1]) / 2 * np.diff(h)) / T)
        got = bounds.speed_bound_slow_u(T, L, fb, ff, fu)
        assert got == pytest.approx(direct, rel=5e-4)
        assert got <= bounds.speed_bound_swings(T, L, fb, ff, fu)
        if L >= 20:  # where few lobes fit it bites: by 4 % at L = 20 and more beyond
            assert direct <= 0.96 * direct_s, (L, direct, direct_s)


def test_slow_u_bound_is_never_above_the_whole_swing_bound():
    """At the paper's constants, on a grid of L (where it bites, the quadrature test above
    shows it independently)."""
    T, fb, ff, fu = 10.0, 1.0, 0.1, 5.0
    for L in np.linspace(0.5, 65, 14):
        assert bounds.speed_bound_slow_u(T, L, fb, ff, fu) <= bounds.speed_bound_swings(
            T, L, fb, ff, fu
        ) * (1 + 1e-12)


@given(L=st.floats(0.1, 65.0), dL=st.floats(0.0, 10.0))
@settings(max_examples=40, deadline=None)
def test_slow_u_bound_increases_with_L(L, dL):
    """Monotone in L (h* and M grow with L), so it also bounds the variant E <= L."""
    a = bounds.speed_bound_slow_u(10.0, L, 1.0, 0.1, 5.0, n_grid=1 << 13)
    b = bounds.speed_bound_slow_u(10.0, L + dL, 1.0, 0.1, 5.0, n_grid=1 << 13)
    slack = bounds.v_max(L + dL, 1.0, 0.1, 5.0) / (1 << 13)
    assert b >= a - 2 * slack


# -- the turns bound ------------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("ratio", [0.3, 0.5, 0.7])
@given(data=st.data(), n=st.integers(1, 5), strokes=st.integers(1, 3))
@settings(max_examples=40, deadline=None)
def test_turns_bound_holds_for_random_forces_where_it_bites(ratio, data, n, strokes):
    """f_fw/f_bw = 0.3, 0.5, 0.7, where the turns bound is the least at large L: random
    periodic forces, full-strength bang-bang levels and weak ones (small excursions, the
    bound's second case) among them, checked by ``random_force_verdict``."""
    fu, fb = 5.0, 1.0
    ff = ratio * fb
    scale = data.draw(st.sampled_from([1.0, 0.3, 0.05]))
    values = data.draw(
        st.lists(st.one_of(_near_band(fu, fb, ff), st.sampled_from([fu, -fu])), min_size=n,
                 max_size=n)
    )  # fmt: skip
    fracs = data.draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n))
    random_force_verdict(
        10.0, ff, fb, fu, [v * scale for v in values], fracs, strokes, verdict=False
    )


def _turns_by_brute_force(T, E, fb, ff, fu, n=20000):
    """The bound's last steps done without its closed forms: step (d), ``phi(m)`` maximised
    over a grid of ``m`` on which ``l(m) <= b*``, and above ``E = f_u b*^2 / 8`` step (e), its
    expression maximised over a grid of ``c`` in ``[0, b*/2]``, each written out from the
    proof (mpmath, 30 digits); the least of the two. A grid's largest value is a lower
    estimate of each maximum."""
    import mpmath as mp

    mp.mp.dps = 30
    T, E, fb, ff, fu = (mp.mpf(x) for x in (T, E, fb, ff, fu))
    a, b = (ff + fb) / 2, (fb - ff) / 2
    bstar = b * T / a
    best = mp.mpf(0)
    for k in range(n + 1):
        m = bstar * fu * k / n  # l(m) >= 2 m / f_u, so m <= b* f_u / 2 holds every feasible m
        if m == 0:
            ell = mp.mpf(0)
        else:
            ell = min(4 * m / fu, E / (2 * m) + 2 * m / fu)
        if ell <= bstar:
            best = max(best, m + b * T / 2 - a * ell**2 / (2 * T))
    if E <= fu * bstar**2 / 8:
        return float(best)
    kap = 1 / (1 / fu + 1 / (fu + a))
    S = mp.sqrt(E / kap)
    spread = max(
        fu * c / 2 + b * T / 2 - a / T * (c * S + c**2 / 2 + (bstar - c) ** 2 / 2)
        for c in (bstar / 2 * k / n for k in range(n + 1))
    )
    return float(min(best, spread))


@pytest.mark.parametrize(
    ("ratio", "E"),
    [(0.9, 30.0), (0.9, 0.1), (0.5, 30.0), (0.5, 2.0), (0.1, 3.0), (0.99, 5.0), (0.1, 60.0),
     (0.9, 0.05)],
)  # fmt: skip
def test_turns_bound_is_the_maximum_of_its_last_step(ratio, E):
    """The closed forms (``m_max + beta T f_fw / (2 alpha)``; the concave maximum over
    ``c``) against the maximisations they solve, done by brute force: at least the grids'
    best value, and within the grids' resolution of it (``E`` below ``f_u b*^2 / 8``, between
    it and ``f_u b*^2 / 4``, and above)."""
    T, fb, fu = 10.0, 1.0, 5.0
    got = bounds.speed_bound_turns(T, E, fb, ratio, fu)
    brute = _turns_by_brute_force(T, E, fb, ratio, fu)
    assert got >= brute * (1 - 1e-12)
    assert got == pytest.approx(brute, rel=2e-4)


def test_turns_bound_by_hand_at_one_point():
    """T = 10, f_bw = 1, f_fw = 9/10, f_u = 5: alpha = 19/20, beta = 1/20, b* = 10/19,
    kappa = 595/219 (by hand). At E = 16 kappa (so S = sqrt(E/kappa) = 4), step (d) gives
    m_max = f_u b*/4 = 25/38 and 25/38 + 9/38 = 17/19; step (e) at c = b*/2 (the concave
    maximum lies past it: f_u T/(2 alpha) = 500/19 > S - b*) gives
    25/38 + 1/4 - beta b*/4 - beta S/2 = 25/38 + 1/4 - 1/152 - 1/10 = 609/760 < 17/19."""
    E = 16 * 595 / 219
    assert bounds.speed_bound_turns(10.0, E, 1.0, 0.9, 5.0) == pytest.approx(609 / 760, rel=1e-13)
    assert float(Fr(25, 38) + Fr(1, 4) - Fr(1, 152) - Fr(1, 10)) == pytest.approx(609 / 760)


def test_the_square_wave_reaches_the_turns_bounds_lead_term():
    """The half-wave square force +-f_u of period T: its speed is ``beta T f_u / (4 alpha)``
    (25/38 at f_fw = 9/10, by hand); the turns bound at its excursion lies above it and
    below the anisotropy bound at every ratio where it applies."""
    T, fb, fu = 10.0, 1.0, 5.0
    for ratio in (0.3, 0.5, 0.9, 0.99):
        f = PiecewiseConstant((0.0, T / 2, T), (fu, -fu), periodic=True)
        orb = periodic_orbit((ratio, fb), f, tol=1e-13)
        s = summary(orb.result, T)
        a, b = (ratio + fb) / 2, (fb - ratio) / 2
        assert s["V"] == pytest.approx(b * T * fu / (4 * a), rel=1e-9)
        turns = bounds.speed_bound_turns(T, s["E"], fb, ratio, fu)
        assert s["V"] < turns < bounds.speed_bound_anisotropy(T, fb, ratio, fu)


@given(
    ratio=st.sampled_from([0.1, 0.5, 0.9, 0.99]),
    L=st.floats(0.01, 60.0),
    frac=st.floats(1e-6, 1.0),
)
@example(ratio=0.9, L=0.2, frac=0.5)
@example(ratio=0.5, L=5.0, frac=0.3)
@example(ratio=0.99, L=0.003, frac=0.5)
@example(ratio=0.9, L=57.0, frac=0.62)
@example(ratio=0.7, L=57.0, frac=0.5)
@settings(max_examples=15, deadline=None)
def test_turns_bound_at_most_covers_every_excursion_below_L(ratio, L, frac):
    """``E <= L``: at every ``E <= L`` the least of the growing bounds, the turns bound and the
    windows bound with the excursion is at most the variant's bound (the sup over ``E``),
    which is at most the growing bounds at ``L``; ``E = L`` is never above it."""
    T, fb, fu = 10.0, 1.0, 5.0
    E = frac * L
    at_most = bounds.speed_bound_turns_at_most(T, L, fb, ratio, fu)
    pointwise = min(
        bounds.speed_bound_all(T, E, fb, ratio, fu), bounds.speed_bound_turns(T, E, fb, ratio, fu),
        bounds.speed_bound_windows_split(T, E, fb, ratio, fu),
    )  # fmt: skip
    assert pointwise <= at_most * (1 + 1e-12)
    assert at_most <= bounds.speed_bound_all(T, L, fb, ratio, fu) * (1 + 1e-12)
    assert bounds.speed_bound_closed(T, L, fb, ratio, fu) <= at_most * (1 + 1e-12)
    windows = bounds.speed_bound_windows(T, fb, ratio, fu)
    assert bounds.speed_bound_closed(T, L, fb, ratio, fu, "at-most") == min(at_most, windows)


@pytest.mark.parametrize(("ratio", "L"), [(0.7, 57.0), (0.9, 57.0), (0.9, 3.396119)])
def test_at_most_bound_against_a_scan_of_the_excursion(ratio, L):
    """``E <= L`` with the windows bound with the excursion: the variant's bound is at least
    the least of the growing bounds, the turns bound and the split bound at each of 200
    excursions up to ``L`` (so it bounds every gait there), within 0.2 % of the largest."""
    T, fb, fu = 10.0, 1.0, 5.0
    at_most = bounds.speed_bound_turns_at_most(T, L, fb, ratio, fu)
    scan = max(
        min(bounds.speed_bound_all(T, E, fb, ratio, fu),
            bounds.speed_bound_turns(T, E, fb, ratio, fu),
            bounds.speed_bound_windows_split(T, E, fb, ratio, fu))
        for E in np.linspace(L / 200, L, 200)
    )  # fmt: skip
    assert scan <= at_most * (1 + 1e-12) and at_most <= scan * 1.002


def test_turns_bound_falls_with_E_and_needs_f_u_above_4_beta():
    T, fb, fu = 10.0, 1.0, 5.0
    grid = [0.0, 0.5, 2.0, 6.0, 7.0, 14.0, 20.0, 30.0, 60.0]
    vals = [bounds.speed_bound_turns(T, E, fb, 0.5, fu) for E in grid]
    assert vals == sorted(vals, reverse=True) and vals[-1] < vals[0]
    assert bounds.speed_bound_turns(T, 5.0, 1.0, 0.1, 1.7) == float("inf")  # f_u < 4 beta
    assert bounds.speed_bound_turns(T, 5.0, 1.0, 0.0, 5.0) == float("inf")  # f_fw = 0


# -- the largest excursion with the impulse ----------------------------------------------
def _area_by_quadrature(tau, P, fu, alpha, n=200001):
    """``2 int_0^tau min(f_u t, f_u s + min(P, alpha s)) dt`` (``s = tau - t``), trapezoid."""
    t = np.linspace(0.0, tau, n)
    s = tau - t
    y = np.minimum(fu * t, fu * s + np.minimum(P, alpha * s))
    return 2 * float(np.sum((y[1:] + y[:-1]) / 2 * np.diff(t)))


def test_swing_area_by_hand_in_exact_arithmetic():
    """At the paper's constants, the even split (tau = 5, P = 1/2): ``f_u t`` meets
    ``5 s + 1/2`` at ``t = 51/20`` (``s = 49/20``, beyond ``P/alpha = 10/11``), so
    ``A/2 = int_0^{51/20} 5t + int_0^{10/11} (111/20) s + int_{10/11}^{49/20} (5s + 1/2)``."""
    a = Fr(5, 2) * Fr(51, 20) ** 2
    b = Fr(111, 40) * Fr(10, 11) ** 2
    c = Fr(5, 2) * (Fr(49, 20) ** 2 - Fr(10, 11) ** 2) + Fr(1, 2) * (Fr(49, 20) - Fr(10, 11))
    want = 2 * (a + b + c)
    got = float(bounds.swing_area(5.0, 0.5, 5.0, 0.55))
    assert got == pytest.approx(float(want), rel=1e-14)
    assert got == pytest.approx(_area_by_quadrature(5.0, 0.5, 5.0, 0.55), rel=1e-8)


@pytest.mark.parametrize(
    ("tau", "P"), [(5.0, 0.5), (2.0, 0.05), (7.5, 0.9), (3.0, 3.0), (0.4, 0.2), (6.0, 0.0)]
)
def test_swing_area_closed_form_against_quadrature(tau, P):
    """Both pieces of the closed form (the late crossing and the ``kappa tau^2`` one)."""
    for fu, alpha in ((5.0, 0.55), (2.0, 0.75)):
        assert float(bounds.swing_area(tau, P, fu, alpha)) == pytest.approx(
            _area_by_quadrature(tau, P, fu, alpha), rel=1e-7
        )


@pytest.mark.parametrize(("ff", "fu"), [(0.1, 5.0), (0.02, 5.0), (0.1, 2.0), (0.5, 5.0)])
def test_excursion_limit_against_an_independent_scan(ff, fu):
    """``excursion_limit`` is at least the largest ``min(A(tau, P), A(T - tau, f_fw T - P))``
    of a scan of splits with ``A`` by quadrature (so never below the quantity it bounds), at
    most 0.05 % above it (the grid's margin), and never above ``kappa T^2/4``."""
    T, fb = 10.0, 1.0
    alpha = (ff + fb) / 2
    Pt = ff * T
    best = 0.0
    for tau in np.linspace(0.0, T, 81):
        for P in np.linspace(0.0, Pt, 41):
            best = max(best, min(float(bounds.swing_area(tau, P, fu, alpha)),
                                 float(bounds.swing_area(T - tau, Pt - P, fu, alpha))))  # fmt: skip
    got = bounds.excursion_limit(T, fb, ff, fu)
    even = _area_by_quadrature(T / 2, Pt / 2, fu, alpha)  # the even split, by quadrature
    assert got >= best * (1 - 1e-12) and got >= even * (1 - 1e-8)
    assert got <= best * (1 + 5e-4)
    assert got <= bounds.max_excursion(T, fb, ff, fu) * (1 + 1e-12)


def test_square_wave_reaches_62_43_below_the_excursion_limit():
    """The square wave ``f = +-f_u`` (half a period each) at the paper's constants: its
    periodic orbit, re-simulated in exact rational arithmetic from the rounded velocities,
    returns to 1e-9 and has ``E = 62.434`` (beyond the relay gaits' 60.45), below the proved
    limit 64.528 (3.2 % short of it)."""
    from wormsym.simulate import Block, simulate_chain

    force = PiecewiseConstant((0.0, 5.0, 10.0), (5.0, -5.0), periodic=True)
    orb = periodic_orbit((0.1, 1.0), force, tol=1e-12)
    v0 = [Fr(x).limit_denominator(10**15) for x in orb.velocities]
    exact = PiecewiseConstant((0, 5, 10), (5, -5), periodic=True)
    r = simulate_chain([Block(1, Fr(1, 10), 1)] * 2, [exact], [0, 0], v0, (0, 10))
    assert r.exact
    (_, w0), (x1, w1) = r.initial_state, r.final_state
    assert all(abs(b - a) <= Fr(1, 10**9) for a, b in zip(w0, w1, strict=True))
    assert abs(x1[1] - x1[0]) <= Fr(1, 10**9)
    ext = r.excursion_extrema(0)
    E = float(ext["d_max"] - ext["d_min"])
    assert E == pytest.approx(62.434090909, abs=1e-6)
    assert E > 60.45 and E < bounds.excursion_limit(10.0, 1.0, 0.1, 5.0) * (1 - 0.03)


# -- the impulse-windows bound -------------------------------------------------------------
def test_windows_bound_by_hand_at_one_point():
    """T = 10, f_bw = 1, f_fw = 1/2, f_u = 5: alpha = 3/4, beta = 1/4, so the two-window case
    is T beta (f_u^2 + f_fw^2)/(4 alpha f_u) = (10/4)(101/4)/15 = 101/24 (by hand); the
    one-window case (at most 2.09, its value at u_a = 0: (3/4) 5 (10/3)^2 / 20 = 25/12) is
    below it, and the relay gait's 25/6 is within the factor 1 + 1/100."""
    got = bounds.speed_bound_windows(10.0, 1.0, 0.5, 5.0)
    assert got == pytest.approx(101 / 24, rel=1e-14)
    assert bounds._one_window(10.0, 0.75, 0.25, 0.5, 5.0) < 25 / 12
    assert got / (25 / 6) == pytest.approx(1.01, rel=1e-14)


@given(
    ff=st.floats(0.01, 0.999),
    fu_over=st.floats(1.0, 10.0),
    T=st.floats(0.5, 20.0),
)
@settings(max_examples=60, deadline=None)
def test_one_window_case_is_where_its_two_terms_meet(ff, fu_over, T):
    """The one-window case against a direct maximisation of ``min(first, second)`` over a
    fine grid of ``u_a``: never below any grid value, and within the grid's step of the
    largest."""
    fb = 1.0
    fu = fu_over * fb
    alpha, beta = (ff + fb) / 2, (fb - ff) / 2
    G, b = beta * T / alpha, beta / (2 * alpha)
    ua = np.linspace(0.0, fu * G, 200001)
    vals = np.minimum(ua + b * ff * T, alpha * fu * (G - ua / fu) ** 2 / (4 * ff * T))
    got = bounds._one_window(T, alpha, beta, ff, fu)
    assert got >= vals.max() * (1 - 1e-12)
    assert got <= vals.max() + (ua[1] - ua[0]) * 1.0001


@given(
    data=st.data(),
    n=st.integers(2, 6),
    ratio=st.sampled_from([0.1, 0.3, 0.5, 0.7, 0.9, 0.99]),
    fu=st.sampled_from([1.0, 1.3, 2.0, 5.0]),
)
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
def test_no_point_of_the_windows_relaxation_beats_the_two_window_bound(data, n, ratio, fu):
    """Random points of the relaxation with ``n`` windows (impulses, slacks and gaps drawn,
    ``u_a(1)`` the largest the turn inequalities allow): ``sum P_k (u_a(k) + b P_k)/(f_fw T)``
    never exceeds the two-window case. This checks the merging argument and the
    combination, not only their end formula. About one draw in ten is feasible (``u >= 0``
    everywhere), so the filter health check is off."""
    T, fb = 10.0, 1.0
    ff = ratio * fb
    alpha, beta = (ff + fb) / 2, (fb - ff) / 2
    c, b = beta / alpha, beta / (2 * alpha)
    pos = st.floats(0.0, 1.0)
    wp = np.array(data.draw(st.lists(pos, min_size=n, max_size=n)))
    ws = np.array(data.draw(st.lists(pos, min_size=2 * n, max_size=2 * n)))
    assume(wp.sum() > 1e-6 and ws.sum() > 1e-6)
    P = wp / wp.sum() * ff * T
    slack = ws / ws.sum() * c * T  # the windows' slacks g' and the gaps g: u returns
    gp, g = slack[:n], slack[n:]
    # u_a(k), u_b(k) = x + offsets; the turn in gap k: u_b(k) + u_a(k+1) <= f_u g_k
    oa, ob = np.zeros(n), np.zeros(n)
    for k in range(n):
        ob[k] = oa[k] + c * P[k] - ff * gp[k]
        if k + 1 < n:
            oa[k + 1] = ob[k] - ff * g[k]
    assert ob[-1] - ff * g[-1] == pytest.approx(0.0, abs=1e-9)  # back to u_a(1)
    nxt = np.roll(oa, -1)
    x = float(np.min((fu * g - ob - nxt) / 2))
    assume(x + min(oa.min(), ob.min()) >= 0)  # u >= 0 everywhere
    value = float(np.sum(P * (x + oa + b * P))) / (ff * T)
    two = T * beta * (fu * fu + ff * ff) / (4 * alpha * fu)
    assert value <= two * (1 + 1e-12)
    assert value <= bounds.speed_bound_windows(T, fb, ff, fu) * (1 + 1e-12)


def test_the_two_window_bound_is_the_relaxations_supremum():
    """A point of the two-window relaxation reaches the bound: all impulse in window 2
    (``s = 0``), gap ``gamma = (f_u - f_fw) c T / (2 f_u)``, ``x`` at both turn inequalities."""
    T, fb = 10.0, 1.0
    for ff, fu in ((0.1, 5.0), (0.5, 5.0), (0.9, 1.2)):
        alpha, beta = (ff + fb) / 2, (fb - ff) / 2
        c, b = beta / alpha, beta / (2 * alpha)
        gam = (fu - ff) * c * T / (2 * fu)
        x = (fu + ff) * gam / 2
        assert x == pytest.approx((fu - ff) * (c * T - gam) / 2, rel=1e-14)
        value = x - ff * gam + b * ff * T  # x - f_fw (1 - s) gamma + b f_fw T at s = 0
        two = T * beta * (fu * fu + ff * ff) / (4 * alpha * fu)
        assert value == pytest.approx(two, rel=1e-13)


def test_the_relay_gait_at_full_pump_is_within_the_windows_factor():
    """The relay gait with full pump ``c = f_bw`` and relay force ``f_u``, simulated exactly:
    ``V = f_u T beta / (4 alpha)`` and the windows bound is ``1 + (f_fw/f_u)^2`` times it
    wherever the two-window case is the larger (every ratio from 0.3 at ``f_u = 5 f_bw``)."""
    from wormsym.optimize.relay import relay

    T, fb, fu = 10.0, 1.0, 5.0
    for ratio in (0.3, 0.5, 0.7, 0.9, 0.99, 0.999):
        ff = ratio * fb
        rg = relay(T, fb, ff, fu, fb)
        f = PiecewiseConstant(
            tuple(np.concatenate([[0.0], np.cumsum([d for d, _ in rg.segments])])),
            tuple(v for _, v in rg.segments), periodic=True,
        )  # fmt: skip
        orb = periodic_orbit((ff, fb), f, tol=1e-13)
        V = summary(orb.result, T)["V"]
        alpha, beta = (ff + fb) / 2, (fb - ff) / 2
        assert V == pytest.approx(fu * T * beta / (4 * alpha), rel=1e-9)
        w = bounds.speed_bound_windows(T, fb, ff, fu)
        assert w / V == pytest.approx(1 + (ff / fu) ** 2, rel=1e-8)


# -- the windows bound with the excursion ----------------------------------------------------
def _split_by_scan(T, L, fb, ff, fu, ns=20001):
    """The least share ``s`` of a scan of ``[0, 1/2]`` (``ns`` points) at which both stretches
    reach ``L`` within the slack ``c T``: each stretch's least slack (``A(Q/alpha + sigma, Q) >=
    L``) by 80 bisection steps, the share kept if the two add up to at most ``c T``; or None.
    A share it finds is one of ``S_L``, so it is at least ``inf S_L``; it exceeds ``inf S_L`` by
    less than the scan's step where the least slacks are continuous in ``s``."""
    alpha, beta = (ff + fb) / 2, (fb - ff) / 2
    F, cT = ff * T, beta * T / alpha
    sh = np.linspace(0.0, 0.5, ns)

    def least_slack(Q):
        lo, hi = np.zeros_like(Q), np.full_like(Q, cT)
        reach = bounds.swing_area(Q / alpha + hi, Q, fu, alpha) >= L
        for _ in range(80):
            mid = (lo + hi) / 2
            up = bounds.swing_area(Q / alpha + mid, Q, fu, alpha) >= L
            lo, hi = np.where(up, lo, mid), np.where(up, mid, hi)
        return np.where(reach, hi, np.inf)

    ok = least_slack(sh * F) + least_slack((1 - sh) * F) <= cT
    return float(sh[ok].min()) if ok.any() else None


@pytest.mark.parametrize(
    ("ratio", "L"),
    [(0.5, 36.773256), (0.5, 43.459302), (0.5, 60.0), (0.7, 10.1), (0.7, 43.8),
     (0.9, 3.396119), (0.9, 30.565068)],
)  # fmt: skip
def test_windows_split_share_against_an_independent_scan(ratio, L):
    """``windows_split_share`` is at most the least share an independent scan finds (a
    necessary check of its validity: that share lies in ``S_L``) and within ``2e-4`` of it (it
    bites: its cells are ``1/8192`` wide)."""
    got = bounds.windows_split_share(10.0, L, 1.0, ratio, 5.0)
    scan = _split_by_scan(10.0, L, 1.0, ratio, 5.0)
    assert scan is not None and 0 < got <= scan <= got + 2e-4


def _stretch_measures(result, T, ff):
    """``(Q_1, Q_2, sigma_1, sigma_2)`` of a periodic orbit: the impulse ``int rho`` and the
    slack ``int (1 - rho/alpha)`` (``alpha`` applied by the caller) on the rise stretch, from
    the least to the largest ``d``, and on the fall stretch; ``u`` is linear on each piece."""
    pcs = [p for p in result.pieces if p.t1 > p.t0]
    ends = [(p.state(t)[1] - p.state(t)[0], t) for p in pcs for t in (p.t0, p.t1, *p.v_zeros)]
    t_min, t_max = min(ends)[1], max(ends)[1]
    t0, t1 = pcs[0].t0, pcs[-1].t1

    def over(a, b):  # (int rho, length) on the cyclic interval from a to b
        spans = [(a, b)] if a <= b else [(a, t1), (t0, b)]
        q = dur = 0.0
        for p in pcs:
            rho = ((p.y1[2] + p.y1[3]) - (p.y0[2] + p.y0[3])) / (2 * (p.t1 - p.t0)) + ff
            for lo, hi in spans:
                ov = max(0.0, min(hi, p.t1) - max(lo, p.t0))
                q, dur = q + rho * ov, dur + ov
        return q, dur

    return over(t_min, t_max), over(t_max, t_min)


def test_each_stretch_moves_d_by_E_within_its_impulse_and_slack():
    """The steps of the windows bound with the excursion on seeded random periodic forces at
    ``f_fw/f_bw`` = 0.5, 0.7 and 0.9 (1-3 strokes of unequal length, levels up to ``f_u``): on
    each of the two stretches of ``d``, ``E <= A(Q/alpha + sigma, Q)`` with its impulse ``Q`` and
    slack ``sigma = duration - Q/alpha >= 0``; the slacks add up to ``c T``; the rise stretch's
    share of the impulse lies in ``[s_lo, 1 - s_lo]``; ``V`` is at most the bound. Forces
    whose ``s_lo > 0`` are among them (the bound bites there), some with a share far from
    1/2 (0.26-0.83; one stroke gives exactly 1/2 by symmetry)."""
    rng = np.random.default_rng(3)
    T, fb, fu = 10.0, 1.0, 5.0
    biting = uneven = 0
    # the shares differ from 1/2 only with several strokes: 150 more forces of 2-3 at 0.9
    for ratio, count, strokes_from in ((0.5, 40, 1), (0.7, 40, 1), (0.9, 40, 1), (0.9, 150, 2)):
        ff = ratio * fb
        alpha, beta = (ff + fb) / 2, (fb - ff) / 2
        if count == 150:
            rng = np.random.default_rng(2027)
        for _ in range(count):
            strokes, n = int(rng.integers(strokes_from, 4)), int(rng.integers(1, 4))
            values = list(rng.choice([fu, -fu, fb, -fb, 0.0], n) * rng.uniform(0.8, 1.0, n))
            got = stroke_orbit(T, ff, fb, values, list(rng.uniform(0.05, 1, n)), strokes,
                               list(rng.uniform(0.5, 2, strokes)))  # fmt: skip
            if got is None or not got[1]["E"] > 0:
                continue
            orb, s = got
            (q1, d1), (q2, d2) = _stretch_measures(orb.result, T, ff)
            sig1, sig2 = d1 - q1 / alpha, d2 - q2 / alpha
            assert min(sig1, sig2) >= -1e-9 and d1 + d2 == pytest.approx(T, rel=1e-12)
            assert sig1 + sig2 == pytest.approx(beta * T / alpha, rel=1e-8, abs=1e-9)
            for q, sig in ((q1, sig1), (q2, sig2)):
                reach = float(bounds.swing_area(q / alpha + max(sig, 0.0), q, fu, alpha))
                assert s["E"] <= reach * (1 + 1e-9)
            lo = bounds.windows_split_share(T, s["E"], fb, ff, fu)
            assert lo - 1e-9 <= q1 / (ff * T) <= 1 - lo + 1e-9
            assert s["V"] <= bounds.speed_bound_windows_split(T, s["E"], fb, ff, fu) * (1 + 1e-9)
            biting += lo > 0
            uneven += lo > 0 and abs(q1 / (ff * T) - 0.5) > 1e-6
    assert biting >= 10 and uneven >= 3


def test_windows_split_bound_by_hand_and_its_range():
    """At ``f_fw/f_bw = 1/2`` (``beta T/alpha = 10/3``, ``f_fw^2/f_u = 1/20``) the bound is
    ``101/24 - (1/6) s_lo (1 - s_lo)``; at ``L = 43.46`` it lies between the relay gait's
    ``25/6`` and the windows bound ``101/24``; ``s_lo`` grows with ``L``, is 0 at ``L = 20``
    (the bound is then the windows bound) and at the paper's friction, where the slack
    ``c T = 8.18`` lets either stretch reach any excursion."""
    s = bounds.windows_split_share(10.0, 43.459302, 1.0, 0.5, 5.0)
    got = bounds.speed_bound_windows_split(10.0, 43.459302, 1.0, 0.5, 5.0)
    assert got == pytest.approx(101 / 24 - s * (1 - s) / 6, rel=1e-13)
    assert 25 / 6 < got < 101 / 24 - 0.015
    shares = [bounds.windows_split_share(10.0, L, 1.0, 0.5, 5.0) for L in range(20, 62, 4)]
    assert shares[0] == 0 and all(a <= b for a, b in zip(shares, shares[1:], strict=False))
    assert bounds.speed_bound_windows_split(
        10.0, 20.0, 1.0, 0.5, 5.0
    ) == bounds.speed_bound_windows(10.0, 1.0, 0.5, 5.0)
    assert max(bounds.windows_split_share(10.0, L, 1.0, 0.1, 5.0) for L in (20, 40, 64)) == 0


def test_windows_bound_vanishes_linearly_near_isotropy():
    """``V_W / beta = T (f_u^2 + f_fw^2)/(4 alpha f_u)`` at 0.9, 0.99, 0.999 (the two-window
    case), below the anisotropy and turns bounds there, and the verdicts' closed bound is
    at most it at every ``L``."""
    T, fb, fu = 10.0, 1.0, 5.0
    for ratio in (0.9, 0.99, 0.999):
        ff = ratio * fb
        alpha, beta = (ff + fb) / 2, (fb - ff) / 2
        w = bounds.speed_bound_windows(T, fb, ff, fu)
        assert w / beta == pytest.approx(T * (fu**2 + ff**2) / (4 * alpha * fu), rel=1e-13)
        assert w < bounds.speed_bound_anisotropy(T, fb, ff, fu)
        for L in (1.0, 10.0, 60.0):
            assert w < bounds.speed_bound_turns(T, L, fb, ff, fu)
            for exc in ("equal", "at-most"):
                assert bounds.speed_bound_closed(T, L, fb, ff, fu, exc) <= w


def test_windows_bound_needs_forward_friction():
    assert bounds.speed_bound_windows(10.0, 1.0, 0.0, 5.0) == math.inf
    assert bounds.speed_bound_windows(10.0, 1.0, 0.5, 0.4) == math.inf  # f_u < f_fw


# -- the energy bound from the turns -------------------------------------------------------
@given(
    ratio=st.sampled_from([0.1, 0.3, 0.5, 0.7, 0.9, 0.99]),
    E=st.floats(0.5, 65.0),
    vfrac=st.floats(0.05, 1.5),
)
@settings(max_examples=60, deadline=None)
def test_energy_bound_turns_is_the_least_over_the_speeds(ratio, E, vfrac):
    """The closed form against a brute-force minimum over a fine grid of ``X`` in
    ``(0, T V_max]``: never above any grid value, within the grid's resolution of the least,
    and never below ``energy_bound_speed``."""
    T, fb, fu = 10.0, 1.0, 5.0
    ff = ratio * fb
    v_max = vfrac * bounds.speed_bound_windows(T, fb, ff, fu)
    alpha, beta = (ff + fb) / 2, (fb - ff) / 2
    c0 = beta / (2 * alpha) * ff * T
    kt = (fu + ff) / (fu * (fu - ff))
    X = np.linspace(T * v_max * 1e-4, T * v_max, 200001)
    two = X > T * bounds._one_window(T, alpha, beta, ff, fu)  # above it: two turns
    area = (1 + two) * np.maximum(X / T - c0, 0.0) ** 2
    h = E / X - 1 + kt * area / X
    brute = ff / T + alpha / T * max(0.0, float(h.min()))
    got = bounds.energy_bound_turns(T, E, fb, ff, fu, v_max)
    assert got <= brute * (1 + 1e-12)
    assert got >= brute - alpha / T * 1e-6 * (1 + float(np.abs(h).max()))
    assert got >= bounds.energy_bound_speed(T, E, fb, ff, v_max) * (1 - 1e-12)


def test_energy_bound_turns_by_hand_at_one_point():
    """T = 10, f_bw = 1, f_fw = 1/2, f_u = 5, E = 45, V_max = 4: alpha = 3/4, beta = 1/4,
    c = b f_fw T = 5/6, k = (f_u + f_fw)/(f_u (f_u - f_fw)) = 11/45. V_max is above the
    one-window speed (1.84), so two turns count there; the stationary point
    T sqrt((E + 2 k c^2)/(2 k)) lies above T V_max = 40, so X = 40:
    h = 45/40 - 1 + 2 (11/45)(4 - 5/6)^2/40 = 1/8 + 3971/32400 (below the one-turn range's
    least, about 1.46), and the bound is 1/20 + (3/40) h (by hand)."""
    want = Fr(1, 20) + Fr(3, 40) * (Fr(1, 8) + Fr(3971, 32400))
    got = bounds.energy_bound_turns(10.0, 45.0, 1.0, 0.5, 5.0, 4.0)
    assert got == pytest.approx(float(want), rel=1e-13)
    assert bounds.energy_bound_turns(10.0, 45.0, 1.0, 0.5, 5.0, 0.0) == math.inf
    assert bounds.energy_bound_turns(10.0, 0.0, 1.0, 1.0, 5.0, 4.0) == 0.1  # no excursion: floor
