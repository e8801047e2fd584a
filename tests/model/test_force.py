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
