"""wormsym.optimize.costs: the positive and absolute costs, their floor and their search."""

from __future__ import annotations

from fractions import Fraction as R

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wormsym.model.crawler import Block, load_model
from wormsym.model.params import Constants, ParameterError
from wormsym.optimize import Problem, optimize
from wormsym.optimize.chain_search import CrawlerSettings, solve_crawler
from wormsym.optimize.core import relay_candidates, relay_on_curve
from wormsym.optimize.costs import cost_run, gentle_excursion, gentle_gait, improve_cost
from wormsym.optimize.problem import Gait, admissible, measure
from wormsym.simulate import PiecewiseConstant, periodic_orbit, simulate_chain


def paper(L: float, cost: str = "net", problem: str = "energy") -> Problem:
    return Problem(problem, "equal", Constants(T=10, f_bw=1, f_fw=0.1, f_u=5, L=L), cost)


def test_the_gentle_gait_meets_the_floor_exactly_on_the_rational_route():
    """T = 10, f_fw = 1/10, f_bw = 1, L = 1: by hand F = f_fw / (1 - 8 L / (f_fw T^2)) = 1/2,
    t1 = (T/2) f_fw / F = 1. Simulated in rationals: E = L, and the net, positive and
    absolute work all equal the forward dissipation 2 f_fw X (cost f_fw / T exactly)."""
    g = gentle_gait(paper(1.0))
    assert g is not None
    np.testing.assert_allclose(g.segments, [[1, 0.5], [4, 0], [1, -0.5], [4, 0]], rtol=1e-15)
    f = PiecewiseConstant((0, 1, 5, 6, 10), (R(1, 2), 0, R(-1, 2), 0), periodic=True)
    blocks = [Block(1, R(1, 10), 1)] * 2
    r = simulate_chain(blocks, [f], [0, 0], [0, 0], (0, 10))
    X = r.com_distance
    assert r.final_state[1] == [0, 0]  # periodic: back at rest
    assert r.excursion[0] == 1
    assert r.actuator_work == r.actuator_work_positive == r.actuator_work_absolute
    assert r.actuator_work[0] == 2 * R(1, 10) * X
    assert r.actuator_work[0] / 2 / (10 * X) == R(1, 100)  # f_fw / T
    # the double measurement agrees, and the gait is admissible for every cost
    for cost in ("net", "positive", "absolute"):
        assert admissible(g, paper(1.0, cost))
        assert g.cost(cost) == pytest.approx(0.01, rel=1e-12)


def test_the_gentle_gait_exists_exactly_up_to_its_excursion():
    Eg = gentle_excursion(10, 1, 0.1)
    assert Eg == pytest.approx(0.1 * 100 / 8 * 0.9, rel=1e-15)  # 1.125
    g = gentle_gait(paper(Eg))
    assert g is not None and g.E == pytest.approx(Eg, rel=1e-12)
    assert gentle_gait(paper(Eg * 1.001)) is None


@pytest.mark.parametrize("cost", ["positive", "absolute"])
def test_at_small_L_every_cost_is_optimal(cost):
    """Where the gentle gait exists the cost meets its floor: status optimal, gap 0."""
    res = optimize(paper(0.8, cost), fast=True)
    assert res.status == "optimal" and res.gap <= 1e-12
    assert res.value == pytest.approx(0.01, rel=1e-9)
    j = res.as_json()
    assert j["cost"] == cost and j["value"] == j[{"positive": "P_positive"}.get(cost, "P_absolute")]
    assert j["actuator_work_absolute"] == pytest.approx(j["actuator_work"], rel=1e-9)


def test_the_relay_gaits_positive_work_at_L_45():
    """The net-optimal relay gait at the paper's constants and L = 45: its
    positive work, re-measured on the rational route (its float durations, forces and
    velocities as the rationals they are), is about 7.1 times its net work."""
    prob = paper(45.0)
    rg = relay_on_curve(prob, 45.0, 5.0)
    g = measure(Gait(rg.segments, rg.state0, "relay"), prob)
    br = [R(0)]
    for d, _ in g.segments:
        br.append(br[-1] + R(d))
    f = PiecewiseConstant(tuple(br), tuple(R(v) for _, v in g.segments), periodic=True)
    blocks = [Block(1, R(1, 10), 1)] * 2
    r = simulate_chain(blocks, [f], [0, 0], [R(w) for w in g.state0], (0, br[-1]))
    net, pos = r.actuator_work[0], r.actuator_work_positive[0]
    assert float(net) == pytest.approx(g.work, rel=1e-9)
    assert float(pos) == pytest.approx(g.work_positive, rel=1e-9)
    assert 7.0 < pos / net < 7.2
    assert g.P_u == pytest.approx(0.01, rel=1e-9)  # the net cost is at its floor


