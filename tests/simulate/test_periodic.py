"""wormsym.simulate.periodic: the periodic orbit by shooting."""

import numpy as np
import pytest
import sympy as sp
from gaits import points
from hypothesis import given
from pipeline import _run

from wormsym.derive import performance
from wormsym.design import period_force
from wormsym.model.params import ParameterError
from wormsym.model.symbols import T, f_bw, f_fw
from wormsym.simulate import PiecewiseConstant, periodic_orbit


@given(points)
def test_periodic_orbit_recovers_gait_velocities(p):
    """Shooting from a distant guess finds the orbit; it has the derived V."""
    r, arcs = _run(p, "constant")
    force = period_force(arcs, sp.Rational(p[T]))
    fr = (float(p[f_fw]), float(p[f_bw]))
    po = periodic_orbit(fr, force, guess=(1.0, 1.0))
    assert po.residual < 1e-9
    pf = performance.derive()
    np.testing.assert_allclose(po.V, float(pf.V.subs(p.vals)), rtol=1e-9)
    np.testing.assert_allclose(po.work_per_period, r.actuator_work, rtol=1e-8, atol=1e-9)
    assert abs(po.d_drift) < 1e-8


def test_periodic_orbit_needs_periodic_force():
    with pytest.raises(ParameterError, match="periodic"):
        periodic_orbit((0.1, 1.0), PiecewiseConstant((0, 1), (1.0,)))
