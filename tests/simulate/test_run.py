"""The simulator: physics checks, agreement with the derived formulas, ODE cross-check."""

import math

import numpy as np
import pytest
import sympy as sp
from gaits import integrals_of_force, points
from hypothesis import given
from hypothesis import strategies as st

from wormsym.derive import excursion, performance
from wormsym.design import half_period_arcs, period_force
from wormsym.model.params import Friction, ParameterError
from wormsym.model.symbols import JH, JI, T1, JGa, JGb, L, T, Tmin, f_bw, f_fw, f_u, u1, v1
from wormsym.simulate import PiecewiseConstant, Profile, periodic_orbit, simulate
from wormsym.simulate.result import summary

REL = 1e-9


def _values(p):
    return {k: p[k] for k in ("T2", "T3", "H_end", "G_mid", "G_end", "I_end", "tau1", "tau2")}


def _params(p):
    return {"T": p[T], "T1": p[T1], "Tmin": p[Tmin], "f_bw": p[f_bw], "f_u": p[f_u]}


def _run(p, kind, method="exact"):
    """The package's one pipeline (design.simulate_gait) with the point's exact values."""
    from fractions import Fraction

    from wormsym.design import simulate_gait
    from wormsym.model.params import GaitParameters

    vals = {k: Fraction(int(v.p), int(v.q)) for k, v in _values(p).items()}
    vals["L_attainable"] = False  # the constant H and I of the derived boundary values
    names = {"T": T, "f_bw": f_bw, "f_fw": f_fw, "f_u": f_u, "L": L}
    names.update({"T1": T1, "u1": u1, "v1": v1, "Tmin": Tmin})
    gp = GaitParameters(**{k: Fraction(int(p[s].p), int(p[s].q)) for k, s in names.items()})
    run = simulate_gait(gp, kind, method=method, values=vals)
    # the pipeline's force is the documented one: the arcs, mirrored with f(t + T/2) = -f(t)
    prm = {k: Fraction(int(v.p), int(v.q)) for k, v in _params(p).items()}
    assert run.force == period_force(half_period_arcs(vals, prm, kind), prm["T"])
    return run.result, run.arcs


def _J_from_arcs(p, arcs):
    from direct import t as ts

    segs = [(sp.Rational(a), sp.Rational(b), sp.Rational(F) + 0 * ts) for a, b, F in arcs]
    j = integrals_of_force(p, segs)
    return {JH: j["J_H"], JGa: j["J_Ga"], JGb: j["J_Gb"], JI: j["J_I"]}


@given(points, st.sampled_from(["constant", "optimal"]))
def test_simulator_reproduces_the_derived_gait(p, kind):
    """Modes 1-6 with durations T1, T2, T3; periodic (d, v, u); X, V, W, E(T) of the
    derived formulas; work = dissipation -- all to 1e-9 relative."""
    r, arcs = _run(p, kind)
    s = summary(r, float(p[T]))
    modes = [m for m in s["modes"]]
    assert [m["case"] for m in modes] == [1, 2, 3, 4, 5, 6]
    want = [float(p[T1]), float(p["T2"]), float(p["T3"])] * 2
    got = [m["end"] - m["start"] for m in modes]
    np.testing.assert_allclose(got, want, rtol=REL, atol=REL * float(p[T]))
    scale = max(abs(float(p[u1])), abs(float(p[v1])), 1.0) * float(p[T])
    assert s["period_error"] <= REL * scale
    pf = performance.derive()
    np.testing.assert_allclose(s["X"], float(pf.X.subs(p.vals)), rtol=REL)
    np.testing.assert_allclose(s["V"], float(pf.V.subs(p.vals)), rtol=REL)
    J = _J_from_arcs(p, arcs)
    W_formula = float(pf.W_T.subs(p.vals).subs(J))
    np.testing.assert_allclose(s["W"], W_formula, rtol=REL, atol=REL * scale)
    E_formula = float(excursion.derive().E.subs(p.vals).subs(J))
    np.testing.assert_allclose(s["E"], E_formula, rtol=REL)
    np.testing.assert_allclose(s["actuator_work"], s["dissipation"], rtol=REL, atol=REL * scale)
    np.testing.assert_allclose(s["t_dmin"], float(p[T1] + p[Tmin]), rtol=REL)


