"""wormsym.export.exact: exact evaluation of the catalogue at a gait point."""

import pytest
from gaits import scaled_points
from hypothesis import HealthCheck, given, settings

from wormsym.export import exact
from wormsym.model.params import GaitParameters, ParameterError
from wormsym.numeric import evaluate_exact


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scaled_points())
def test_generated_exact_route_equals_the_derived_one(kw):
    """``numeric.evaluate_exact`` (the generated ``NAME_exact`` code, no derivation) gives
    exactly the values of the catalogue expressions as derived and compiled
    (``exact.evaluate``), the same names, and the same feasibility verdict."""
    p = GaitParameters(**kw)
    try:
        want = exact.evaluate(p)
    except ParameterError as exc:
        with pytest.raises(ParameterError) as got:
            evaluate_exact(p.as_dict())
        assert str(got.value) == str(exc)
        return
    assert evaluate_exact(p.as_dict()) == want


GOOD = dict(T=10, f_bw=1, f_fw="1/10", f_u=5, L=10, T1="1/3", u1=5, v1=-7, Tmin=2)


@pytest.mark.parametrize(
    "change, label",
    [
        ({"T1": 1}, "eqn_bound_final_T1"),
        ({"T1": "0.7"}, "eqn_bound_final_T1"),
        ({"u1": 1}, "eqn_bound_final_u"),
        ({"v1": -1}, "eqn_bound_final_v"),
        ({"Tmin": "0.5"}, "eqn_bound_final_Tmin"),
    ],
)
def test_infeasible_gait_names_bound(change, label):
    p = GaitParameters(**{**GOOD, **change})
    with pytest.raises(ParameterError, match=label):
        exact.evaluate(p)
