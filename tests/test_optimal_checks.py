"""Independent checks of the optimal control (issue: STEP 3-5 and problem 2)."""

from fractions import Fraction

import numpy as np
import pytest
import sympy as sp
from direct import d_extrema, integral, merged_modes
from direct import simulate as simulate_exact_sym
from gaits import R, gait_segments, initial_velocities, make_point, points
from hypothesis import given
from hypothesis import strategies as st

from wormsym import numeric
from wormsym.derive import bounds, optimal
from wormsym.design import half_period_arcs, period_force, simulate_design
from wormsym.export import exact
from wormsym.model.params import GaitParameters, ParameterError
from wormsym.model.symbols import T1, L, T, Tmin, f_bw, f_fw, f_u, u1, v1
from wormsym.paper import checks
from wormsym.paper.second_problem import Constants, P_u_grid, optimal_pair
from wormsym.simulate import PiecewiseConstant, simulate
from wormsym.simulate.result import summary

fractions = st.integers(1, 15).map(lambda k: R(k, 16))


def _attainable_point(fbw, rho, eta, period, r1, ru, rv, rt, rl):
    p0 = make_point(fbw, rho, eta, period, r1, ru, rv, rt)
    lo, hi = p0["E_min"], p0["E_max"]
    return make_point(fbw, rho, eta, period, r1, ru, rv, rt, ell=lo + rl * (hi - lo))


attainable_points = st.builds(
    _attainable_point,
    fbw=st.sampled_from([R(1), R(2)]),
    rho=st.sampled_from([R(1, 10), R(1, 4), R(1, 2)]),
    eta=st.sampled_from([R(2), R(5)]),
    period=st.sampled_from([R(4), R(10)]),
    r1=fractions,
    ru=fractions,
    rv=fractions,
    rt=fractions,
    rl=fractions,
)


def _fr(x):
    return Fraction(int(x.p), int(x.q))


def _optimal_arcs(p):
    keys = ("T2", "T3", "H_end", "G_mid", "G_end", "I_end", "tau1", "tau2")
    keys += ("sigma_H", "sigma_I", "p_H", "p_I", "lambda_L")
    values = {k: _fr(p[k]) for k in keys}
    values["L_attainable"] = True
    prm = {
        "T": _fr(p[T]),
        "T1": _fr(p[T1]),
        "Tmin": _fr(p[Tmin]),
        "f_bw": _fr(p[f_bw]),
        "f_u": _fr(p[f_u]),
    }
    return half_period_arcs(values, prm, "optimal")


@given(attainable_points)
def test_complete_optimal_force_simulated(p):
    """(a) The complete optimal force: periodic orbit, E(T) = L, the mode sequence and
    switch times of the design, P_u as the formula says (float simulator, 1e-9)."""
    arcs = _optimal_arcs(p)
    force = period_force(arcs, _fr(p[T]))
    y0 = (0.0, 0.0, float(p[u1] - p[v1]), float(p[u1] + p[v1]))
    r = simulate((float(p[f_fw]), float(p[f_bw])), force, y0, periods=1)
    s = summary(r, float(p[T]))
    assert [m["case"] for m in s["modes"]] == [1, 2, 3, 4, 5, 6]
    t2, T2 = float(p[T1]), float(p["T2"])
    Th = float(p[T]) / 2
    np.testing.assert_allclose(
        s["switch_times"], [t2, t2 + T2, Th, Th + t2, Th + t2 + T2], rtol=1e-9
    )
    np.testing.assert_allclose(s["E"], float(p[L]), rtol=1e-9)
    np.testing.assert_allclose(s["W"] / (float(p[T]) * s["X"]), float(p["P_u"]), rtol=1e-9)
    assert s["period_error"] < 1e-9 * max(1.0, abs(float(p[u1])) * float(p[T]))
    np.testing.assert_allclose(s["t_dmin"], float(p["t_dmin"]), rtol=1e-9)
    np.testing.assert_allclose(s["t_dmax"], float(p["t_dmax"]), rtol=1e-9)


