"""The design pipeline (:mod:`wormsym.design`) at points the package itself accepts.

A report said the class formula ``P_u`` undercuts the friction floor ``f_fw/T`` (proved
for every periodic gait) at points the package accepts. The points are drawn here as a
user of the package would: inside the intervals that the generated evaluators return,
feasibility and ``E_min <= L <= E_max`` decided by :mod:`wormsym.numeric`, then built
and simulated by :func:`wormsym.design.simulate_gait` (what ``wormsym simulate`` and
``wormsym.optimize.paper_class`` run). The expected values come from the simulator,
never from the formulas; the floor comes from the proof (``wormsym.optimize.bounds``).
The undercut exists only where ``L`` is *not* attainable, where ``P_u`` is the value of
no gait (register ``unlabelled:STEP5_attainability``; ``test_unattainable_P_u_undercuts``).
"""

from fractions import Fraction

import numpy as np
import pytest
import sympy as sp
from direct import d_extrema, integral, merged_modes
from direct import simulate as simulate_exact_sym
from gaits import (
    R,
    _attainable_point,
    _fr,
    initial_velocities,
    points,
)
from hypothesis import given
from hypothesis import strategies as st

from wormsym import numeric
from wormsym.design import (
    EXAMPLE_POINT,
    EvaluationOptions,
    half_period_arcs,
    period_force,
    simulate_design,
    simulate_gait,
)
from wormsym.export import exact
from wormsym.model.params import GaitParameters, ParameterError
from wormsym.model.symbols import T1, L, T, Tmin, f_bw, f_fw, f_u, u1, v1
from wormsym.simulate import simulate
from wormsym.simulate.result import summary

#: relative positions strictly inside each interval (a point on a closed bound is
#: feasible, but the float band of 1e-12 there is not what is tested here)
ratios = st.floats(1e-3, 1 - 1e-3)


def _place(T, fb, ff, fu, r1, ru, rv, rt, rl):
    """A point from relative positions in the intervals the package's evaluators give."""
    c = dict(T=T, f_bw=fb, f_fw=ff, f_u=fu, L=1.0)
    T1 = r1 * float(numeric.T1_hi(**c))
    lo, hi = float(numeric.u1_lo(**c, T1=T1)), float(numeric.u1_hi(**c, T1=T1))
    u1 = lo + ru * (hi - lo)
    lo, hi = float(numeric.v1_lo(**c, T1=T1, u1=u1)), float(numeric.v1_hi(**c, T1=T1, u1=u1))
    v1 = lo + rv * (hi - lo)
    lo, hi = float(numeric.Tmin_lo(**c, T1=T1, u1=u1)), float(numeric.Tmin_hi(**c, T1=T1, u1=u1))
    Tmin = lo + rt * (hi - lo)
    q = dict(c, T1=T1, u1=u1, v1=v1, Tmin=Tmin)
    El, Eh = float(numeric.E_min(**q)), float(numeric.E_max(**q))
    q["L"] = El + rl * (Eh - El)
    return q


@given(
    T=st.sampled_from([1.0, 10.0, 37.5]),
    fb=st.sampled_from([0.5, 1.0, 3.0]),
    rho=st.floats(0.02, 0.95),
    eta=st.floats(1.05, 12.0),
    r1=ratios,
    ru=ratios,
    rv=ratios,
    rt=ratios,
    rl=st.sampled_from([0.0, 1.0]) | ratios,
)
def test_accepted_points_P_u_is_simulated_and_above_floor(T, fb, rho, eta, r1, ru, rv, rt, rl):
    """At a point the package accepts with L attainable: the package's P_u is at least
    the floor f_fw/T, equals the simulated P_u of the design gait (1e-9 relative), and
    the simulated gait runs the derived mode sequence 1-6 with the derived durations."""
    ff, fu = rho * fb, eta * fb
    q = _place(T, fb, ff, fu, r1, ru, rv, rt, rl)
    try:
        vals = numeric.evaluate_point(**q)  # the package's feasibility decision
    except ParameterError:
        return  # a point the package refuses is not a claim of the package
    if not vals["L_attainable"]:
        return
    floor = ff / T
    assert vals["P_u_floor"] == pytest.approx(floor, rel=1e-12)
    assert vals["P_u"] >= floor * (1 - 1e-12)
    run = simulate_gait({k: Fraction(v) for k, v in q.items()}, "optimal", evaluation=FLOAT)
    assert run.meets_L
    s = run.summary()
    assert s["P_u"] == pytest.approx(vals["P_u"], rel=1e-9)
    assert s["E"] == pytest.approx(q["L"], rel=1e-9)
    assert s["period_error"] <= 1e-9 * max(1.0, abs(q["u1"]) + abs(q["v1"]))
    # the cases of TABLE I (a block held exactly at its threshold, as by an f_bw arc at
    # the start of case 3 or 6, moves as in the case: zero velocity, zero acceleration)
    assert [m["case"] for m in s["modes"]] == [1, 2, 3, 4, 5, 6]
    t2, t3, Th = q["T1"], q["T1"] + vals["T2"], T / 2
    np.testing.assert_allclose(s["switch_times"], [t2, t3, Th, Th + t2, Th + t3], rtol=1e-9)


