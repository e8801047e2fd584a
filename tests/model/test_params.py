"""Parameter validation: every bad input names the violated condition."""

import math
from fractions import Fraction

import pytest

from wormsym.model.params import Friction, GaitParameters, ParameterError, as_number

GOOD = dict(T=10, f_bw=1, f_fw="1/10", f_u=5, L=10, T1="1/3", u1=5, v1=-7, Tmin=2)


def test_fractions_parse_exactly():
    assert as_number("x", "9/4") == Fraction(9, 4)
    assert as_number("x", " 3 ") == 3
    assert as_number("x", "2.5") == Fraction(5, 2)


@pytest.mark.parametrize("bad", ["abc", "1/0", "", "nan", "inf", math.nan, math.inf, None, True])
def test_bad_numbers(bad):
    with pytest.raises(ParameterError, match="x must be"):
        as_number("x", bad)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"f_fw": 2}, "f_bw >= f_fw"),
        ({"f_fw": 0}, "f_fw > 0"),
        ({"f_bw": -1}, "f_bw > 0"),
        ({"T": 0}, "T > 0"),
        ({"L": -1}, "L > 0"),
        ({"f_u": "1/2"}, "f_u > f_bw"),
        ({"f_u": 1}, "f_u > f_bw"),
        ({"f_fw": 1}, "f_bw > f_fw"),
    ],
)
def test_physical_constants(change, message):
    with pytest.raises(ParameterError, match=message):
        GaitParameters(**{**GOOD, **change})


def test_friction_masses():
    with pytest.raises(ParameterError, match="m1 > 0"):
        Friction(f_fw=0.1, f_bw=1, m1=0)