def test_complete_optimal_force_exact_route():
    """The same with exact rational arithmetic: E(T) = L exactly."""
    p = _attainable_point(R(1), R(1, 10), R(5), R(10), R(1, 2), R(1, 5), R(1, 2), R(1, 2), R(1, 3))
    arcs = [(sp.Rational(a), sp.Rational(b), sp.Rational(F)) for a, b, F in _optimal_arcs(p)]
    Th = p[T] / 2
    segs = [(a, b, F) for a, b, F in arcs] + [(a + Th, b + Th, -F) for a, b, F in arcs]
    pcs = simulate_exact_sym(segs, p[f_fw], p[f_bw], initial_velocities(p))
    assert [m for m, _ in merged_modes(pcs)] == [1, 2, 3, 4, 5, 6]
    (tlo, dlo), (thi, dhi) = d_extrema(pcs)
    assert sp.simplify(dhi - dlo - p[L]) == 0
    assert (tlo, thi) == (p["t_dmin"], p["t_dmax"])
    W = integral(pcs, lambda q: q.f * (q.w2 - q.w1) / 2)
    X = integral(pcs, lambda q: (q.w1 + q.w2) / 2)
    assert sp.simplify(W / (p[T] * X) - p["P_u"]) == 0


def _J_direct(edges, F, Tm):
    """int_0^Tm G - int_Tm^T2 G, G(Tm), G(T2) for G' = F piecewise constant on edges
    (G is linear on each piece: the trapezoid rule is exact)."""
    G = np.concatenate([[0.0], np.cumsum(F * np.diff(edges))])
    pieces = np.diff(edges) * (G[:-1] + G[1:]) / 2
    k = int(np.argmin(np.abs(edges - Tm)))
    assert edges[k] == pytest.approx(Tm, abs=1e-12)
    return pieces[:k].sum() - pieces[k:].sum(), G[k], G[-1]


@pytest.mark.parametrize("n", [240, 480])
def test_lp_reproduces_bang_bang(n):
    """(b) wormsym.paper.checks.lp_case2: case 2 discretised into n segments, solved as an LP
    with HiGHS. Its objective and constraints are recomputed here from the returned F;
    the LP's optimum cannot be below the continuous one (its forces are admissible) and
    is within one segment's weight above it; its F is bang-bang at tau1, Tmin + tau2."""
    p = make_point(R(1), R(1, 10), R(5), R(10), R(1, 2), R(1, 5), R(1, 2), R(1, 2))
    Tm, T2 = float(p[Tmin]), float(p["T2"])
    Gm, Ge = float(p["G_mid"]), float(p["G_end"])
    fbw, fu = float(p[f_bw]), float(p[f_u])
    lp = checks.lp_case2(Tm, T2, Gm, Ge, fbw, fu, n=n)
    assert lp.status == 0
    F, edges = lp.F, lp.edges
    assert len(F) == n and edges[0] == 0 and edges[-1] == pytest.approx(T2, rel=1e-15)
    assert np.all(F >= fbw - 1e-9) and np.all(F <= fu + 1e-9)
    J, G_Tm, G_T2 = _J_direct(edges, F, Tm)
    assert G_Tm == pytest.approx(Gm, rel=1e-9) and G_T2 == pytest.approx(Ge, rel=1e-9)
    assert lp.J == pytest.approx(J, rel=1e-9, abs=1e-9)
    op = optimal.derive()
    J_opt = float((op.J_Ga - op.J_Gb).subs(p.vals))
    assert J_opt - 1e-9 <= lp.J <= J_opt + (fu - fbw) * T2 * T2 / n
    dt = np.diff(edges)
    interior = np.sum((F > fbw + 1e-7) & (F < fu - 1e-7))
    assert interior <= 2  # at most one partial segment per phase: bang-bang
    on = edges[:-1][F > fu - 1e-7]
    tau1, tau2 = float(op.tau1.subs(p.vals)), float(op.tau2.subs(p.vals))
    assert abs(on.min() - tau1) <= 2 * dt.max()
    assert abs(on.max() + dt.max() - (Tm + tau2)) <= 2 * dt.max()


def test_brute_force_P_u_minimum():
    """(c) P_u over a fine grid of feasible (T1r, Tminr): its minimum is where
    optimal_pair (the closed-form Tmin per T1, refined in T1) says."""
    c = Constants(10.0, 1.0, 0.1, 5.0, 26.0)
    opt = optimal_pair(c, 0.2, 0.5)
    n = 601
    T1r = np.linspace(0, 1, n) * 0.998 + 0.001  # T1 > 0: the interval is open
    Tminr = np.linspace(0, 1, n)
    g = P_u_grid(c, T1r[:, None], Tminr[None, :], 0.2, 0.5)
    P = np.where(g["attainable"], g["P_u"], np.inf)
    i, j = np.unravel_index(np.argmin(P), P.shape)
    assert P[i, j] >= opt.P_u - 1e-12  # nothing on the grid beats the optimum
    assert P[i, j] - opt.P_u < 1e-3 * opt.P_u
    # both put the minimum at the small-T1 end, where P_u tends to the friction floor
    # f_fw/T (the gait becomes an inchworm: u1 + v1 -> 0, no block slides backward);
    # the valley is flat (P_u - floor ~ 0.004 T1r^2), so locations agree to ~1e-2
    assert T1r[i] < 0.02 and opt.T1r < 0.02
    assert opt.P_u == pytest.approx(0.1 / 10, rel=1e-9)


