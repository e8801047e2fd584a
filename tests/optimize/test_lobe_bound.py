"""wormsym.optimize.lobe_bound: the per-lobe inequalities on random admissible periodic
forces and on the best gaits known; the relaxation's value at the paper's constants.

Every inequality of the module docstring of ``wormsym.optimize.bounds`` (*per-lobe
inequalities*) is checked run by run on the simulator's motion (double-precision event
route, ``u`` and ``v`` linear on each piece), with a stated tolerance of ``1e-8`` times the
run's scale; so are the sums over the runs (impulse ``f_fw T``, ``sum C = f_fw T V``, rises
equal falls).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wormsym.optimize import bounds, lobe_bound
from wormsym.simulate import PiecewiseConstant, periodic_orbit, simulate
from wormsym.simulate.result import summary

T, FB, FF, FU = 10.0, 1.0, 0.1, 5.0


def check_runs(pieces, T, fb, ff, fu, V, E):
    """Every per-lobe inequality on every run, and the three sums over the period."""
    runs = lobe_bound.run_measures(pieces, ff)
    if not runs:
        return runs
    assert all(np.isfinite(list(vars(r).values())).all() for r in runs), runs
    assert len(runs) % 2 == 0 and all(
        a.sign != b.sign for a, b in zip(runs, runs[1:] + runs[:1], strict=True)
    )
    scale = max(1.0, E, V, max(r.u_b for r in runs) ** 2)
    tol = 1e-8 * scale
    for r in runs:
        assert r.e <= E + tol  # a run moves d monotonically, inside its range
        for name, slack in lobe_bound.run_slacks(r, fb, ff, fu).items():
            assert slack >= -tol, (name, slack, r)
    assert sum(r.tau for r in runs) == pytest.approx(T, rel=1e-12)
    assert sum(r.P for r in runs) == pytest.approx(ff * T, rel=1e-8, abs=tol)
    assert sum(r.C for r in runs) == pytest.approx(ff * T * V, rel=1e-8, abs=tol)
    up = sum(r.e for r in runs if r.sign > 0)
    down = sum(r.e for r in runs if r.sign < 0)
    assert up == pytest.approx(down, rel=1e-8, abs=tol)
    check_chain(runs, ff, fu, tol)
    assert V <= bounds.speed_bound_windows(T, fb, ff, fu) * (1 + 1e-9) + 1e-12
    return runs


def check_chain(runs, ff, fu, tol):
    """The impulse-windows facts between consecutive windows (module docstring of
    ``wormsym.optimize.bounds``, *the impulse-windows bound*): across the gap ``g`` from
    ``t_b`` of one window to ``t_a`` of the next, ``u_a = u_b - f_fw g`` (``u`` falls at
    exactly ``f_fw`` there) and ``u_b + u_a <= f_u g`` (the turn inside the gap); and each
    window's run has a head of at least ``u_a / f_u`` (``|v|`` climbs from 0 to ``u_a``), so the
    turn that starts it has ``u >= (1 + f_fw/f_u) u_a`` (the energy bound from the turns)."""
    imp = [k for k, r in enumerate(runs) if r.P > tol]
    for i, k in enumerate(imp):
        j = imp[(i + 1) % len(imp)]
        between = [(k + q) % len(runs) for q in range(1, (j - k) % len(runs) or len(runs))]
        gap = runs[k].tau - runs[k].head - runs[k].D + sum(runs[q].tau for q in between)
        gap += runs[j].head
        assert runs[j].u_a == pytest.approx(runs[k].u_b - ff * gap, abs=tol)
        assert runs[k].u_b + runs[j].u_a <= fu * gap + tol
        assert fu * runs[j].head >= runs[j].u_a - tol


def orbit_runs(values, fracs, strokes, lengths, ff=FF, fb=FB):
    """The runs of a random force's periodic orbit (strokes half-wave symmetric, of
    unequal lengths when ``lengths`` differ), or None without an admissible orbit."""
    w = np.asarray(lengths[:strokes], dtype=float)
    Tk = w / w.sum() * T
    fr = np.array(fracs) / np.sum(fracs)
    br, start = [0.0], 0.0
    for k in range(strokes):
        d = fr * Tk[k] / 2
        br.extend(start + np.concatenate([np.cumsum(d), Tk[k] / 2 + np.cumsum(d)]))
        start += Tk[k]
    br[-1] = T
    vals = (tuple(values) + tuple(-v for v in values)) * strokes
    try:
        orb = periodic_orbit((ff, fb), PiecewiseConstant(tuple(br), vals, periodic=True), tol=1e-12)
    except RuntimeError:
        return None
    s = summary(orb.result, T)
    if abs(orb.d_drift) > 1e-9 * max(1.0, s["E"]) or not s["E"] > 0:
        return None
    return check_runs(orb.result.pieces, T, fb, ff, FU, s["V"], s["E"])


def _level():
    edges = [FU, FB, FF, (FB + FF) / 2]
    return st.one_of(
        st.floats(-FU, FU),
        st.sampled_from([sg * e for e in edges for sg in (1, -1)]),
        st.builds(lambda e, sg, eps: max(-FU, min(FU, sg * e + eps)),
                  st.sampled_from(edges), st.sampled_from([1, -1]), st.floats(-0.02, 0.02)),
    )  # fmt: skip


@given(data=st.data(), n=st.integers(1, 5), strokes=st.integers(1, 4))
@settings(max_examples=60, deadline=None)
def test_per_lobe_inequalities_hold_for_random_periodic_forces(data, n, strokes):
    """Random levels (uniform, at and near the sticking band's edges), 1-4 strokes per
    period of unequal lengths: every run of every orbit satisfies every inequality."""
    values = data.draw(st.lists(_level(), min_size=n, max_size=n))
    fracs = data.draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n))
    lengths = data.draw(st.lists(st.floats(0.5, 2.0), min_size=4, max_size=4))
    orbit_runs(values, fracs, strokes, lengths)


def test_random_forces_give_runs_with_impulse_and_several_runs():
    """The property test above is not empty: seeded forces give orbits with 2 and more
    runs, runs with impulse, and runs whose inequalities are nearly tight."""
    rng = np.random.default_rng(7)
    counts, tight = [], []
    for _ in range(40):
        n, strokes = int(rng.integers(1, 5)), int(rng.integers(1, 4))
        runs = orbit_runs(list(rng.uniform(-FU, FU, n)), list(rng.uniform(0.05, 1, n)),
                          strokes, list(rng.uniform(0.5, 2, 4)))  # fmt: skip
        if runs:
            counts.append(len(runs))
            tight += [lobe_bound.run_slacks(r, FB, FF, FU)["excursion"] / max(r.e, 1e-300)
                      for r in runs if r.P > 0]  # fmt: skip
    assert len(counts) >= 10 and max(counts) >= 4
    assert tight and min(tight) < 0.5


def test_per_lobe_inequalities_on_the_four_lobe_gait():
    """The best gait known at L = 20 (V = 5.158009, test_lobes's exact counterexample),
    simulated in double precision: four runs, every inequality holds, and on every run that
    takes impulse all but the swing bound hold with equality (they are sharp there)."""
    from tests.optimize.test_lobes import COUNTER_SEGMENTS, COUNTER_U0

    durs = [float(a) for a, _ in COUNTER_SEGMENTS]
    br = np.concatenate([[0.0], np.cumsum(durs)])
    br[-1] = T
    force = PiecewiseConstant(tuple(br), tuple(float(f) for _, f in COUNTER_SEGMENTS), True)
    u0 = float(COUNTER_U0)
    r = simulate((FF, FB), force, (0.0, 0.0, u0, u0), periods=1)
    s = summary(r, T)
    assert s["V"] == pytest.approx(5.158008693, abs=1e-8)
    runs = check_runs(r.pieces, T, FB, FF, FU, s["V"], s["E"])
    assert len(runs) == 4
    full = [x for x in runs if x.e > 19.99]
    assert len(full) == 2
    for x in runs:  # every run that takes impulse meets (1)-(3) with equality
        if x.P > 1e-9:
            sl = lobe_bound.run_slacks(x, FB, FF, FU)
            assert all(abs(sl[k]) <= 1e-9 * x.e for k in sl if k != "swing"), sl


@pytest.mark.slow
def test_relaxation_at_the_paper_constants_lies_above_the_best_gaits():
    """The relaxation's best point found at L = 20 (four runs) is above the best gait known
    (5.158009) and below the proved bound ``speed_bound_all``; it is 3-4 % above the gait
    (measured 5.3414: the relaxation is not a proof, see the module docstring)."""
    got = lobe_bound.lobe_relaxation(T, 20.0, FB, FF, FU, runs=4, starts=30)
    assert got > 5.158009
    assert got < bounds.speed_bound_all(T, 20.0, FB, FF, FU)
    assert 1.02 < got / 5.158009 < 1.05


@pytest.mark.slow
@pytest.mark.parametrize(("L", "runs", "best"), [(15.0, 4, 5.0910646), (60.0, 2, 10.1821292)])
def test_relaxation_lies_above_the_best_gaits_found(L, runs, best):
    """Every gait is a point of the relaxation, so its best point found must not fall below
    a gait found by ``optimize`` (bench/speed_gaps.csv, E <= L); here it is within 0.1 %."""
    got = lobe_bound.lobe_relaxation(T, L, FB, FF, FU, runs=runs, starts=12)
    assert best <= got <= best * 1.001


# --- the per-lobe bound (proved; bounds' module docstring, *per-lobe bound*) -------------

COARSE = (100, 24)


def _run_value_brute(tau, ell, mu, fb=FB, ff=FF, fu=FU, n=1601):
    """The largest ``C - mu P`` of one run with time ``<= tau`` and least excursion ``<= ell``,
    by brute force over ``(u_a, P, g)`` straight from the inequalities (1)-(3) (no relaxed
    step): a lower estimate that the table's cell bound must not fall below."""
    alpha, beta = (ff + fb) / 2, (fb - ff) / 2
    best = 0.0
    for P in np.linspace(0, alpha * tau, 81)[1:]:
        for g in np.linspace(0, tau, 41):
            ua = np.linspace(0, fu * tau, n)
            ub = ua + beta * P / alpha - ff * g
            C = (ua + beta * P / (2 * alpha)) * P
            lo = (ua**2 + ub**2) / fu + 2 * C / alpha
            t = (ua + ub) / fu + P / alpha + g
            ok = (ub >= 0) & (lo <= ell) & (t <= tau)
            if ok.any():
                best = max(best, float(np.max(C[ok])) - mu * P)
    return best


@pytest.mark.parametrize(
    ("tau", "ell", "mu"),
    [(3.0, 20.0, 4.1), (1.5, 6.0, 2.0), (2.2, 12.0, 3.0), (2.2, 12.0, -1.0), (1.5, 6.0, -0.3)],
)
def test_run_value_table_is_above_every_run_of_its_cell(tau, ell, mu):
    """The table's entry at ``(tau, ell)`` bounds every run the inequalities admit there (a
    brute-force search straight from (1)-(3) stays below it) and is within 3 % of the best
    such run (the relaxed steps cost little)."""
    N, M = 10, 10
    W = lobe_bound.run_value_table(tau, ell, FB, FF, FU, mu, (N, M))
    got = float(W[N, M])
    brute = _run_value_brute(tau, ell, mu)
    assert brute > 0
    assert got >= brute * (1 - 1e-12)
    assert got <= brute * 1.03 + 1e-9


@pytest.mark.parametrize("mu", [-1.0, 0.5, 2.0, 4.1])
def test_run_value_table_is_above_its_pointwise_maximum_everywhere(mu):
    """Every entry of the table (branch and bound over cells of ``s``) is at least the
    largest value of the cell function at single points ``s`` (``s0 = s1 = s``: the exact
    per-``s`` maximum over ``P``) on a fine grid of ``s``, and close to it: the cover of
    cells loses no part of ``[0, s_max]``."""
    N, M, Tt, Lt = 24, 6, 10.0, 20.0
    W = lobe_bound.run_value_table(Tt, Lt, FB, FF, FU, mu, (N, M))
    alpha = (FF + FB) / 2
    kap = bounds.kappa(FB, FF, FU)
    tau = (Tt / N) * np.arange(N + 1)[:, None, None]
    ell = np.minimum(np.minimum((Lt / M) * np.arange(M + 1)[None, :, None], Lt), kap * tau**2)
    top = np.minimum(FU * tau, np.sqrt(2 * FU * ell))
    s = top * np.linspace(0.0, 1.0, 4001)
    point = np.maximum(lobe_bound._cell_upper(tau, ell, s, s, FF, FU, alpha, mu).max(axis=2), 0)
    assert (W >= point * (1 - 1e-12) - 1e-15).all()
    assert (W <= point + 0.01 * point.max()).all()  # within 1 % of the largest entry
    assert point.max() > 0


@pytest.mark.parametrize(
    ("ff", "L", "gait"),
    # the four-lobe gait at the paper's constants; the relay gait at full pump (c = f_bw,
    # F = f_u: V = f_u T beta/(4 alpha), E = 20.15 <= L) at f_fw/f_bw = 0.7
    [(0.1, 20.0, 5.158009), (0.7, 23.58871, 5.0 * 10.0 * 0.15 / (4 * 0.85))],
)
def test_every_price_gives_a_bound_above_a_gait(ff, L, gait):
    """``mu f_fw T`` plus the knapsack is a bound for every real ``mu``: below ``f_u h/2``
    the runs shorter than a time cell are charged by their time. A gait known at these
    constants stays below it at prices on both sides of that floor and below zero."""
    grid = (40, 8)
    floor = FU * T / grid[0] / 2
    for mu in (-2.0, -0.5, 0.0, floor / 2, floor, 1.0, 4.0):
        got = lobe_bound._lobe_value(T, L, FB, ff, FU, mu, grid) / (ff * T)
        assert got >= gait, (mu, got)


def test_runs_shorter_than_a_time_cell_are_charged_by_their_time():
    """On a grid of 4 time cells the relay gait of period ``T/8``, tiled 8 times, has only
    runs shorter than a cell (``T/16`` against ``h = T/4``): the knapsack holds none of them,
    and below ``mu = f_u h/2`` the bound stands only by their charge ``alpha (f_u h/2 - mu)``
    per unit time. The gait stays below it at every price."""
    from wormsym.optimize.relay import relay

    rg = relay(T / 8, FB, FF, FU, FB)
    for mu in (-1.0, 0.0, 0.5 * FU * T / 8):
        got = lobe_bound._lobe_value(T, rg.E, FB, FF, FU, mu, (4, 4)) / (FF * T)
        assert got >= rg.V, (mu, got, rg.V)


def test_side_capacity_is_the_largest_sum_over_splits():
    """``side_capacity`` against a brute force over splits of ``t`` into up to four runs."""
    from itertools import product

    kap, L = bounds.kappa(FB, FF, FU), 20.0
    for t in (0.7, 2.756, 4.1, 6.0, 9.3):
        grid = np.linspace(0, t, 61)
        brute = max(sum(min(L, kap * x * x) for x in xs) for xs in product(grid, repeat=3)
                    if sum(xs) <= t + 1e-12)  # fmt: skip
        got = lobe_bound.side_capacity(t, L, kap)
        assert got >= brute - 1e-9
        assert got <= brute + 2 * kap * t * (t / 60) + 1e-9  # the brute grid's resolution


@pytest.mark.parametrize(
    ("L", "best"),
    # the best gaits found (bench/speed_gaps.csv, E <= L), and the relaxation's best point
    [(2.5, 2.0501174), (5.0, 2.8665149), (20.0, 5.3413957), (60.0, 10.1828846)],
)
def test_lobe_bound_lies_above_the_relaxation_and_bites(L, best):
    """The proved per-lobe bound is above every point of the relaxation found (which lies
    above every gait), and at the paper's constants within 5 % of the best gait (its gap
    against the gaits of ``optimize``: 2.0 % at L = 2.5, 4.52 % at L = 20)."""
    ref = bounds.speed_bound_all(T, L, FB, FF, FU)
    got = lobe_bound.speed_bound_lobes(T, L, FB, FF, FU, ref)
    assert got >= best
    assert got < ref
    limit = 5.158009 / 0.95 if L == 20.0 else best * 1.02  # L = 20: the four-lobe gait's 5 %
    assert got <= limit


def test_lobe_bound_is_valid_on_any_grid_and_tightens_with_it():
    """Every grid gives a bound above the relaxation's best point at L = 20, and the fine
    grid's is below the coarse one's."""
    coarse = lobe_bound.speed_bound_lobes(T, 20.0, FB, FF, FU, grid=COARSE)
    fine = lobe_bound.speed_bound_lobes(T, 20.0, FB, FF, FU)
    assert 5.3413957 < fine < coarse


@given(data=st.data(), n=st.integers(1, 4), strokes=st.integers(1, 4))
@settings(max_examples=12, deadline=None)
def test_no_random_force_beats_the_lobe_bound(data, n, strokes):
    """Random admissible periodic forces (several strokes, unequal lobes, levels at and near
    the sticking band) never beat the per-lobe bound at their own excursion (coarse grid:
    also a bound, see the docstring)."""
    values = data.draw(st.lists(_level(), min_size=n, max_size=n))
    fracs = data.draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n))
    lengths = data.draw(st.lists(st.floats(0.3, 1.0), min_size=4, max_size=4))
    runs = orbit_runs(values, fracs, strokes, lengths)
    if not runs:
        return
    V = sum(r.C for r in runs) / (FF * T)
    E = max(r.e for r in runs)
    assert V <= lobe_bound.speed_bound_lobes(T, E, FB, FF, FU, grid=COARSE) * (1 + 1e-9)


