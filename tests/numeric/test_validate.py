"""wormsym.numeric.validate: input validation and the error-bounded value behind numeric."""

import math
from fractions import Fraction

import numpy as np
import pytest

from wormsym.model.labels import FEAS_REL
from wormsym.model.params import ParameterError
from wormsym.numeric import validate

#: the README's example point (T1 = 10/33, u1 = 15/4, Tmin = 459/220)
KW = dict(T=10, f_bw=1, f_fw=Fraction(1, 10), f_u=5, L=28, T1=Fraction(10, 33))


def test_call_bounds_the_value_of_a_simple_formula():
    # X = T u1 + T T1 d / 2 - T^2 f_fw d / (4 s) with d = f_bw - f_fw, s = f_bw + f_fw
    u1 = Fraction(15, 4)
    d, s = 1 - Fraction(1, 10), 1 + Fraction(1, 10)
    want = 10 * u1 + 10 * Fraction(10, 33) * d / 2 - 100 * Fraction(1, 10) * d / (4 * s)
    kw = {k: KW[k] for k in ("T", "f_bw", "f_fw", "T1")}
    got = validate.call("X", "raise", {**kw, "u1": u1})
    assert abs(got - float(want)) <= 1e-10 * abs(float(want))


def test_call_names_missing_parameters_and_ignores_the_placeholder():
    with pytest.raises(TypeError, match=r"X\(\) needs u1"):
        kw = {"T": 10, "f_bw": 1, "f_fw": 0.1, "T1": 0.3, "u1": validate.NEEDED}
        validate.call("X", "raise", kw)


def test_violations_and_the_nan_mode():
    bad = dict(T=10, f_bw=1, f_fw=2, T1=0.3, u1=1.0)  # f_fw > f_bw: violated
    assert bool(validate.violations(**bad))
    assert math.isnan(validate.call("X", "nan", bad))
    with pytest.raises(ParameterError, match="f_bw >= f_fw is violated"):
        validate.call("X", "raise", bad)
    arr = validate.violations(T=10, f_bw=1, f_fw=np.array([0.1, 2.0]))
    assert arr.tolist() == [False, True]
    with pytest.raises(ValueError, match="invalid must be"):
        validate.call("X", "skip", bad)


def test_the_band_is_the_one_declared_value():
    assert validate.FEAS_REL == FEAS_REL == 1e-12


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_non_finite_entry_of_a_large_grid_is_found(bad):
    """Above the coarse tier's size finiteness is read off min and max: one NaN or
    infinite entry among 10^4 still raises, or is the only NaN with ``invalid="nan"``."""
    T1 = np.linspace(0.1, 0.5, 10_000)
    T1[1234] = bad
    kw = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0)
    with pytest.raises(ParameterError, match="T1 must be finite"):
        validate.call("T3", "raise", {**kw, "T1": T1})
    out = validate.call("T3", "nan", {**kw, "T1": T1})
    assert np.flatnonzero(np.isnan(out)).tolist() == [1234]
