import re
from fractions import Fraction

import pytest

from wormsym.model.crawler import load_model
from wormsym.model.params import GaitParameters, ParameterError
from wormsym.verbs.simulate import (
    SimulateRequest,
    checked_periods,
    checked_route,
    checked_rtol,
    simulate_crawler,
    simulate_point,
)

#: the README's simulate point
SIM = dict(T=10, f_bw=1, f_fw=Fraction(1, 10), f_u=5, L=28, T1=Fraction(10, 33),
           u1=Fraction(15, 4), v1=Fraction(-655, 132), Tmin=Fraction(459, 220))  # fmt: skip


def test_the_simulated_period_meets_the_derived_excursion():
    res = simulate_point(GaitParameters(**SIM))
    assert res.run.meets_L and res.unattainable_note is None
    assert res.as_json()["X"] == pytest.approx(float(res.summary["X"]))
    assert res.summary["X"] > 0


def test_the_two_block_simulation_has_its_routes_and_bounded_rtol():
    with pytest.raises(ParameterError, match="--route rational needs --model"):
        SimulateRequest(**SIM, route="rational")  # refused when the request is made
    assert simulate_point(GaitParameters(**SIM), route="ivp").run.result.route == "ivp"
    assert checked_route("double", model=False) == "double" == checked_route("double", True)
    # the former spellings name the route they meant on each path
    msg = "--route exact was replaced by --route double (event-driven, double-precision "
    with pytest.raises(ParameterError, match=re.escape(msg + "arithmetic: what exact meant for")):
        checked_route("exact", model=False)
    with pytest.raises(ParameterError, match="--route exact was replaced by --route rational"):
        checked_route("exact", model=True)
    for model in (False, True):
        with pytest.raises(ParameterError, match=r"float was replaced by --route double \("):
            checked_route("float", model)
        with pytest.raises(ParameterError, match="invalid choice: 'rk4'"):
            checked_route("rk4", model)
    with pytest.raises(ParameterError, match="1e-13 <= rtol <= 1e-3"):
        checked_rtol(Fraction(1, 10))
    with pytest.raises(ParameterError, match="--periods needs --model"):
        SimulateRequest(**SIM, periods=2).run()


def test_periods_and_the_crawler_routes():
    assert checked_periods(None) is None and checked_periods("3") == 3
    with pytest.raises(ParameterError, match="--periods must be an integer"):
        checked_periods("2.5")
    run = simulate_crawler(load_model("inchworm"), 2, "rational")
    assert run.route == "rational" and len(run.history) == 2
    assert simulate_crawler(load_model("inchworm"), 1).route == "double"  # the default
