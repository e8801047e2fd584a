"""wormsym.simulate.run: ``simulate`` -- the derived gait reproduced, bad input refused."""

import math

import numpy as np
import pytest
import sympy as sp
from gaits import integrals_of_force, points
from hypothesis import given
from hypothesis import strategies as st
from pipeline import _run

from wormsym.derive import excursion, performance
from wormsym.model.params import ParameterError
from wormsym.model.symbols import JH, JI, T1, JGa, JGb, T, Tmin, u1, v1
from wormsym.simulate import PiecewiseConstant, simulate
from wormsym.simulate.result import summary

REL = 1e-9


def _J_from_arcs(p, arcs):
    from direct import t as ts

    segs = [(sp.Rational(a), sp.Rational(b), sp.Rational(F) + 0 * ts) for a, b, F in arcs]
    j = integrals_of_force(p, segs)
    return {JH: j["J_H"], JGa: j["J_Ga"], JGb: j["J_Gb"], JI: j["J_I"]}


@given(points, st.sampled_from(["constant", "optimal"]))
def test_simulator_reproduces_the_derived_gait(p, kind):
    """Modes 1-6 with durations T1, T2, T3; periodic (d, v, u); X, V, W, E(T) of the
    derived formulas; work = dissipation -- all to 1e-9 relative."""
    r, arcs = _run(p, kind)
    s = summary(r, float(p[T]))
    modes = [m for m in s["modes"]]
    assert [m["case"] for m in modes] == [1, 2, 3, 4, 5, 6]
    want = [float(p[T1]), float(p["T2"]), float(p["T3"])] * 2
    got = [m["end"] - m["start"] for m in modes]
    np.testing.assert_allclose(got, want, rtol=REL, atol=REL * float(p[T]))
    scale = max(abs(float(p[u1])), abs(float(p[v1])), 1.0) * float(p[T])
    assert s["period_error"] <= REL * scale
    pf = performance.derive()
    np.testing.assert_allclose(s["X"], float(pf.X.subs(p.vals)), rtol=REL)
    np.testing.assert_allclose(s["V"], float(pf.V.subs(p.vals)), rtol=REL)
    J = _J_from_arcs(p, arcs)
    W_formula = float(pf.W_T.subs(p.vals).subs(J))
    np.testing.assert_allclose(s["W"], W_formula, rtol=REL, atol=REL * scale)
    E_formula = float(excursion.derive().E.subs(p.vals).subs(J))
    np.testing.assert_allclose(s["E"], E_formula, rtol=REL)
    np.testing.assert_allclose(s["actuator_work"], s["dissipation"], rtol=REL, atol=REL * scale)
    np.testing.assert_allclose(s["t_dmin"], float(p[T1] + p[Tmin]), rtol=REL)


@pytest.mark.parametrize(
    "kwargs, msg",
    [
        (dict(friction=(0.0, 1.0)), "f_fw > 0"),
        (dict(friction=(2.0, 1.0)), "f_bw >= f_fw"),
        (dict(friction=(0.1, 1.0, -1.0, 1.0)), "m1 > 0"),
        (dict(t_span=(1.0, 1.0)), "empty"),
        (dict(t_span=(0.0, math.inf)), "finite"),
        (dict(y0=(0, 0, math.nan, 0)), "finite"),
        (dict(force=lambda t: math.nan, route="ivp"), "not finite"),
        (dict(route="rk4"), "route must be 'double' or 'ivp'"),
        (dict(route="exact"), "route must be 'double' or 'ivp'"),  # a former spelling
        (dict(route="rational"), "'rational' runs crawler models"),
        (dict(force=lambda t: 1.0), "PiecewiseConstant"),
    ],
)
def test_bad_input(kwargs, msg):
    args = dict(
        friction=(0.1, 1.0),
        force=PiecewiseConstant((0, 1), (2.0,)),
        y0=(0, 0, 0, 0),
        t_span=(0.0, 1.0),
    )
    args.update(kwargs)
    with pytest.raises(ParameterError, match=msg):
        simulate(**args)


def test_long_spans_and_overflow_are_refused_before_work():
    import warnings

    from wormsym.simulate import SimulationError

    periodic = PiecewiseConstant((0, 1, 2), (1.0, -1.0), periodic=True)
    with pytest.raises(ParameterError, match="at most 1000000"):
        simulate((0.1, 1.0), periodic, (0, 0, 0, 0), t_span=(0, 1e9))
    with pytest.raises(ParameterError, match="at most 1000000"):
        simulate((0.1, 1.0), periodic, (0, 0, 0, 0), t_span=(0, 1e9), route="ivp")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning reaches the user
        for route in ("double", "ivp"):
            for big in (1e300, 1e200):
                huge = PiecewiseConstant((0, 5, 10), (big, -big), periodic=True)
                with pytest.raises(SimulationError, match="float range"):
                    simulate((0.1, 1.0), huge, (0, 0, 0, 0), periods=1, route=route)


@pytest.mark.parametrize(
    "kwargs, msg",
    [
        (dict(friction=(True, 1.0)), "f_fw must be a real number, got a bool"),
        (dict(friction=(0.1, 1j)), "f_bw must be a real number"),
        (dict(friction=(0.1, None)), "f_bw must be a real number"),
        (dict(y0=(0, 0, True, 0)), "y0 \\(x1'\\) must be a real number, got a bool"),
        (dict(y0=(0, 0, 1j, 0)), "y0 \\(x1'\\) must be a real number"),
        (dict(y0=(None, 0, 0, 0)), "y0 \\(x1\\) must be a real number"),
        (dict(force=PiecewiseConstant((0, 1), (2.0,)), periods=2, t_span=None), "periodic"),
        (dict(rtol=True, route="ivp"), "rtol must be a positive number"),
    ],
)
def test_bad_input_names_the_argument(kwargs, msg):
    args = dict(
        friction=(0.1, 1.0),
        force=PiecewiseConstant((0, 1), (2.0,)),
        y0=(0, 0, 0, 0),
        t_span=(0.0, 1.0),
    )
    args.update(kwargs)
    with pytest.raises(ParameterError, match=msg):
        simulate(**args)