#: the minimal reproducer of the report (exact rationals): STEP 4 feasible, L below E_min
#: the numeric evaluators' values (floats, checked)
FLOAT = EvaluationOptions("float")


def test_simulate_gait_takes_one_route_and_its_evaluation_options():
    """``route`` picks the simulator, ``evaluation`` the arithmetic of the values: two words."""
    import inspect

    assert len(inspect.signature(simulate_gait).parameters) <= 8
    a = simulate_gait(EXAMPLE_POINT)  # rational values, the event-driven route in doubles
    b = simulate_gait(EXAMPLE_POINT, evaluation=FLOAT, route="ivp", rtol=1e-11)
    assert a.result.route == "double" and b.result.route == "ivp"
    assert isinstance(a.values["T2"], Fraction) and b.values["T2"] == pytest.approx(
        float(a.values["T2"]), rel=1e-12
    )
    assert b.summary()["X"] == pytest.approx(a.summary()["X"], rel=1e-8)
    for old in ("exact", "float", "rational"):  # former spellings; rational is N-block only
        with pytest.raises(ParameterError, match="route must be 'double' or 'ivp'"):
            simulate_gait(EXAMPLE_POINT, route=old)
    with pytest.raises(ParameterError, match="check=False needs rational arithmetic"):
        simulate_gait(EXAMPLE_POINT, evaluation=EvaluationOptions("float", check=False))


REPRO = dict(
    T=Fraction(10),
    f_bw=Fraction(1),
    f_fw=Fraction(1, 10),
    f_u=Fraction(5),
    L=Fraction(20),
    T1=Fraction(1, 3),
    u1=Fraction(5),
    v1=Fraction(-6),
    Tmin=Fraction(2),
)


def test_unattainable_P_u_undercuts():
    """Where L is outside [E_min, E_max] the formula's W_T is negative: no periodic gait
    has that work (the actuator work of a period is the friction dissipation, >= 0), and
    the gait the package builds there (constant H and I) has another excursion and a
    P_u above the floor, measured by the exact simulator."""
    vals = numeric.evaluate_point(**REPRO)
    assert not vals["L_attainable"]
    assert vals["E_min"] > float(REPRO["L"])
    assert vals["W_T"] < 0 and vals["P_u"] < 0 < vals["P_u_floor"]
    run = simulate_gait(REPRO, "optimal", route="double", evaluation=FLOAT)
    s = run.summary()
    assert not run.meets_L and s["E"] > float(REPRO["L"])
    assert s["W"] > 0  # the work of a simulated period: its dissipation
    assert s["P_u"] >= float(REPRO["f_fw"] / REPRO["T"])


fractions = st.integers(1, 15).map(lambda k: R(k, 16))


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


@pytest.mark.slow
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
    claims = (numeric.evaluate_exact(point.as_dict())["Tmin_opt"], numeric.Tmin_opt(**base))
    for claimed in map(float, claims):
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