segments = st.lists(st.tuples(st.floats(0.05, 1.0), st.floats(-3.0, 3.0)), min_size=1, max_size=8)


@given(segments, st.floats(-2, 2), st.floats(-2, 2))
def test_exact_and_ivp_agree(segs, w1, w2):
    """Random piecewise-constant profiles (sticking included, friction band [-1, 0.5])."""
    breaks = np.concatenate([[0.0], np.cumsum([d for d, _ in segs])])
    force = PiecewiseConstant(tuple(breaks), tuple(v for _, v in segs))
    fr = (0.5, 1.0)
    r1 = simulate(fr, force, (0, 0, w1, w2), t_span=(0, breaks[-1]))
    r2 = simulate(
        fr, force, (0, 0, w1, w2), t_span=(0, breaks[-1]), method="ivp", rtol=1e-11, atol=1e-13
    )
    ts = np.linspace(0, breaks[-1], 37)
    a, b = r1.sample(ts), r2.sample(ts)
    for k in ("x1", "x2", "x1dot", "x2dot"):
        np.testing.assert_allclose(a[k], b[k], atol=1e-7)
    np.testing.assert_allclose(r1.actuator_work, r2.actuator_work, atol=1e-7)
    np.testing.assert_allclose(r1.dissipation, r2.dissipation, atol=1e-7)
    # energy: work in = dissipation + kinetic energy change (both routes)
    for r in (r1, r2):
        np.testing.assert_allclose(
            r.actuator_work, r.dissipation + r.kinetic_energy_change, atol=1e-7
        )


def test_static_friction_band():
    fr = (0.5, 1.0)
    # block 1 is pushed with -f: f = 0.9 -> push -0.9 within [-1, 0.5]: stays; block 2 gets
    # +0.9 > 0.5: breaks away forward
    r = simulate(fr, PiecewiseConstant((0, 1), (0.9,)), (0, 0, 0, 0), t_span=(0, 1))
    x1, x2, w1, w2 = r.final_state
    assert (x1, w1) == (0.0, 0.0)
    assert w2 == pytest.approx(0.4) and x2 == pytest.approx(0.2)
    # exactly at the threshold: sticks
    r = simulate(fr, PiecewiseConstant((0, 1), (0.5,)), (0, 0, 0, 0), t_span=(0, 1))
    assert r.final_state == (0.0, 0.0, 0.0, 0.0)
    assert r.modes()[0]["regime"] == "00"
    # f = -1.2: block 1 gets +1.2 > 0.5 -> forward; block 2 gets -1.2 < -1 -> backward
    r = simulate(fr, PiecewiseConstant((0, 1), (-1.2,)), (0, 0, 0, 0), t_span=(0, 1))
    assert r.modes()[0]["regime"] == "+-"
    assert r.final_state[2] == pytest.approx(0.7) and r.final_state[3] == pytest.approx(-0.2)


def test_block_stops_and_sticks():
    """A sliding block decelerates to rest and stays there when the push is in the band."""
    fr = (0.5, 1.0)
    r = simulate(fr, PiecewiseConstant((0, 3), (0.2,)), (0, 0, 1.0, 0.0), t_span=(0, 3))
    # block 1: push -0.2, friction -0.5 -> a = -0.7, stops at t = 1/0.7, then sticks
    assert r.switch_times()[0] == pytest.approx(1 / 0.7, rel=1e-15)
    assert r.final_state[2] == 0.0
    assert r.final_state[0] == pytest.approx(0.5 / 0.7, rel=1e-14)


def test_ivp_handles_smooth_force():
    fr = (0.1, 1.0)
    prof = Profile(lambda t: 3 * math.sin(2 * math.pi * t / 4), period=4.0)
    r = simulate(fr, prof, (0, 0, 0, 0), t_span=(0, 8), method="ivp")
    np.testing.assert_allclose(r.actuator_work, r.dissipation + r.kinetic_energy_change, rtol=1e-8)
    assert r.com_distance > 0  # the asymmetric friction drives it forward


@given(points)
def test_periodic_orbit_recovers_gait_velocities(p):
    """Shooting from a distant guess finds the orbit; it has the derived V."""
    r, arcs = _run(p, "constant")
    force = period_force(arcs, sp.Rational(p[T]))
    fr = (float(p[f_fw]), float(p[f_bw]))
    po = periodic_orbit(fr, force, guess=(1.0, 1.0))
    assert po.residual < 1e-9
    pf = performance.derive()
    np.testing.assert_allclose(po.V, float(pf.V.subs(p.vals)), rtol=1e-9)
    np.testing.assert_allclose(po.work_per_period, r.actuator_work, rtol=1e-8, atol=1e-9)
    assert abs(po.d_drift) < 1e-8


