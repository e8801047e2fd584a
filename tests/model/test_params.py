"""Parameter validation: every bad input names the violated condition."""

import math
from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wormsym.model.params import (
    CONSTANT_NAMES,
    GAIT_NAMES,
    GAIT_PARAMETERS,
    Constants,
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


# -- Constants: the five physical constants, one typed value -------------------------------
PAPER_EXACT = dict(T=10, f_bw=1, f_fw=Fraction(1, 10), f_u=5, L=28)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"T": 0}, "T > 0 is violated: T = 0"),
        ({"T": -1.5}, "T > 0 is violated: T = -1.5"),
        ({"f_fw": 0}, "f_fw > 0 is violated: f_fw = 0"),
        ({"L": Fraction(-1, 2)}, "L > 0 is violated: L = -1/2"),
        (
            {"f_fw": 1},
            "f_bw > f_fw is violated (a forward gait needs beta > 0): f_fw = 1, f_bw = 1",
        ),
        ({"f_fw": 2.0}, "f_bw > f_fw is violated (a forward gait needs beta > 0): f_fw = 2.0"),
        ({"f_u": Fraction(1, 2)}, "f_u >= f_bw is violated: f_u = 1/2, f_bw = 1"),
        ({"L": math.nan}, "L must be finite, got nan"),
        ({"T": math.inf}, "T must be finite, got inf"),
        ({"f_u": "abc"}, "f_u must be a number or a fraction like 9/4"),
        ({"f_bw": True}, "f_bw must be a real number, got a bool"),
    ],
)
def test_constants_each_rule_gives_its_one_line_error(change, message):
    with pytest.raises(ParameterError) as exc:
        Constants(**{**PAPER_EXACT, **change})
    text = str(exc.value)
    assert text.startswith(message) and "\n" not in text and len(text) < 150


def test_constants_admit_f_u_equal_f_bw_but_the_six_mode_gait_does_not():
    """Any gait needs only f_u >= f_bw (it still moves); the paper's gait needs eta > 1."""
    from wormsym.model.labels import ETA_MESSAGE

    c = Constants(**{**PAPER_EXACT, "f_u": 1})
    assert c.eta == 1
    with pytest.raises(ParameterError) as exc:
        GaitParameters.from_constants(c, T1="1/3", u1=5, v1=-7, Tmin=2)
    assert str(exc.value).startswith(ETA_MESSAGE)
    # the table's row says both rules
    (row,) = [p for p in GAIT_PARAMETERS if p.name == "f_u"]
    assert "f_u > f_bw" in row.rule and "f_u >= f_bw" in row.rule
    assert "f_u > f_bw" in row.help and "f_u >= f_bw" in row.help


def test_constants_keep_exact_numbers_exact_and_floats_float():
    c = Constants(T=10, f_bw="1", f_fw="1/10", f_u=5, L=Fraction(57, 2))
    assert c.astuple() == (10, 1, Fraction(1, 10), 5, Fraction(57, 2))
    assert type(c.T) is int and type(c.f_fw) is Fraction
    assert c.rho == Fraction(1, 10) and c.eta == Fraction(5) and type(c.eta) is Fraction
    f = c.as_floats()
    assert f.astuple() == (10.0, 1.0, 0.1, 5.0, 28.5) and all(type(x) is float for x in f.astuple())
    assert f.as_floats() is f  # already floats
    assert type(f.rho) is float and f.rho == 0.1
    assert c.replace(L=3).L == 3 and c.replace(L=3).T == 10  # a copy, checked again
    with pytest.raises(ParameterError, match="L > 0"):
        c.replace(L=0)
    with pytest.raises(ParameterError, match="T must fit in a double"):
        c.replace(T=10**400).as_floats()
    with pytest.raises(ParameterError, match="T > 0"):  # 1e-400 rounds to 0.0
        c.replace(T=Fraction(1, 10**400)).as_floats()
    with pytest.raises(AttributeError):
        c.T = 3  # type: ignore[misc]  # frozen


def test_gait_parameters_hold_constants_in_the_table_order():
    g = GaitParameters(**GOOD)
    assert g.constants == Constants(10, 1, Fraction(1, 10), 5, 10)
    assert GaitParameters.from_constants(g.constants, "1/3", 5, -7, 2) == g
    assert tuple(g.as_dict()) == GAIT_NAMES and GAIT_NAMES[:5] == CONSTANT_NAMES


def test_mode_literals_and_their_values():
    from typing import get_args

    from wormsym.model.params import (
        EXCURSIONS,
        OBJECTIVES,
        ROUTE_WORDS,
        ROUTES,
        Excursion,
        Objective,
        Route,
    )

    assert OBJECTIVES == ("energy", "speed") == get_args(Objective)
    assert EXCURSIONS == ("equal", "at-most") == get_args(Excursion)
    assert ROUTES == (
        "rational", "double", "ivp", "closed-form", "verified", "quasistatic"
    ) == get_args(Route)  # fmt: skip
    assert ROUTES == tuple(ROUTE_WORDS)
    assert len(set(ROUTE_WORDS.values())) == len(ROUTES)  # one meaning per value


_POS = st.floats(1e-6, 1e6, allow_nan=False)
_EXACT = st.fractions(Fraction(1, 10**6), Fraction(10**6), max_denominator=10**6)


@st.composite
def _admissible(draw, number):
    """``(T, f_bw, f_fw, f_u, L)`` with ``T, f_fw, L > 0``, ``f_bw > f_fw``, ``f_u >= f_bw``."""
    T, f_fw, L, extra_bw, extra_u = (draw(number) for _ in range(5))
    f_bw = f_fw + extra_bw
    f_u = f_bw + (draw(st.sampled_from([0, 1])) * extra_u)  # f_u = f_bw half the time
    return T, f_bw, f_fw, f_u, L


@given(_admissible(_POS) | _admissible(_EXACT))
@settings(max_examples=200)
def test_any_admissible_tuple_constructs(values):
    T, f_bw, f_fw, f_u, L = values
    if not f_bw > f_fw:  # a float sum can round back onto f_fw: then it is refused
        with pytest.raises(ParameterError, match="f_bw > f_fw"):
            Constants(*values)
        return
    c = Constants(*values)
    assert c.astuple() == values
    assert all(type(a) is type(b) for a, b in zip(c.astuple(), values, strict=True))
    assert c.eta >= 1 and 0 < c.rho < 1


_ANY = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(10**400), 10**400),
    st.fractions(),
    st.text(max_size=12),
    st.none(),
    st.booleans(),
    st.complex_numbers(),
    st.lists(st.integers(), max_size=2),
)


@given(st.tuples(_ANY, _ANY, _ANY, _ANY, _ANY))
@settings(max_examples=300)
def test_constants_construct_or_raise_one_line_parameter_errors(values):
    """Whatever the five values, Constants is built or refuses with a one-line ParameterError."""
    try:
        c = Constants(*values)
    except ParameterError as exc:
        assert "\n" not in str(exc) and len(str(exc)) < 200
        return
    assert c.T > 0 and c.f_fw > 0 and c.L > 0 and c.f_bw > c.f_fw and c.f_u >= c.f_bw
    try:
        f = c.as_floats()
    except ParameterError as exc:
        assert "\n" not in str(exc)
        return
    assert all(math.isfinite(x) for x in f.astuple())
