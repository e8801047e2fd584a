"""wormsym.optimize.necessary: the first-order check holds on the answers and can fail."""

from __future__ import annotations

import math

import pytest

from wormsym.model.params import Constants
from wormsym.optimize import necessary, optimize
from wormsym.optimize.core import relay_on_curve
from wormsym.optimize.problem import Gait, Problem, measure

PAPER = Constants(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=20.0)  # L: set per use


def _answer(problem, L, excursion="equal"):
    return optimize(Problem(problem, excursion, PAPER.replace(L=L)), fast=True, paper=False)


@pytest.fixture(scope="module")
def speed30():
    """The answer of the speed problem at ``L = 30`` (the relay gait: two lobes; at ``L = 20``
    the answer has a cut lobe, whose arcs' coincidences the check does not anchor)."""
    return _answer("speed", 30.0)


def _holds(nc):
    assert nc.checked, nc.reason
    assert nc.holds, nc.reason
    assert nc.max_violation <= necessary.TOL
    assert nc.reason is None


def test_holds_on_the_answers_quick(speed30):
    res = speed30
    _holds(res.necessary)
    assert res.necessary.variables > res.necessary.segments  # forces and durations vary
    js = res.as_json()["necessary_conditions"]
    assert js["checked"] and js["holds"] and js["step"] == necessary.STEP
    assert js["tolerance"] == necessary.TOL and js["segments"] == len(res.gait.segments)
    assert res.necessary.excursion_multiplier > 0  # more room, more speed
    en = _answer("energy", 20.0)
    _holds(en.necessary)
    assert en.necessary.excursion_multiplier == 0.0  # the floor does not depend on L


@pytest.mark.slow
@pytest.mark.parametrize(
    ("problem", "L", "excursion"),
    [
        ("speed", 12.5, "equal"),
        ("speed", 45.0, "equal"),
        ("speed", 30.0, "at-most"),
        ("speed", 70.0, "at-most"),
        ("energy", 45.0, "equal"),
        ("energy", 70.0, "at-most"),
    ],
)
def test_holds_on_the_answers(problem, L, excursion):
    res = _answer(problem, L, excursion)
    _holds(res.necessary)
    if excursion == "at-most":
        assert res.necessary.excursion_multiplier >= 0 if problem == "speed" else True
        if res.gait.E < L * (1 - 1e-6):  # inactive: no multiplier
            assert res.necessary.excursion_multiplier == 0.0


@pytest.mark.slow
def test_excursion_multiplier_is_the_sensitivity():
    """``dV/dL`` of the answer, measured by solving at ``L +- 0.25``, is the multiplier.

    At ``L = 30`` the answer keeps its structure (two lobes) over the interval.
    """
    mid = _answer("speed", 30.0)
    lo, hi = _answer("speed", 29.75), _answer("speed", 30.25)
    assert lo.gait.strokes == mid.gait.strokes == hi.gait.strokes
    slope = (hi.value - lo.value) / 0.5
    assert math.isclose(mid.necessary.excursion_multiplier, slope, rel_tol=2e-2)


def _speed_problem(L=20.0):
    return Problem("speed", "equal", PAPER.replace(L=L))


def test_fails_on_a_bang_level_off_its_bound():
    """A relay gait with relay force ``f_u/2``: more force is faster, so it is no optimum."""
    prob = _speed_problem()
    rg = relay_on_curve(prob, prob.L, 2.5)
    nc = necessary.check(measure(Gait(rg.segments, rg.state0, "relay"), prob), prob)
    assert nc.checked and nc.holds is False
    assert nc.max_violation > 100 * necessary.TOL
    assert "no multipliers fit" in nc.reason and nc.excursion_multiplier is None


def test_fails_on_a_hold_lowered_off_the_edge(speed30):
    res = speed30
    segs = [list(s) for s in res.gait.segments]
    k = next(i for i, (_, f) in enumerate(segs) if math.isclose(f, PAPER.f_bw))
    segs[k][1] = 0.9 * PAPER.f_bw  # the rear block still sticks, the pump is weaker
    nc = necessary.check(measure(Gait(segs, res.gait.state0, "x"), res.problem), res.problem)
    assert nc.checked and nc.holds is False


def test_refuses_where_it_does_not_apply(speed30):
    """A bang lowered so that the rear block no longer stops at the switch: a kink."""
    res = speed30
    segs = [list(s) for s in res.gait.segments]
    segs[0][1] = 0.98 * PAPER.f_u
    nc = necessary.check(measure(Gait(segs, res.gait.state0, "x"), res.problem), res.problem)
    assert not nc.checked and nc.holds is None and "not differentiable" in nc.reason
    assert "not checked" in nc.words
    na = necessary.not_applicable("the two-block worm only", 3).as_json()
    assert na["checked"] is False and na["holds"] is None and na["reason"]


def test_words_and_scaling(speed30):
    res = speed30
    assert "hold" in res.necessary.words and "tolerance" in res.necessary.words
    m = res.necessary.excursion_multiplier
    assert res.necessary.scaled(2.0).excursion_multiplier == 2 * m


@pytest.mark.slow
def test_the_caller_scale_multiplier():
    """Time by 2, force by 3: ``V`` scales by 6 and ``L`` by 12, ``dV/dL`` by 1/2."""
    a = optimize(Problem("speed", "equal", PAPER.replace(L=30.0)), fast=True, paper=False)
    c = Constants(T=20.0, f_bw=3.0, f_fw=0.3, f_u=15.0, L=360.0)
    b = optimize(Problem("speed", "equal", c), fast=True, paper=False)
    ma, mb = a.necessary.excursion_multiplier, b.necessary.excursion_multiplier
    assert math.isclose(mb, ma / 2, rel_tol=1e-6)