def test_periodic_orbit_needs_periodic_force():
    with pytest.raises(ParameterError, match="periodic"):
        periodic_orbit((0.1, 1.0), PiecewiseConstant((0, 1), (1.0,)))


@pytest.mark.parametrize(
    "kwargs, msg",
    [
        (dict(friction=(0.0, 1.0)), "f_fw > 0"),
        (dict(friction=(2.0, 1.0)), "f_bw >= f_fw"),
        (dict(friction=(0.1, 1.0, -1.0, 1.0)), "m1 > 0"),
        (dict(t_span=(1.0, 1.0)), "empty"),
        (dict(t_span=(0.0, math.inf)), "finite"),
        (dict(y0=(0, 0, math.nan, 0)), "finite"),
        (dict(force=lambda t: math.nan, method="ivp"), "not finite"),
        (dict(method="rk4"), "method"),
        (dict(force=lambda t: 1.0), "PiecewiseConstant"),
    ],
)
def test_bad_input(kwargs, msg):
    args = dict(
        friction=(0.1, 1.0),
        force=PiecewiseConstant((0, 1), (2.0,)),
        y0=(0, 0, 0, 0),
        t_span=(0.0, 1.0),
    )
    args.update(kwargs)
    with pytest.raises(ParameterError, match=msg):
        simulate(**args)


def test_force_validation():
    with pytest.raises(ParameterError, match="finite"):
        PiecewiseConstant((0, 1), (math.inf,))
    with pytest.raises(ParameterError, match="increasing"):
        PiecewiseConstant((0, 1, 1), (1.0, 2.0))
    with pytest.raises(ParameterError, match="n\\+1 breaks"):
        PiecewiseConstant((0, 1), (1.0, 2.0))
    assert isinstance(Friction(0.1, 1), Friction)


# -- the ODE route on every gait wormsym builds (issue 10, item 2) -------------------------

#: The README's example point (optimal design, L attainable).
README_POINT = dict(
    T=10, f_bw=1, f_fw="1/10", f_u=5, L=28, T1="10/33", u1="15/4", v1="-655/132", Tmin="459/220"
)
IVP_TOL = 1e-7


def _assert_routes_agree(r_exact, r_ivp, T):
    """X, V, E, work (signed and positive), dissipation and switch times within 1e-7."""
    a, b = summary(r_exact, T), summary(r_ivp, T)
    for k in ("X", "V", "E", "W", "actuator_work", "actuator_work_positive", "dissipation"):
        assert abs(a[k] - b[k]) <= IVP_TOL * max(1.0, abs(a[k])), (k, a[k], b[k])
    sa, sb = a["switch_times"], b["switch_times"]
    assert len(sa) == len(sb), (sa, sb)
    np.testing.assert_allclose(sb, sa, rtol=0, atol=IVP_TOL)
    assert [m["case"] for m in a["modes"]] == [m["case"] for m in b["modes"]]


@pytest.mark.parametrize("kind", ["optimal", "constant"])
def test_ivp_matches_exact_at_the_readme_point(kind):
    from wormsym.design import simulate_design

    _, r1 = simulate_design(README_POINT, kind, method="exact")
    _, r2 = simulate_design(README_POINT, kind, method="ivp")
    _assert_routes_agree(r1, r2, 10.0)
    if kind == "optimal":  # the f_bw arcs: block 1 pushed exactly at -f_bw sticks
        assert any(p.edge != (0, 0) for p in r2.pieces)
        assert summary(r2, 10.0)["E"] == pytest.approx(28, abs=IVP_TOL)


@given(points, st.sampled_from(["constant", "optimal"]))
def test_ivp_matches_exact_on_random_gaits(p, kind):
    """Random feasible points, both designs (bang-bang G: f_bw arcs at the threshold)."""
    r1, _ = _run(p, kind)
    r2, _ = _run(p, kind, method="ivp")
    _assert_routes_agree(r1, r2, float(p[T]))


