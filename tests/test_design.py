"""The design pipeline (:mod:`wormsym.design`) at points the package itself accepts.

A report said the class formula ``P_u`` undercuts the friction floor ``f_fw/T`` (proved
for every periodic gait) at points the package accepts. The points are drawn here as a
user of the package would: inside the intervals that the generated evaluators return,
feasibility and ``E_min <= L <= E_max`` decided by :mod:`wormsym.numeric`, then built
and simulated by :func:`wormsym.design.simulate_gait` (what ``wormsym simulate`` and
``wormsym.optimize.paper_class`` run). The expected values come from the simulator,
never from the formulas; the floor comes from the proof (``wormsym.optimize.bounds``).
The undercut exists only where ``L`` is *not* attainable, where ``P_u`` is the value of
no gait (register ``unlabelled:STEP5_attainability``; ``test_unattainable_P_u_undercuts``).
"""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from wormsym import numeric
from wormsym.design import simulate_gait
from wormsym.model.params import ParameterError

#: relative positions strictly inside each interval (a point on a closed bound is
#: feasible, but the float band of 1e-12 there is not what is tested here)
ratios = st.floats(1e-3, 1 - 1e-3)


def _place(T, fb, ff, fu, r1, ru, rv, rt, rl):
    """A point from relative positions in the intervals the package's evaluators give."""
    c = dict(T=T, f_bw=fb, f_fw=ff, f_u=fu, L=1.0)
    T1 = r1 * float(numeric.T1_hi(**c))
    lo, hi = float(numeric.u1_lo(**c, T1=T1)), float(numeric.u1_hi(**c, T1=T1))
    u1 = lo + ru * (hi - lo)
    lo, hi = float(numeric.v1_lo(**c, T1=T1, u1=u1)), float(numeric.v1_hi(**c, T1=T1, u1=u1))
    v1 = lo + rv * (hi - lo)
    lo, hi = float(numeric.Tmin_lo(**c, T1=T1, u1=u1)), float(numeric.Tmin_hi(**c, T1=T1, u1=u1))
    Tmin = lo + rt * (hi - lo)
    q = dict(c, T1=T1, u1=u1, v1=v1, Tmin=Tmin)
    El, Eh = float(numeric.E_min(**q)), float(numeric.E_max(**q))
    q["L"] = El + rl * (Eh - El)
    return q


@given(
    T=st.sampled_from([1.0, 10.0, 37.5]),
    fb=st.sampled_from([0.5, 1.0, 3.0]),
    rho=st.floats(0.02, 0.95),
    eta=st.floats(1.05, 12.0),
    r1=ratios,
    ru=ratios,
    rv=ratios,
    rt=ratios,
    rl=st.sampled_from([0.0, 1.0]) | ratios,
)
def test_accepted_points_P_u_is_simulated_and_above_floor(T, fb, rho, eta, r1, ru, rv, rt, rl):
    """At a point the package accepts with L attainable: the package's P_u is at least
    the floor f_fw/T, equals the simulated P_u of the design gait (1e-9 relative), and
    the simulated gait runs the derived mode sequence 1-6 with the derived durations."""
    ff, fu = rho * fb, eta * fb
    q = _place(T, fb, ff, fu, r1, ru, rv, rt, rl)
    try:
        vals = numeric.evaluate_point(**q)  # the package's feasibility decision
    except ParameterError:
        return  # a point the package refuses is not a claim of the package
    if not vals["L_attainable"]:
        return
    floor = ff / T
    assert vals["P_u_floor"] == pytest.approx(floor, rel=1e-12)
    assert vals["P_u"] >= floor * (1 - 1e-12)
    run = simulate_gait({k: Fraction(v) for k, v in q.items()}, "optimal", exact=False)
    assert run.meets_L
    s = run.summary()
    assert s["P_u"] == pytest.approx(vals["P_u"], rel=1e-9)
    assert s["E"] == pytest.approx(q["L"], rel=1e-9)
    assert s["period_error"] <= 1e-9 * max(1.0, abs(q["u1"]) + abs(q["v1"]))
    # the cases of TABLE I (a block held exactly at its threshold, as by an f_bw arc at
    # the start of case 3 or 6, moves as in the case: zero velocity, zero acceleration)
    assert [m["case"] for m in s["modes"]] == [1, 2, 3, 4, 5, 6]
    t2, t3, Th = q["T1"], q["T1"] + vals["T2"], T / 2
    np.testing.assert_allclose(s["switch_times"], [t2, t3, Th, Th + t2, Th + t3], rtol=1e-9)


#: the minimal reproducer of the report (exact rationals): STEP 4 feasible, L below E_min
REPRO = dict(
    T=Fraction(10),
    f_bw=Fraction(1),
    f_fw=Fraction(1, 10),
    f_u=Fraction(5),
    L=Fraction(20),
    T1=Fraction(1, 3),
    u1=Fraction(5),
    v1=Fraction(-6),
    Tmin=Fraction(2),
)


def test_unattainable_P_u_undercuts():
    """Where L is outside [E_min, E_max] the formula's W_T is negative: no periodic gait
    has that work (the actuator work of a period is the friction dissipation, >= 0), and
    the gait the package builds there (constant H and I) has another excursion and a
    P_u above the floor, measured by the exact simulator."""
    vals = numeric.evaluate_point(**REPRO)
    assert not vals["L_attainable"]
    assert vals["E_min"] > float(REPRO["L"])
    assert vals["W_T"] < 0 and vals["P_u"] < 0 < vals["P_u_floor"]
    run = simulate_gait(REPRO, "optimal", method="exact", exact=False)
    s = run.summary()
    assert not run.meets_L and s["E"] > float(REPRO["L"])
    assert s["W"] > 0  # the work of a simulated period: its dissipation
    assert s["P_u"] >= float(REPRO["f_fw"] / REPRO["T"])
