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
