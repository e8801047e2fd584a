"""wormsym.optimize.problem: problem instances, and a gait measured on one period.

The gait is the inchworm: ``f = 0.8`` for 1 s, 0 for 7 s, then mirrored, with
``f_fw = 0.1, f_bw = 1``. By hand: the pushed block accelerates at 0.7 for 1 s, then
decelerates at 0.1 to rest at 8 s (travel 0.35 + 2.45 = 2.8) while the other is held
(its push 0.8 is inside the static band); the second half moves the other block the
same way. So X = E = 2.8 per period, nothing slides backward, the work is the forward
dissipation 0.1 (2.8 + 2.8), and P_u = W / (T X) with W half the work is the floor
f_fw / T.
"""

import pytest

from wormsym.model.params import EXCURSIONS, OBJECTIVES, Constants, ParameterError
from wormsym.optimize import bounds
from wormsym.optimize.problem import Gait, Problem, admissible, measure

INCHWORM = [[1.0, 0.8], [7.0, 0.0], [1.0, -0.8], [7.0, 0.0]]


def test_inchworm_measured_by_hand():
    prob = Problem("energy", "equal", Constants(T=16, f_bw=1.0, f_fw=0.1, f_u=5.0, L=2.8))
    g = measure(Gait([list(s) for s in INCHWORM], (0.0, 0.0), "hand"), prob)
    assert g.X == pytest.approx(2.8, rel=1e-12)
    assert g.E == pytest.approx(2.8, rel=1e-12)
    assert g.V == pytest.approx(2.8 / 16, rel=1e-12)
    assert g.P_u == pytest.approx(0.1 / 16, rel=1e-12)
    assert prob.floor == pytest.approx(0.1 / 16, rel=1e-15)
    assert g.max_force == 0.8 and g.period_error < 1e-12 and g.d_drift < 1e-12
    assert admissible(g, prob)
    assert not admissible(g, prob, L=2.0)  # E = L is required
    at_most = prob.replace(excursion="at-most", L=3.0)
    assert (at_most.excursion, at_most.L, at_most.T) == ("at-most", 3.0, 16.0)
    assert admissible(g, at_most)
    # started with x1' = 0.3 the velocities do not return: not a periodic gait
    off = measure(Gait([list(s) for s in INCHWORM], (0.3, 0.0), "off"), prob)
    assert off.period_error == pytest.approx(0.3, rel=1e-12) and not admissible(off, prob)


@pytest.mark.parametrize(
    "kwargs, msg",
    [
        (dict(problem="time"), "problem must be one of"),
        (dict(excursion="some"), "excursion must be one of"),
        (dict(T=0), "T > 0 is violated"),
        (dict(f_fw=2.0), "f_bw > f_fw is violated"),
        (dict(f_u=0.5), "f_u >= f_bw is violated"),
        (dict(L=float("nan")), "L must be finite"),
        (dict(L=1e6), "E\\(T\\) = L is infeasible"),
        (dict(T=10**400), "T must fit in a double"),
    ],
)
def test_bad_problems_name_the_condition(kwargs, msg):
    args = dict(problem="energy", excursion="equal")
    consts = dict(T=10, f_bw=1.0, f_fw=0.1, f_u=5.0, L=20)
    for k in list(kwargs):
        (args if k in args else consts)[k] = kwargs[k]
    with pytest.raises(ParameterError, match=msg) as err:
        Problem(args["problem"], args["excursion"], Constants(**consts))
    assert "\n" not in str(err.value)


def test_constants_are_held_as_floats_and_read_through():
    """Exact constants are the search's floats; ``T``... read them; E = L at the limit."""
    from fractions import Fraction

    c = Constants(T=10, f_bw=1, f_fw=Fraction(1, 10), f_u=5, L=25)
    prob = Problem("speed", "equal", c)
    assert prob.constants == Constants(10.0, 1.0, 0.1, 5.0, 25.0)
    assert all(type(x) is float for x in prob.constants.astuple())
    assert (prob.T, prob.f_bw, prob.f_fw, prob.f_u, prob.L) == (10.0, 1.0, 0.1, 5.0, 25.0)
    # kappa T^2/4, kappa = 1/(1/f_u + 1/(f_u + alpha)), alpha = (f_fw + f_bw)/2 = 0.55: the
    # old limit is now refused, the proved excursion_limit (below it) is the edge
    kT = 100 / 4 / (1 / 5 + 1 / 5.55)
    Emax = bounds.excursion_limit(10.0, 1.0, 0.1, 5.0)
    assert 64.52 < Emax < 64.53 < kT  # checked independently in tests/optimize/test_bounds.py
    assert Problem("speed", "equal", c.replace(L=Emax * (1 - 1e-9))).L < Emax
    assert Problem("speed", "at-most", c.replace(L=1e3)).L == 1e3  # E <= L: any L
    for L in (Emax * (1 + 1e-9), kT):
        with pytest.raises(ParameterError, match="infeasible.*proved largest excursion"):
            Problem("speed", "equal", c.replace(L=L))
    with pytest.raises(TypeError, match="must be a wormsym.model.params.Constants"):
        Problem("speed", "equal", (10, 1, 0.1, 5, 25))  # type: ignore[arg-type]
    assert OBJECTIVES == ("energy", "speed") and EXCURSIONS == ("equal", "at-most")
