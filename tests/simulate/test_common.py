"""wormsym.simulate.common: the checks shared by the simulation routes."""

import math

import pytest

from wormsym.model.params import Friction, ParameterError
from wormsym.simulate.common import (
    SimulationError,
    as_friction,
    check_span,
    check_state,
    check_tolerance,
    sign,
    to_float,
)


def test_simulation_error_is_a_parameter_error_and_a_runtime_error():
    assert issubclass(SimulationError, ParameterError)
    assert issubclass(SimulationError, RuntimeError)


def test_sign():
    assert [sign(x) for x in (-2.5, -0.0, 0, 1e-300, 7)] == [-1, 0, 0, 1, 1]


def test_to_float_names_the_quantity_beyond_the_float_range():
    assert to_float("x", 3) == 3.0
    for big in (10**400, math.inf, math.nan):
        with pytest.raises(ParameterError, match="^mass = .* outside the float range"):
            to_float("mass", big)


def test_friction_state_span_tolerance():
    fr = as_friction((0.1, 1.0))
    assert isinstance(fr, Friction) and as_friction(fr) is fr
    with pytest.raises(ParameterError, match="^friction: "):
        as_friction((2.0, 1.0))
    with pytest.raises(ParameterError, match="must be a Friction or a tuple"):
        as_friction(None)
    assert check_state((0, 1, 2, 3)) == (0.0, 1.0, 2.0, 3.0)
    with pytest.raises(ParameterError, match="got 3 values"):
        check_state((0, 1, 2))
    with pytest.raises(ParameterError, match="must be finite"):
        check_state((0, 0, math.inf, 0))
    assert check_span(0, 2) == (0.0, 2.0)
    with pytest.raises(ParameterError, match="empty"):
        check_span(2, 2)
    assert check_tolerance("rtol", 1e-8) == 1e-8
    for bad in (0, -1.0, math.nan, True, "1e-8"):
        with pytest.raises(ParameterError, match="rtol must be a positive number"):
            check_tolerance("rtol", bad)