def test_ivp_matches_exact_on_the_inchworm_gait():
    """F in (f_fw, f_bw]: one block slides, the other is held (here F < f_bw)."""
    force = PiecewiseConstant((0, 1, 8, 9, 16), (0.8, 0.0, -0.8, 0.0), periodic=True)
    r1 = simulate((0.1, 1.0), force, (0, 0, 0, 0), periods=3)
    r2 = simulate((0.1, 1.0), force, (0, 0, 0, 0), periods=3, method="ivp")
    _assert_routes_agree(r1, r2, 48.0)
    # and exactly at the backward threshold: F = f_bw holds the pushed-back block
    # (block 2: +0.9 for 1 s, then -0.1 until it stops at t = 10)
    force = PiecewiseConstant((0, 1, 10, 11, 20), (1.0, 0.0, -1.0, 0.0), periodic=True)
    r1 = simulate((0.1, 1.0), force, (0, 0, 0, 0), periods=2)
    r2 = simulate((0.1, 1.0), force, (0, 0, 0, 0), periods=2, method="ivp")
    _assert_routes_agree(r1, r2, 40.0)
    assert all(m["regime"] in ("0+", "00", "+0") for m in r2.modes())


@pytest.mark.parametrize("f", [1.0, -1.0, 0.1, -0.1, 0.5])
def test_ivp_at_a_static_threshold_is_a_stick(f):
    """The reported hang: a block at rest pushed exactly at +-f_bw or +-f_fw."""
    force = PiecewiseConstant((0, 1), (f,))
    r1 = simulate((0.1, 1.0), force, (0, 0, 0, 0), t_span=(0, 1))
    r2 = simulate((0.1, 1.0), force, (0, 0, 0, 0), t_span=(0, 1), method="ivp")
    np.testing.assert_allclose(r2.final_state, r1.final_state, atol=IVP_TOL)
    assert [p.regime for p in r2.pieces] == [p.regime for p in r1.pieces]
    # a general (non-piecewise) force sitting on the threshold, then leaving it
    prof = Profile(lambda t: f if t < 0.5 else 2 * f, breakpoints=(0.5,))
    r3 = simulate((0.1, 1.0), prof, (0, 0, 0, 0), t_span=(0, 1), method="ivp")
    r4 = simulate(
        (0.1, 1.0), PiecewiseConstant((0, 0.5, 1), (f, 2 * f)), (0, 0, 0, 0), t_span=(0, 1)
    )
    np.testing.assert_allclose(r3.final_state, r4.final_state, atol=IVP_TOL)


def test_long_spans_and_overflow_are_refused_before_work():
    import warnings

    from wormsym.simulate import SimulationError

    periodic = PiecewiseConstant((0, 1, 2), (1.0, -1.0), periodic=True)
    with pytest.raises(ParameterError, match="at most 1000000"):
        simulate((0.1, 1.0), periodic, (0, 0, 0, 0), t_span=(0, 1e9))
    with pytest.raises(ParameterError, match="at most 1000000"):
        simulate((0.1, 1.0), periodic, (0, 0, 0, 0), t_span=(0, 1e9), method="ivp")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning reaches the user
        for method in ("exact", "ivp"):
            for big in (1e300, 1e200):
                huge = PiecewiseConstant((0, 5, 10), (big, -big), periodic=True)
                with pytest.raises(SimulationError, match="float range"):
                    simulate((0.1, 1.0), huge, (0, 0, 0, 0), periods=1, method=method)


