"""Parameter validation: every bad input names the violated condition."""

import math
from fractions import Fraction

import pytest

from wormsym.model.params import (
    Friction,
    GaitParameters,
    ParameterError,
    as_number,
    parse_number,
    shorten,
)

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


def test_shorten_keeps_messages_short():
    assert shorten("abc") == "abc"
    long = "1" * 20 + "x" + "2" * 4979
    s = shorten(long)
    assert len(s) <= 40 and s.startswith("1111") and s.endswith("2222 (5000 characters)")
    assert shorten("a\nb  c") == "a b c"  # one line, always
    assert shorten("x\n" * 30) == "x x x x ... x x x x (59 characters)"
    assert shorten(10**5000) == "an integer of about 5000 digits"  # no int-string limit error
    assert shorten(list(range(10**4)), 60).endswith("characters)")


@pytest.mark.parametrize(
    "text, needle",
    [
        ("1e-400", "= 1e-400 is out of range (underflow: zero or 2.2e-308"),
        ("1e400", "= 1e400 is out of range (overflow"),
        ("1e-999999999", "(underflow"),
        ("1e999999999", "(overflow"),
        ("1_000", "must be a number or a fraction like 9/4"),
        ("\u0661", "ASCII digits"),
        ("9" * 5000, "(5002 characters)"),
    ],
)
def test_parse_number_names_the_rule_with_a_short_value(text, needle):
    with pytest.raises(ParameterError) as exc:
        parse_number("--x", text)
    assert needle in str(exc.value) and len(str(exc.value)) < 150


def test_check_point_rules_bounds_and_intervals():
    """``check_point``: the constant rules in order (their messages), then each gait
    bound (T1's open, the others closed) with its label and interval; the intervals are
    returned, T1's lower end the given ``zero``."""
    from fractions import Fraction

    import pytest

    from wormsym.model.labels import ETA_MESSAGE
    from wormsym.model.params import ParameterError, check_point

    good = dict(T=10, f_bw=1, f_fw=Fraction(1, 10), f_u=5, L=10, T1=1, u1=2, v1=-3, Tmin=4)
    hi = {"T1_hi": 2, "u1_lo": 1, "u1_hi": 2, "v1_lo": -3, "v1_hi": 0, "Tmin_lo": 4, "Tmin_hi": 5}
    iv = check_point(good, hi.__getitem__, zero=Fraction(0))
    assert iv == {"T1": (0, 2), "u1": (1, 2), "v1": (-3, 0), "Tmin": (4, 5)}
    assert isinstance(iv["T1"][0], Fraction)
    with pytest.raises(ParameterError, match=r"^f_bw > f_fw \(beta > 0\) is violated$"):
        check_point({**good, "f_fw": 1}, hi.__getitem__)
    with pytest.raises(ParameterError) as exc:
        check_point({**good, "f_u": 1}, hi.__getitem__)
    assert str(exc.value) == ETA_MESSAGE
    with pytest.raises(
        ParameterError, match=r"eqn_bound_final_T1 .*T1 = 2; feasible interval \(0, 2\)"
    ):
        check_point({**good, "T1": 2}, hi.__getitem__)  # open: the end is out
    with pytest.raises(ParameterError, match=r"eqn_bound_final_Tmin.*the interval is empty"):
        check_point(good, {**hi, "Tmin_lo": 6}.__getitem__)
