from dataclasses import replace
from fractions import Fraction

import pytest

from wormsym.model.labels import BOUND_LABEL
from wormsym.model.params import GaitParameters, ParameterError
from wormsym.verbs.evaluate import EvaluateRequest, evaluate_point, finite

#: the README's point (L attainable)
POINT = dict(
    T=10, f_bw=1, f_fw=Fraction(1, 10), f_u=5, L=Fraction(32261, 1000),
    T1=Fraction(1, 3), u1=Fraction(17, 4), v1=Fraction(-11, 2), Tmin=Fraction(9, 4),
)  # fmt: skip


def test_the_two_arithmetics_agree_at_the_readme_point():
    p = GaitParameters(**POINT)
    exact = evaluate_point(p, "rational")
    fl = evaluate_point(p, "float")
    assert isinstance(exact.values["P_u"], Fraction) and isinstance(fl.values["P_u"], float)
    assert fl.values["P_u"] == pytest.approx(float(exact.values["P_u"]), rel=1e-9)
    assert exact.warnings == [] and fl.as_json()["warnings"] == []


def test_an_unattainable_L_warns_or_is_an_error_with_strict():
    p = GaitParameters(**{**POINT, "L": 200})
    assert len(evaluate_point(p).warnings) == 1
    with pytest.raises(ParameterError, match="attainable"):
        evaluate_point(p, strict=True)


def test_no_check_needs_rational_arithmetic():
    with pytest.raises(ParameterError, match="--no-check needs --exact"):
        evaluate_point(GaitParameters(**POINT), "float", check=False)


def test_a_request_is_a_point_with_options_and_names_what_is_missing():
    req = EvaluateRequest(**POINT, arithmetic="rational")
    assert req.run().values == evaluate_point(GaitParameters(**POINT), "rational").values
    with pytest.raises(ParameterError, match="--tmin|--Tmin"):
        replace(req, Tmin=None).run()


def test_finite_refuses_what_json_cannot_print():
    assert finite("", {"a": Fraction(1, 4), "b": [1, True]}) == {"a": 0.25, "b": [1, True]}
    with pytest.raises(ParameterError, match="x is not finite"):
        finite("x", float("inf"))
    with pytest.raises(ParameterError, match=r"y = 1\.5e\+400 is beyond the range of a double"):
        finite("y", Fraction(3, 2) * Fraction(10) ** 400)


#: the guide's point of one's own (f_fw = 1/5, f_u = 4): u1, v1 and Tmin are violated
OWN = dict(
    T=10, f_bw=1, f_fw=Fraction(1, 5), f_u=4, L=30, T1=Fraction(1, 3), u1=9, v1=-6,
    Tmin=Fraction(9, 4),
)  # fmt: skip


@pytest.mark.parametrize("arithmetic", ["float", "rational"])
def test_an_infeasible_point_names_every_violated_condition_in_one_line(arithmetic):
    with pytest.raises(ParameterError) as e:
        evaluate_point(GaitParameters(**OWN), arithmetic)
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith("3 conditions are violated: ")
    assert [BOUND_LABEL[v] in msg for v in ("T1", "u1", "v1", "Tmin")] == [0, 1, 1, 1]
    # a point violating u1 and Tmin only (v1 moved into its interval) names both
    two = dict(OWN, v1=Fraction(-10))
    with pytest.raises(
        ParameterError,
        match=r"^2 conditions are violated: eqn_bound_final_u .*"
        r"; eqn_bound_final_Tmin is violated: Tmin = 2.25; the interval is empty",
    ):
        evaluate_point(GaitParameters(**two), arithmetic)  # fmt: skip


def test_ranges_at_an_infeasible_point_are_output_not_an_error():
    res = EvaluateRequest(**OWN, ranges=True).run()
    assert res.values == {} and len(res.violations) == 3
    data = res.as_json()
    assert list(data) == ["ranges", "violations", "feasible"] and data["feasible"] is False
    u1 = data["ranges"]["u1"]
    # u1_hi by hand: (T (f_bw-f_fw)(f_fw+f_u) - 2 T1 (f_bw+f_fw)(f_bw-f_fw)) / (4 (f_bw+f_fw))
    assert u1["hi_exact"] == "103/15" and u1["inside"] is False and u1["given"] == ["T1"]
    assert data["ranges"]["v1"]["assumes"] == ["u1"]


def test_the_constants_rules_are_named_all_at_once():
    with pytest.raises(ParameterError, match=r"^2 conditions are violated: f_bw >= f_fw .*T > 0"):
        EvaluateRequest(**dict(OWN, T=-1, f_fw=2)).run()
