"""wormsym.simulate.ivp: the ODE route (solve_ivp) against the exact route."""

import math

import numpy as np
import pytest
from gaits import points
from hypothesis import given
from hypothesis import strategies as st
from pipeline import _run

from wormsym.model.symbols import T
from wormsym.simulate import PiecewiseConstant, Profile, simulate
from wormsym.simulate.result import summary

segments = st.lists(st.tuples(st.floats(0.05, 1.0), st.floats(-3.0, 3.0)), min_size=1, max_size=8)


@given(segments, st.floats(-2, 2), st.floats(-2, 2))
def test_exact_and_ivp_agree(segs, w1, w2):
    """Random piecewise-constant profiles (sticking included, friction band [-1, 0.5])."""
    breaks = np.concatenate([[0.0], np.cumsum([d for d, _ in segs])])
    force = PiecewiseConstant(tuple(breaks), tuple(v for _, v in segs))
    fr = (0.5, 1.0)
    r1 = simulate(fr, force, (0, 0, w1, w2), t_span=(0, breaks[-1]))
    r2 = simulate(
        fr, force, (0, 0, w1, w2), t_span=(0, breaks[-1]), route="ivp", rtol=1e-11, atol=1e-13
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


def test_ivp_handles_smooth_force():
    fr = (0.1, 1.0)
    prof = Profile(lambda t: 3 * math.sin(2 * math.pi * t / 4), period=4.0)
    r = simulate(fr, prof, (0, 0, 0, 0), t_span=(0, 8), route="ivp")
    np.testing.assert_allclose(r.actuator_work, r.dissipation + r.kinetic_energy_change, rtol=1e-8)
    assert r.com_distance > 0  # the asymmetric friction drives it forward


# -- the ODE route on every gait wormsym builds (issue 10, item 2) -------------------------

#: The README's example point (optimal design, L attainable).
README_POINT = dict(
    T=10, f_bw=1, f_fw="1/10", f_u=5, L=28, T1="10/33", u1="15/4", v1="-655/132", Tmin="459/220"
)
IVP_TOL = 1e-7


def _assert_routes_agree(r_exact, r_ivp, T):
    """X, V, E, work (signed and positive), dissipation and switch times within 1e-7."""
    a, b = summary(r_exact, T), summary(r_ivp, T)
    for k in (
        "X",
        "V",
        "E",
        "W",
        "actuator_work",
        "actuator_work_positive",
        "actuator_work_absolute",
        "dissipation",
    ):
        assert abs(a[k] - b[k]) <= IVP_TOL * max(1.0, abs(a[k])), (k, a[k], b[k])
    sa, sb = a["switch_times"], b["switch_times"]
    assert len(sa) == len(sb), (sa, sb)
    np.testing.assert_allclose(sb, sa, rtol=0, atol=IVP_TOL)
    assert [m["case"] for m in a["modes"]] == [m["case"] for m in b["modes"]]


@pytest.mark.parametrize("kind", ["optimal", "constant"])
def test_ivp_matches_exact_at_the_readme_point(kind):
    from wormsym.design import simulate_design

    _, r1 = simulate_design(README_POINT, kind, route="double")
    _, r2 = simulate_design(README_POINT, kind, route="ivp")
    _assert_routes_agree(r1, r2, 10.0)
    if kind == "optimal":  # the f_bw arcs: block 1 pushed exactly at -f_bw sticks
        assert any(p.edge != (0, 0) for p in r2.pieces)
        assert summary(r2, 10.0)["E"] == pytest.approx(28, abs=IVP_TOL)


@pytest.mark.slow
@given(points, st.sampled_from(["constant", "optimal"]))
def test_ivp_matches_exact_on_random_gaits(p, kind):
    """Random feasible points, both designs (bang-bang G: f_bw arcs at the threshold)."""
    r1, _ = _run(p, kind)
    r2, _ = _run(p, kind, route="ivp")
    _assert_routes_agree(r1, r2, float(p[T]))


def test_ivp_matches_exact_on_the_inchworm_gait():
    """F in (f_fw, f_bw]: one block slides, the other is held (here F < f_bw)."""
    force = PiecewiseConstant((0, 1, 8, 9, 16), (0.8, 0.0, -0.8, 0.0), periodic=True)
    r1 = simulate((0.1, 1.0), force, (0, 0, 0, 0), periods=3)
    r2 = simulate((0.1, 1.0), force, (0, 0, 0, 0), periods=3, route="ivp")
    _assert_routes_agree(r1, r2, 48.0)
    # and exactly at the backward threshold: F = f_bw holds the pushed-back block
    # (block 2: +0.9 for 1 s, then -0.1 until it stops at t = 10)
    force = PiecewiseConstant((0, 1, 10, 11, 20), (1.0, 0.0, -1.0, 0.0), periodic=True)
    r1 = simulate((0.1, 1.0), force, (0, 0, 0, 0), periods=2)
    r2 = simulate((0.1, 1.0), force, (0, 0, 0, 0), periods=2, route="ivp")
    _assert_routes_agree(r1, r2, 40.0)
    assert all(m["regime"] in ("0+", "00", "+0") for m in r2.modes())


@pytest.mark.parametrize("f", [1.0, -1.0, 0.1, -0.1, 0.5])
def test_ivp_at_a_static_threshold_is_a_stick(f):
    """The reported hang: a block at rest pushed exactly at +-f_bw or +-f_fw."""
    force = PiecewiseConstant((0, 1), (f,))
    r1 = simulate((0.1, 1.0), force, (0, 0, 0, 0), t_span=(0, 1))
    r2 = simulate((0.1, 1.0), force, (0, 0, 0, 0), t_span=(0, 1), route="ivp")
    np.testing.assert_allclose(r2.final_state, r1.final_state, atol=IVP_TOL)
    assert [p.regime for p in r2.pieces] == [p.regime for p in r1.pieces]
    # a general (non-piecewise) force sitting on the threshold, then leaving it
    prof = Profile(lambda t: f if t < 0.5 else 2 * f, breakpoints=(0.5,))
    r3 = simulate((0.1, 1.0), prof, (0, 0, 0, 0), t_span=(0, 1), route="ivp")
    r4 = simulate(
        (0.1, 1.0), PiecewiseConstant((0, 0.5, 1), (f, 2 * f)), (0, 0, 0, 0), t_span=(0, 1)
    )
    np.testing.assert_allclose(r3.final_state, r4.final_state, atol=IVP_TOL)


def test_event_budget_scales_and_fails_cleanly(monkeypatch):
    from wormsym.simulate import SimulationError, ivp

    # the budget grows with the work: 100 segments with a base of 10 events
    n = 100
    force = PiecewiseConstant(tuple(np.linspace(0, 20, n + 1)), tuple([1.5, -1.5] * (n // 2)))
    monkeypatch.setattr(ivp, "EVENT_BASE", 10)
    r = simulate((0.1, 1.0), force, (0, 0, 0, 0), t_span=(0, 20), route="ivp")
    assert len(r.pieces) >= n
    monkeypatch.setattr(ivp, "EVENT_BASE", 3)
    monkeypatch.setattr(ivp, "EVENTS_PER_SEGMENT", 0)
    with pytest.raises(SimulationError, match="more than 3 events") as exc:
        simulate((0.1, 1.0), force, (0, 0, 0, 0), t_span=(0, 20), route="ivp")
    assert "\n" not in str(exc.value)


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
    r2 = simulate(fr, force, (0, 0, w, 0.0), route="ivp", **kw)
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
    r2 = simulate((1.0, 2.0), force, y0, t_span=span, route="ivp")
    assert len(r2.pieces) <= 5, len(r2.pieces)
    ts = np.linspace(*span, 23)
    a, b = r1.sample(ts), r2.sample(ts)
    for k in ("x1", "x2", "x1dot", "x2dot"):
        np.testing.assert_allclose(a[k], b[k], atol=1e-8)
    np.testing.assert_allclose(r1.actuator_work, r2.actuator_work, atol=1e-8)