def test_event_budget_scales_and_fails_cleanly(monkeypatch):
    from wormsym.simulate import SimulationError, ivp

    # the budget grows with the work: 100 segments with a base of 10 events
    n = 100
    force = PiecewiseConstant(tuple(np.linspace(0, 20, n + 1)), tuple([1.5, -1.5] * (n // 2)))
    monkeypatch.setattr(ivp, "EVENT_BASE", 10)
    r = simulate((0.1, 1.0), force, (0, 0, 0, 0), t_span=(0, 20), method="ivp")
    assert len(r.pieces) >= n
    monkeypatch.setattr(ivp, "EVENT_BASE", 3)
    monkeypatch.setattr(ivp, "EVENTS_PER_SEGMENT", 0)
    with pytest.raises(SimulationError, match="more than 3 events") as exc:
        simulate((0.1, 1.0), force, (0, 0, 0, 0), t_span=(0, 20), method="ivp")
    assert "\n" not in str(exc.value)


@pytest.mark.parametrize(
    "kwargs, msg",
    [
        (dict(friction=(True, 1.0)), "f_fw must be a real number, got a bool"),
        (dict(friction=(0.1, 1j)), "f_bw must be a real number"),
        (dict(friction=(0.1, None)), "f_bw must be a real number"),
        (dict(y0=(0, 0, True, 0)), "y0 \\(x1'\\) must be a real number, got a bool"),
        (dict(y0=(0, 0, 1j, 0)), "y0 \\(x1'\\) must be a real number"),
        (dict(y0=(None, 0, 0, 0)), "y0 \\(x1\\) must be a real number"),
        (dict(force=PiecewiseConstant((0, 1), (2.0,)), periods=2, t_span=None), "periodic"),
        (dict(rtol=True, method="ivp"), "rtol must be a positive number"),
    ],
)
def test_bad_input_names_the_argument(kwargs, msg):
    args = dict(
        friction=(0.1, 1.0),
        force=PiecewiseConstant((0, 1), (2.0,)),
        y0=(0, 0, 0, 0),
        t_span=(0.0, 1.0),
    )
    args.update(kwargs)
    with pytest.raises(ParameterError, match=msg):
        simulate(**args)


@pytest.mark.parametrize(
    "breaks, values, msg",
    [
        ((0, True), (1.0,), "force break 1 must be a real number, got a bool"),
        ((0, 1), (1j,), "force value 0 must be a real number"),
        ((0, 1), (None,), "force value 0 must be a real number"),
    ],
)
def test_force_entries_are_checked_by_name(breaks, values, msg):
    with pytest.raises(ParameterError, match=msg):
        PiecewiseConstant(breaks, values)


threshold_segments = st.lists(
    st.tuples(
        st.floats(0.05, 2.0),
        st.one_of(st.sampled_from([0.25, -0.25, 1.5, -1.5, 0.0]), st.floats(-3.0, 3.0)),
    ),
    min_size=1,
    max_size=9,
)


@given(threshold_segments, st.sampled_from([0.0, 1.3, -0.7]), st.booleans())
def test_exact_and_ivp_agree_on_threshold_forces(segs, w, periodic):
    """Forces exactly at +-f_fw, +-f_bw (and 0) mixed with others: the ODE route matches
    the exact one in states, work, positive work and dissipation (1e-7)."""
    fr = (0.25, 1.5)
    breaks = np.concatenate([[0.0], np.cumsum([d for d, _ in segs])])
    force = PiecewiseConstant(tuple(breaks), tuple(v for _, v in segs), periodic=periodic)
    kw = dict(periods=2) if periodic else dict(t_span=(0.0, float(breaks[-1])))
    r1 = simulate(fr, force, (0, 0, w, 0.0), **kw)
    r2 = simulate(fr, force, (0, 0, w, 0.0), method="ivp", **kw)
    np.testing.assert_allclose(r2.final_state, r1.final_state, atol=IVP_TOL)
    for k in ("actuator_work", "actuator_work_positive", "dissipation"):
        assert abs(getattr(r1, k) - getattr(r2, k)) <= IVP_TOL, k


def test_ivp_integrates_across_breaks_where_the_force_does_not_change():
    """A periodic force whose value does not change at its period boundaries (issue 10's
    slow case: 7764 periods of 1e-3) is no discontinuity there: the ODE route integrates
    across, so it has the exact route's few pieces (not one per period) and its values."""
    force = PiecewiseConstant((0, 0.001), (0.0643237023454084,), periodic=True)
    y0, span = (3.0, -2.518, -7.6e-37, -1e-05), (0, 7.764)
    r1 = simulate((1.0, 2.0), force, y0, t_span=span)
    r2 = simulate((1.0, 2.0), force, y0, t_span=span, method="ivp")
    assert len(r2.pieces) <= 5, len(r2.pieces)
    ts = np.linspace(*span, 23)
    a, b = r1.sample(ts), r2.sample(ts)
    for k in ("x1", "x2", "x1dot", "x2dot"):
        np.testing.assert_allclose(a[k], b[k], atol=1e-8)
    np.testing.assert_allclose(r1.actuator_work, r2.actuator_work, atol=1e-8)
    # where the value does change, the break is kept (the test above: >= 100 pieces)