# --- a degenerate attainable band (E_min = E_max) --------------------------------------
#
# sigma_H = -(2 T1 f_bw + u1 + v1)/(f_u - f_bw) and sigma_I = -(u1 + v1)/(f_u - f_bw) (the
# f_u arcs of H and I). On the feasible set v1 <= v1_hi = -2 T1 f_bw - u1, so u1 + v1 < 0:
# sigma_I = 0 never happens. sigma_I = T3 is v1 = -(f_u - f_bw) T3 - u1 (a v1_lo term);
# sigma_H = T1 is v1 = -T1 (f_bw + f_u) - u1 (the other v1_lo term); sigma_H = 0 is
# v1 = v1_hi. Both sigma_I = T3 and sigma_H = T1 hold where the two v1_lo terms meet:
# T1 (f_bw + f_u) = (f_u - f_bw) T3, i.e. T1 = (f_u - f_bw) T f_fw / (2 f_u (f_bw + f_fw)),
# below T1_hi = (f_u - f_bw) T f_fw / ((f_bw + f_fw)(f_bw + f_u)): feasible. sigma_H = 0
# with sigma_I = T3 needs v1_hi = v1_lo, i.e. T1 = T1_hi, which the open bound refuses.
# With T = 10, f_bw = 2, f_fw = 1, f_u = 4: T1 = 2*10*1/(2*4*3) = 5/6, v1 = -5 - u1; u1 = 3
# and Tmin = 1 lie inside [25/12, 15/4] and [41/48, 59/48]. H and I are then f_u on all
# of case 1 and case 3 (whatever lambda), and the excursion of that force is the one
# value of the band: L = 5627/144, checked below by the exact simulator (tests/direct.py).
DEGENERATE = dict(
    T=Fraction(10),
    f_bw=Fraction(2),
    f_fw=Fraction(1),
    f_u=Fraction(4),
    L=Fraction(5627, 144),
    T1=Fraction(5, 6),
    u1=Fraction(3),
    v1=Fraction(-8),
    Tmin=Fraction(1),
)


def _exact_excursion(run_arcs, q):
    """``(E, modes)`` of the force built from ``run_arcs``, simulated in exact arithmetic."""
    arcs = [(sp.Rational(a), sp.Rational(b), sp.Rational(F)) for a, b, F in run_arcs]
    Th = sp.Rational(q["T"]) / 2
    segs = arcs + [(a + Th, b + Th, -F) for a, b, F in arcs]
    w0 = (sp.Rational(q["u1"] - q["v1"]), sp.Rational(q["u1"] + q["v1"]))
    pcs = simulate_exact_sym(segs, sp.Rational(q["f_fw"]), sp.Rational(q["f_bw"]), w0)
    (_, dlo), (_, dhi) = d_extrema(pcs)
    return sp.nsimplify(dhi - dlo), [m for m, _ in merged_modes(pcs)]


def test_degenerate_band_point_is_accepted_and_meets_L_exactly():
    """E_min = E_max = L: accepted by every route, p_H = p_I = 0 (the arcs at the start
    of their pieces), and the built force simulated exactly has E(T) = L exactly."""
    q = DEGENERATE
    k = q["f_u"] - q["f_bw"]
    assert q["T1"] == k * q["T"] * q["f_fw"] / (2 * q["f_u"] * (q["f_bw"] + q["f_fw"]))
    assert q["v1"] == -q["T1"] * (q["f_bw"] + q["f_u"]) - q["u1"]
    num = numeric.evaluate_point(**q)
    ex = numeric.evaluate_exact(GaitParameters(**q).as_dict())
    der = exact.evaluate(GaitParameters(**q), strict=True)
    for vals in (num, ex, der):
        assert vals["L_attainable"] is True
        assert (vals["p_H"], vals["p_I"], vals["lambda_L"]) == (0, 0, 0)
    assert ex["sigma_H"] == q["T1"] and ex["sigma_I"] == ex["T3"]
    run = simulate_gait(q, "optimal")
    assert run.meets_L
    # case 1 and case 3 are f_u throughout (the f_u arcs fill their pieces)
    T3 = q["T"] / 2 - q["T1"] - Fraction(5, 3)  # T2 = T (f_bw - f_fw)/(2 (f_bw + f_fw))
    assert run.arcs[0] == (0, q["T1"], q["f_u"])
    assert run.arcs[-1] == (q["T"] / 2 - T3, q["T"] / 2, q["f_u"])
    E, modes = _exact_excursion(run.arcs, q)
    assert modes == [1, 2, 3, 4, 5, 6]
    assert E == sp.Rational(5627, 144)  # = L, exactly
    # the float evaluators (inputs rounded: the band has a width of rounding, lambda_L is
    # far outside [0, 1] and clipped by the design): the force is within rounding of it
    run = simulate_gait(q, "optimal", evaluation=FLOAT)
    E, modes = _exact_excursion(run.arcs, q)
    assert modes == [1, 2, 3, 4, 5, 6]
    assert abs(E - sp.Rational(5627, 144)) < sp.Rational(1, 10**12) * 40
    s = summary(run.result, float(q["T"]))
    np.testing.assert_allclose(s["E"], float(q["L"]), rtol=1e-12)