def test_small_excursions_keep_the_work_bounded():
    """Where ``L`` is small against ``kappa T^2`` the excursion grid is coarsened (still a
    bound, above the relaxation's points) and below ``L = 4.1e-6`` (paper's constants) the
    argument gives no bound (``inf``): the verdicts then take the closed-form bounds alone,
    and nothing allocates a table of ``T/sqrt(L/kappa)`` columns."""
    kap = bounds.kappa(FB, FF, FU)
    edge = kap * (T / (lobe_bound.LOBE_WORK - 1)) ** 2  # M = 1 just fits above it
    assert 4.0e-6 < edge < 4.2e-6
    assert lobe_bound.speed_bound_lobes(T, 0.99 * edge, FB, FF, FU) == float("inf")
    closed = bounds.speed_bound_closed(T, 0.99 * edge, FB, FF, FU)
    assert lobe_bound.speed_bound_problem(T, 0.99 * edge, FB, FF, FU) == closed
    for L in (1.01 * edge, 0.01, 1.0):
        got = lobe_bound.speed_bound_lobes(T, L, FB, FF, FU)
        assert 0 < got < float("inf")
    # the relay gait of E = 1 (c by a root) lies below the coarsened bound at L = 1
    from wormsym.optimize.core import relay_on_curve
    from wormsym.optimize.problem import Problem
    from wormsym.paper.reproduce import PAPER

    rg = relay_on_curve(Problem("speed", "equal", PAPER.replace(L=1.0)), 1.0, FU)
    assert rg is not None and rg.V <= lobe_bound.speed_bound_lobes(T, 1.0, FB, FF, FU)


