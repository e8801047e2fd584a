"""wormsym.model.force: force profiles and their validation."""

import math

import pytest

from wormsym.model.force import PiecewiseConstant
from wormsym.model.params import Friction, ParameterError


def test_force_validation():
    with pytest.raises(ParameterError, match="finite"):
        PiecewiseConstant((0, 1), (math.inf,))
    with pytest.raises(ParameterError, match="increasing: break 2 = 1 is not after break 1 = 1$"):
        PiecewiseConstant((0, 1, 1), (1.0, 2.0))
    with pytest.raises(ParameterError, match="shorter than a double resolves at this time scale"):
        PiecewiseConstant((0.0, 5.0, 5.0 + 1e-300, 10.0), (1.0, 2.0, 3.0))
    with pytest.raises(ParameterError, match="n\\+1 breaks"):
        PiecewiseConstant((0, 1), (1.0, 2.0))
    assert isinstance(Friction(0.1, 1), Friction)


@pytest.mark.parametrize(
    "breaks, values, msg",
    [
        ((0, True), (1.0,), "force break 1 must be a real number, got a bool"),
        ((0, 1), (1j,), "force value 0 must be a real number"),
        ((0, 1), (None,), "force value 0 must be a real number"),
    ],
)
def test_force_entries_are_checked_by_name(breaks, values, msg):
    with pytest.raises(ParameterError, match=msg):
        PiecewiseConstant(breaks, values)


@pytest.mark.parametrize(
    "breaks, values, msg",
    [
        ((0.0, 1.0, 2.0), (1.0, math.nan), "force value 1 must be finite"),
        ((0.0, math.inf), (1.0,), "force break 1 must be finite"),
        ((0.0, 1.0, 2.0), (1.0, -math.inf), "force value 1 must be finite"),
        ((0.0, 2.0, 1.0), (1.0, 2.0), "break 2 = 1.0 is not after break 1 = 2.0"),
    ],
)
def test_all_float_entries_are_still_checked(breaks, values, msg):
    # all-float schedules take the fast path of the validation: the same refusals
    with pytest.raises(ParameterError, match=msg):
        PiecewiseConstant(breaks, values)


def test_entries_keep_their_type_and_strings_are_parsed():
    from fractions import Fraction

    f = PiecewiseConstant((0, Fraction(1, 2), 1.5), (2, 0.25))
    assert [type(x) for x in f.breaks] == [int, Fraction, float]
    assert [type(x) for x in f.values] == [int, float]
    g = PiecewiseConstant(iter(["0", "9/4"]), iter(["-1/2"]))  # one pass over iterators
    assert g.breaks == (0, Fraction(9, 4)) and g.values == (Fraction(-1, 2),)