@st.composite
def periodic_gaits(draw):
    K = draw(st.integers(2, 4))
    durs = np.array(draw(st.lists(st.floats(0.1, 1.0), min_size=K, max_size=K)))
    vals = draw(st.lists(st.floats(-5.0, 5.0), min_size=K, max_size=K))
    durs = durs / durs.sum() * 5.0
    br = np.concatenate([[0.0], np.cumsum(durs), 5.0 + np.cumsum(durs)])
    return PiecewiseConstant(tuple(br), tuple(vals) + tuple(-v for v in vals), periodic=True)


@settings(max_examples=25, deadline=None)
@given(periodic_gaits())
def test_every_periodic_gait_obeys_the_chain_of_floors(force):
    """Random symmetric forces on their periodic orbits: P_absolute >= P_positive >= P_u
    >= f_fw / T (the floor of chapter 10, for every cost)."""
    try:
        orb = periodic_orbit((0.1, 1.0), force, tol=1e-11)
    except (RuntimeError, ValueError):
        return
    segs = [
        [b - a, v] for a, b, v in zip(force.breaks, force.breaks[1:], force.values, strict=False)
    ]
    g = measure(Gait(segs, tuple(orb.velocities), "random"), paper(1.0))
    if not (g.X > 1e-6 and g.period_error < 1e-8):
        return
    floor = 0.01 * (1 - 1e-9)
    assert g.P_absolute >= g.P_positive * (1 - 1e-12) - 1e-15
    assert g.P_positive >= g.P_u * (1 - 1e-12) - 1e-15
    assert g.P_u >= floor - 1e-9 * (g.work_absolute / g.X)


@pytest.mark.slow
def test_the_positive_search_beats_the_relay_gaits_and_keeps_the_floor():
    """At L = 10 the floor is not met (L > f_fw T^2 / 8), so the answer is best_found; it
    is no worse than the cheapest relay gait of the cost (a candidate of the search), and
    its value is the returned gait's positive cost."""
    prob = paper(10.0, "positive")
    res = optimize(prob, fast=True)
    cheapest = min(g.P_positive for g in relay_candidates(prob, 10.0, 8))
    assert res.status == "best_found" and res.gap > 0
    assert 0.01 < res.value <= cheapest * (1 + 1e-9)
    assert res.value == pytest.approx(res.gait.P_positive, rel=1e-9)
    assert res.necessary is None  # the KKT check is the net cost's


def test_improve_cost_keeps_the_constraints():
    prob = paper(28.0, "positive")
    start = min(relay_candidates(prob, 28.0, 4), key=lambda g: g.P_positive)
    g = improve_cost(start, prob, maxiter=10)
    if g is not None:  # a restriction: admissible, at or above the floor
        assert admissible(g, prob) and g.P_positive >= 0.01
    r = cost_run(prob, [s[0] for s in start.segments], [s[1] for s in start.segments], start.state0)
    assert r["work_positive"] == pytest.approx(start.work_positive, rel=1e-9)
    assert r["work_absolute"] == pytest.approx(start.work_absolute, rel=1e-9)


def test_bad_costs_are_refused():
    with pytest.raises(ParameterError, match="cost must be one of"):
        paper(10.0, "gross")
    with pytest.raises(ParameterError, match="needs --problem energy"):
        paper(10.0, "positive", "speed")
    assert paper(10.0).replace(cost="absolute").cost == "absolute"
    with pytest.raises(ParameterError, match="needs --problem energy"):
        solve_crawler(load_model("inchworm"), "speed", 1.0, 1.0, cost="positive")


def test_the_crawler_search_measures_the_cost_exactly():
    """--model inchworm, --cost absolute: the value is the exact first period's absolute
    work per distance (rational), at or above the floor sum f_fw / (2T)."""
    res = solve_crawler(
        load_model("inchworm"),
        "energy",
        0.8,
        1.0,
        settings=CrawlerSettings(starts=0),
        cost="absolute",
    )
    r = res.run.history[0]
    T = res.gait_model.period
    exact = sum(r.actuator_work_absolute) / (2 * T * r.com_distance)
    assert isinstance(exact, R)
    assert res.value == float(exact) and res.value >= res.bound
    j = res.as_json()
    assert j["cost"] == "absolute" and j["P_absolute"] == pytest.approx(res.value, rel=1e-15)
    assert j["actuators"][0]["W_absolute"] >= j["actuators"][0]["W_positive"] * (1 - 1e-12)
