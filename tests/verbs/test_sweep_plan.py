"""The points of a sweep (wormsym.verbs.sweep_plan): ranges, lists, typed values, grids."""

import math
from fractions import Fraction

import pytest

from tests.sweeps import FIXED
from wormsym.app.cli import sweep_plan
from wormsym.model.params import ParameterError
from wormsym.verbs import sweep
from wormsym.verbs.evaluate import EvaluateRequest, evaluate_json


def test_a_range_includes_its_stop():
    v = sweep.parse_values("--L", "5:65:2.5")
    assert len(v) == 25 and v[0] == 5 and v[-1] == 65 and v[1] - v[0] == Fraction(5, 2)
    assert sweep.parse_values("--x", "0:1:0.1")[-1] == 1
    assert sweep.parse_values("--x", "1/3:1:1/3") == [Fraction(1, 3), Fraction(2, 3), 1]
    assert sweep.parse_values("--x", "3:1:-1") == [3, 2, 1]
    assert sweep.parse_values("--x", "2:2:1") == [2]


def test_a_range_meets_its_stop_within_the_relative_tolerance():
    over = sweep.parse_values("--x", "0:0.30000000001:0.1")
    under = sweep.parse_values("--x", "0:0.29999999999:0.1")
    assert len(over) == len(under) == 4
    assert over[-1] == Fraction("0.30000000001") and under[-1] == Fraction("0.29999999999")
    assert len(sweep.parse_values("--x", "0:0.2999:0.1")) == 3  # far from it: not included


def test_lists_and_single_values():
    assert sweep.parse_values("--L", "10,15,28") == [10, 15, 28]
    assert sweep.parse_values("--v1", "-11/2") == [Fraction(-11, 2)]
    assert [sweep.number_text(x) for x in (Fraction(15, 2), Fraction(1, 3), Fraction(-1, 8))] == [
        "7.5",
        "1/3",
        "-0.125",
    ]


@pytest.mark.parametrize(
    "spec", ["1:2", "1:2:0", "2:1:1", "1:2:3:4", "a,b", "1,,2", "inf", "1:1e400:1", "0:1e9:1e-3"]
)
def test_bad_specs_are_refused(spec):
    with pytest.raises(ParameterError):
        sweep.parse_values("--L", spec)


def test_a_range_of_equal_doubles_is_refused():
    with pytest.raises(ParameterError, match="appears twice"):
        sweep_plan("evaluate", [*FIXED, "--Tmin", "9/4", "--L", "1:1.0000000000000003:1e-17"])


def test_typed_values_are_the_same_points_as_their_texts():
    request = EvaluateRequest(T=10, f_bw=1, f_fw=Fraction(1, 10), f_u=5, T1=Fraction(1, 3),
                              u1=Fraction(17, 4), v1=Fraction(-11, 2))  # fmt: skip
    verb = sweep.Verb.of("evaluate", request, evaluate_json)
    assert verb.option("f_bw") == "--f-bw" and dict(verb.options)["Tmin"] == "--Tmin"
    typed = sweep.plan(verb, {"L": [31, 31.5, Fraction(32)], "Tmin": ["9/4"]})
    texts = sweep.plan(verb, {"L": "31,31.5,32", "Tmin": "9/4"})
    assert [p.inputs for p in typed.points] == [p.inputs for p in texts.points]
    assert typed.columns == ("L", "Tmin") and typed.swept == ("L",)
    assert typed.grid == ("L", "Tmin")  # a sequence is an axis, also of one value
    assert [dict(p.inputs)["L"] for p in typed.points] == ["31", "31.5", "32"]
    assert sweep.plan(verb, {"L": [0.1]}).points[0].inputs == (
        ("L", sweep.number_text(Fraction(0.1))),  # a float is taken exactly
    )


@pytest.mark.parametrize("values", [[], [True], [math.inf], ["x"], 3, [None]])
def test_bad_typed_values_are_refused(values):
    verb = sweep.Verb.of("evaluate", EvaluateRequest(), evaluate_json)
    with pytest.raises(ParameterError, match="--L"):
        sweep.plan(verb, {"L": values})