@given(st.lists(st.integers(0, 16), min_size=6, max_size=6))
def test_attainable_interval_brackets_random_H(ks):
    """Random admissible piecewise-constant H with the derived H(t1+T1): J_H lies in
    [J_H(f_u arc last), J_H(f_u arc first)]."""
    p = make_point(R(1), R(1, 4), R(3), R(10), R(1, 2), R(1, 4), R(1, 2), R(1, 2))
    from wormsym.derive.optimal import attainable, p_arc

    at = attainable()
    lo = at.J_H_of_p.subs(p.vals).subs(p_arc, p[T1] - p["sigma_H"])
    hi = at.J_H_of_p.subs(p.vals).subs(p_arc, 0)
    fbw, fu, T1v, Hend = p[f_bw], p[f_u], p[T1], p["H_end"]
    mean = Hend / T1v
    dev = [R(k - 8, 8) for k in ks]
    dev = [d - sum(dev) / 6 for d in dev]
    scale = min(mean - fbw, fu - mean) / max(max(abs(d) for d in dev), R(1))
    Fs = [mean + scale * d for d in dev]
    assert all(fbw <= F <= fu for F in Fs)
    h = T1v / 6
    J, H = 0, 0
    for F in Fs:
        J += H * h + F * h * h / 2
        H += F * h
    assert H == Hend and lo <= J <= hi
    # the ends themselves, by direct integration of one f_u arc first or last
    sH = p["sigma_H"]
    for arcs, want in (([(sH, fu), (T1v - sH, fbw)], hi), ([(T1v - sH, fbw), (sH, fu)], lo)):
        J, H = 0, 0
        for length, F in arcs:
            J += H * length + F * length * length / 2
            H += F * length
        assert H == Hend and J == want


def test_problem2_V_claim():
    """V increases with T1 at fixed u1, but T1 = T rho/(1+rho) is infeasible; over the
    feasible set V <= T beta f_u/(4 alpha), reached for every feasible T1 (simulated)."""
    p2 = optimal.problem2()
    vals = {f_bw: R(1), f_fw: R(1, 10), f_u: R(5), T: R(10)}
    with pytest.raises(ParameterError, match="eqn_bound_final_T1"):
        exact.evaluate(
            GaitParameters(T=10, f_bw=1, f_fw="1/10", f_u=5, L=10, T1="10/11", u1=5, v1=-10, Tmin=2)
        )
    V_max = float(p2.V_max.subs(vals))
    for T1r in (R(1, 4), R(3, 4)):
        v = dict(vals)
        v[T1] = bounds.feasible_intervals(v)["T1"][1] * T1r
        v[u1] = bounds.feasible_intervals(v)["u1"][1]
        iv = bounds.feasible_intervals(v)
        v[v1] = sum(iv["v1"]) / 2
        v[Tmin] = iv["Tmin"][0]
        assert iv["Tmin"][0] == iv["Tmin"][1]  # u1 at its upper bound pins Tmin
        v[L] = 10
        pt = make_point(R(1), R(1, 10), R(5), R(10), T1r, R(1), R(1, 2), R(0))
        segs = gait_segments(pt)
        pcs = simulate_exact_sym(segs, pt[f_fw], pt[f_bw], initial_velocities(pt))
        X = integral(pcs, lambda q: (q.w1 + q.w2) / 2)
        assert X / pt[T] == p2.V_max.subs(vals)
    assert V_max == pytest.approx(10 * 5 * 0.45 / (4 * 0.55), rel=1e-15)