def test_degenerate_band_float_inputs_give_finite_arcs():
    """The same point in floats (not exactly degenerate after rounding): finite p_H, p_I;
    the band has a width of rounding and L is within FEAS_REL of it, so lambda_L (and
    the formula p_H = lambda_L (T1 - sigma_H)) is far outside its range; the design clips
    lambda_L to [0, 1] and the simulated excursion is L."""
    q = {k: float(v) for k, v in DEGENERATE.items()}
    vals = numeric.evaluate_point(**q)
    assert vals["L_attainable"]
    for key in ("p_H", "p_I", "lambda_L"):
        assert np.isfinite(vals[key]), key
    assert abs(vals["lambda_L"]) > 1e6  # the extrapolation the design must not take
    _, r = simulate_design(q, "optimal")
    np.testing.assert_allclose(summary(r, q["T"])["E"], q["L"], rtol=1e-9)


def test_degenerate_band_neighbour_unchanged():
    """v1 moved 1/10 inside its interval: the band has width, p_H and p_I are the
    derivation's (unguarded) quotients, and the exact simulation meets L exactly."""
    from wormsym.derive.optimal import attainable
    from wormsym.export.exact import exact_values

    q = dict(DEGENERATE, v1=Fraction(-79, 10))
    e = numeric.evaluate_exact(GaitParameters(**q).as_dict())
    assert e["E_min"] < e["E_max"]
    q["L"] = (e["E_min"] + e["E_max"]) / 2
    e = numeric.evaluate_exact(GaitParameters(**q).as_dict())
    at = attainable()
    sub = exact_values(GaitParameters(**q))
    for key, expr in (("p_H", at.p_H), ("p_I", at.p_I), ("lambda_L", at.lam)):
        want = sp.Rational(expr.xreplace(sub))
        assert e[key] == Fraction(int(want.p), int(want.q)), key
    assert e["lambda_L"] == Fraction(1, 2)
    run = simulate_gait(q, "optimal")
    E, modes = _exact_excursion(run.arcs, q)
    assert modes == [1, 2, 3, 4, 5, 6]
    assert E == sp.Rational(q["L"].numerator, q["L"].denominator)


def test_degenerate_band_other_end_is_refused_by_the_T1_bound():
    """sigma_H = 0 with sigma_I = T3 needs v1_lo = v1_hi, i.e. T1 = T1_hi (comment above):
    the open bound of eqn_bound_final_T1 refuses it, in both routes, with that label."""
    from wormsym.model.labels import BOUND_LABEL

    q = dict(DEGENERATE)
    k = q["f_u"] - q["f_bw"]
    q["T1"] = k * q["T"] * q["f_fw"] / ((q["f_bw"] + q["f_fw"]) * (q["f_bw"] + q["f_u"]))
    q["v1"] = -2 * q["T1"] * q["f_bw"] - q["u1"]  # v1_hi: sigma_H = 0
    assert q["T1"] == Fraction(10, 9)
    T3 = (q["T"] * q["f_fw"] - q["T1"] * (q["f_bw"] + q["f_fw"])) / (q["f_bw"] + q["f_fw"])
    assert -(q["u1"] + q["v1"]) / k == T3  # sigma_I = T3: the band would be one value
    want = f"{BOUND_LABEL['T1']} is violated"
    with pytest.raises(ParameterError) as err:
        numeric.evaluate_exact(GaitParameters(**q).as_dict())
    assert str(err.value).startswith(want), str(err.value)
    with pytest.raises(ParameterError) as err:
        numeric.evaluate_point(**q)
    assert str(err.value).startswith(want), str(err.value)


def test_paper_model_file_is_up_to_date():
    """The built-in ``paper`` model file is the pipeline's text (regenerate with
    ``design.write_paper_model()``), and it is the optimal gait it says it is: the force
    over one period is the one :func:`build_gait` builds, exactly."""
    from wormsym.design import EXAMPLE_POINT, PAPER_MODEL_FILE, build_gait, paper_model_source
    from wormsym.model.crawler import MODEL_DIR, paper_model

    assert (MODEL_DIR / PAPER_MODEL_FILE).read_text() == paper_model_source()
    m = paper_model()
    f = build_gait(EXAMPLE_POINT, "optimal").force_exact
    (act,) = m.actuators
    assert [v for _, v in act.segments] == [Fraction(v) for v in f.values]
    assert sum(d for d, _ in act.segments) == m.period == Fraction(EXAMPLE_POINT.T)
    u1, v1 = Fraction(EXAMPLE_POINT.u1), Fraction(EXAMPLE_POINT.v1)
    assert m.v0 == (u1 - v1, u1 + v1) and m.x0 == (0, 0)
