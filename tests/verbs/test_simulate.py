from fractions import Fraction

import pytest

from wormsym.model.crawler import load_model
from wormsym.model.params import GaitParameters, ParameterError
from wormsym.verbs.simulate import (
    SimulateRequest,
    checked_periods,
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


def test_the_two_block_simulation_has_no_float_route_and_bounded_rtol():
    with pytest.raises(ParameterError, match="--route float needs --model"):
        SimulateRequest(**SIM, route="float").run()
    with pytest.raises(ParameterError, match="1e-13 <= rtol <= 1e-3"):
        checked_rtol(Fraction(1, 10))
    with pytest.raises(ParameterError, match="--periods needs --model"):
        SimulateRequest(**SIM, periods=2).run()


def test_periods_and_the_crawler_routes():
    assert checked_periods(None) is None and checked_periods("3") == 3
    with pytest.raises(ParameterError, match="--periods must be an integer"):
        checked_periods("2.5")
    run = simulate_crawler(load_model("inchworm"), 2, "exact")
    assert run.method == "exact" and len(run.history) == 2