@pytest.mark.parametrize("ff", [0.1, 0.7, 0.9])
def test_cell_bound_is_the_largest_value_of_its_function_at_every_price(ff):
    """``_cell_upper`` against a dense grid over ``P`` of the function it maximises,
    ``min(a P - k P^2, B) - mu P`` on ``[0, alpha (tau - s0/f_u)]``, at random cells and
    prices of both signs (a negative price can put the largest value past the kinks, or at
    the end of the range)."""
    FF = ff  # noqa: N806 (the module's name for f_fw, here per case)
    rng = np.random.default_rng(3)
    alpha = (FF + FB) / 2
    k = FF / (2 * alpha)
    for _ in range(400):
        tau, ell = rng.uniform(0.1, 5.0), 10 ** rng.uniform(-2, 1.6)  # B above, below a
        s1 = rng.uniform(0, FU * tau)
        s0 = s1 * rng.uniform(0.5, 1.0)
        mu = rng.uniform(-6.0, 6.0)
        got = float(lobe_bound._cell_upper(tau, ell, s0, s1, FF, FU, alpha, mu))
        a = (s1 * (1 - FF / FU) + FF * tau) / 2
        B = alpha * (ell - s0**2 / (2 * FU)) / 2
        P = np.linspace(0.0, max(alpha * (tau - s0 / FU), 0.0), 20001)
        want = float(np.max(np.minimum(a * P - k * P * P, B) - mu * P)) if B >= 0 else 0.0
        assert got >= want - 1e-12 * (1 + abs(want))
        assert got <= want + (P[1] - P[0]) * (abs(a) + abs(mu) + 2 * k * P[-1]) + 1e-12