def test_energy_floor_is_tight_and_respected():
    """An inchworm gait (F in (f_fw, f_bw]) reaches D/X = 2 f_fw; the paper's optimal
    gaits stay above it."""
    fr = (0.1, 1.0)
    # f = 0.8 (block 2 slides, block 1 sticks), then 0 until block 2 stops, mirrored
    # block 2: accelerates at 0.7 for 1 s (v = 0.7), decelerates at 0.1 for 7 s
    force = PiecewiseConstant((0, 1, 8, 9, 16), (0.8, 0.0, -0.8, 0.0), periodic=True)
    r = simulate(fr, force, (0, 0, 0, 0), periods=3)
    D, X = r.dissipation, r.com_distance
    assert D / X == pytest.approx(2 * 0.1, rel=1e-12)
    assert all(m["regime"] in ("0+", "00", "+0") for m in r.modes())
    floor = optimal.problem2().P_u_floor
    p = _attainable_point(R(1), R(1, 10), R(5), R(10), R(1, 2), R(1, 5), R(1, 2), R(1, 2), R(1, 2))
    assert p["P_u"] > floor.subs(p.vals)


def test_Tmin_opt_minimises_simulated_P_u():
    """Brute force on the simulator: the complete optimal force (bang-bang G, H and I
    meeting E(T) = L) simulated at 41 Tmin inside the feasible interval; the simulated
    W / (T X) is smallest at the grid point nearest the reported Tmin_opt (exact and
    float evaluators), and the vertex of a parabola fitted to the simulated values is
    Tmin_opt."""
    base = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, T1=4 / 33, u1=2.6, v1=-3.25)
    lo, hi = float(numeric.Tmin_lo(**base)), float(numeric.Tmin_hi(**base))
    grid = np.linspace(lo, hi, 43)[1:-1]  # 41 interior points, step (hi - lo) / 42
    E_lo = max(float(numeric.E_min(**base, Tmin=x)) for x in grid)
    E_hi = min(float(numeric.E_max(**base, Tmin=x)) for x in grid)
    assert E_lo < E_hi  # one L attainable on the whole grid
    L = 0.5 * (E_lo + E_hi)
    P = []
    for x in grid:
        _, r = simulate_design({**base, "L": L, "Tmin": x}, "optimal")
        s = summary(r, base["T"])
        np.testing.assert_allclose(s["E"], L, rtol=1e-9)
        P.append(s["W"] / (base["T"] * s["X"]))
    P = np.array(P)
    point = GaitParameters(**base, L=L, Tmin=float(grid[20]))
    for claimed in (float(exact.evaluate(point)["Tmin_opt"]), float(numeric.Tmin_opt(**base))):
        assert lo < claimed < hi
        assert abs(grid[int(np.argmin(P))] - claimed) <= (hi - lo) / 42 / 2 + 1e-12
        a, b, _ = np.polyfit(grid, P, 2)
        assert a > 0 and abs(-b / (2 * a) - claimed) < 1e-6 * base["T"]


@given(points)
def test_attainable_ends_by_simulation(p):
    """E_min and E_max are the excursions of the extreme placements of the f_u arcs of H
    and I (H's first and I's last give E_min, the reverse E_max), built here from
    H(t1+T1) and I(t3+T3) with the bang-bang G, and simulated (float route, 1e-9)."""
    f = {k: _fr(p[k]) for k in ("H_end", "I_end", "T2", "T3", "tau1", "tau2")}
    fbw, fu, T1v, Tm, Tv = (_fr(p[k]) for k in (f_bw, f_u, T1, Tmin, T))
    sH = (f["H_end"] - fbw * T1v) / (fu - fbw)
    sI = (f["I_end"] - fbw * f["T3"]) / (fu - fbw)
    t2, t3 = T1v, T1v + f["T2"]
    G = [(t2, t2 + f["tau1"], fbw), (t2 + f["tau1"], t2 + Tm + f["tau2"], fu)]
    G.append((t2 + Tm + f["tau2"], t3, fbw))

    def one_arc(start, length, sigma, first):
        if first:
            return [(start, start + sigma, fu), (start + sigma, start + length, fbw)]
        return [(start, start + length - sigma, fbw), (start + length - sigma, start + length, fu)]

    y0 = (0.0, 0.0, float(p[u1] - p[v1]), float(p[u1] + p[v1]))
    for h_first, want in ((True, "E_min"), (False, "E_max")):
        arcs = one_arc(0, T1v, sH, h_first) + G + one_arc(t3, f["T3"], sI, not h_first)
        force = period_force([a for a in arcs if a[1] > a[0]], Tv)
        r = simulate((float(p[f_fw]), float(p[f_bw])), force, y0, periods=1)
        s = summary(r, float(Tv))
        assert [m["case"] for m in s["modes"]] == [1, 2, 3, 4, 5, 6]
        np.testing.assert_allclose(s["E"], float(p[want]), rtol=1e-9)
