"""wormsym.model.labels: the label tables agree with the catalogue."""


def test_gait_bounds_rows_name_every_parameter_of_their_formulas():
    """Each row's ``needs`` of labels.GAIT_BOUNDS is exactly the variable and the
    parameters of its two bound formulas (from the catalogue), so that
    ``bounds.feasible_intervals`` never substitutes a point missing one of them."""
    from wormsym.model.labels import GAIT_BOUNDS
    from wormsym.numeric import ARGS

    for var, needs, lo_name, hi_name, _open in GAIT_BOUNDS:
        want = {var, *ARGS[hi_name], *(ARGS[lo_name] if lo_name else ())}
        assert set(needs) == want, (var, sorted(want - set(needs)), sorted(set(needs) - want))


def test_check_point_rules_bounds_and_intervals():
    """``check_point``: the constant rules in order (their messages), then each gait
    bound (T1's open, the others closed) with its label and interval; the intervals are
    returned, T1's lower end the given ``zero``."""
    from fractions import Fraction

    import pytest

    from wormsym.model.labels import ETA_MESSAGE, check_point
    from wormsym.model.params import ParameterError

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