def test_knapsack_value_by_hand():
    """Four time cells, one excursion cell, one run cell worth 1 (``tau <= 3h``, so it uses 2
    cells, and no excursion cell): each sign holds ``floor(n/2)`` of them, so the best total
    is 2; with short runs worth ``c = 0.1`` per unit time (``h = 1/4``) the rows become
    ``[0.025, 0.05, 1.025, 1.05, 2.025]`` and the best total 2.05 (by hand)."""
    W = np.zeros((5, 2))
    W[3, 1] = 1.0
    args = (1.0, 1.0, FB, FF, FU, W, (4, 1))
    assert lobe_bound.knapsack_value(*args, 0.0) == 2.0
    assert lobe_bound.knapsack_value(*args, 0.1) == pytest.approx(2.05, abs=1e-15)


def test_a_zero_of_v_on_a_piece_end_leaves_no_empty_part():
    """A zero of ``v`` that rounds onto a piece's start (``v0`` a rounding error away from
    0) split the piece into an empty part and the rest: the empty part's ``rho`` was ``0/0``
    and made ``P`` and ``C`` of its run NaN (seen on the best gait found at ``f_fw = 0.7``,
    ``L = 10.1``). Two linear pieces on ``[1, 2]`` and ``[2, 4]``, ``v`` from ``-1e-17`` to 1
    and back to ``-1`` (the zero at ``1 + 1e-17`` rounds onto 1), ``u`` rising at ``1/4``
    then ``1/8``: every measure is finite and the sums are the exact ones."""
    from types import SimpleNamespace

    def piece(t0, t1, u0, u1, v0, v1):
        return SimpleNamespace(t0=t0, t1=t1, y0=(u0 - v0, u0 + v0, u0 - v0, u0 + v0),
                  y1=(u1 - v1, u1 + v1, u1 - v1, u1 + v1))  # fmt: skip

    ff = 0.5
    pieces = [piece(1.0, 2.0, 0.0, 0.25, -1e-17, 1.0), piece(2.0, 4.0, 0.25, 0.5, 1.0, -1.0)]
    assert lobe_bound._subpieces(pieces)[:, 1].tolist() == [2.0, 3.0, 4.0]  # no empty part
    runs = lobe_bound.run_measures(pieces, ff)
    assert all(np.isfinite(list(vars(r).values())).all() for r in runs), runs
    assert sorted(r.sign for r in runs) == [-1, 1]
    # rho = u' + f_fw: 3/4 on [1, 2], 5/8 on [2, 4]
    assert sum(r.P for r in runs) == pytest.approx(0.75 + 1.25, abs=1e-15)
    assert sum(r.tau for r in runs) == pytest.approx(3.0, abs=1e-15)
