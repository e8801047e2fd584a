"""wormsym.model.labels: the label tables agree with the catalogue."""

from fractions import Fraction


def test_gait_bounds_rows_name_every_parameter_of_their_formulas():
    """Each row's ``needs`` of labels.GAIT_BOUNDS is exactly the variable and the
    parameters of its two bound formulas (from the catalogue), so that
    ``bounds.feasible_intervals`` never substitutes a point missing one of them."""
    from wormsym.model.labels import GAIT_BOUNDS
    from wormsym.numeric import ARGS

    for var, needs, lo_name, hi_name, _open in GAIT_BOUNDS:
        want = {var, *ARGS[hi_name], *(ARGS[lo_name] if lo_name else ())}
        assert set(needs) == want, (var, sorted(want - set(needs)), sorted(set(needs) - want))


def test_show_number_is_g_format_and_never_overflows():
    """Floats, ints and rationals to ``digits`` significant digits; beyond a double's range
    (or below it) the same form from the exact value, written out by hand here."""
    import sympy as sp

    from wormsym.model.labels import show_number

    assert show_number(0.1) == "0.1"
    assert show_number(Fraction(1, 3)) == "0.333333333333"
    assert show_number(Fraction(1, 3), 15) == "0.333333333333333"
    assert show_number(sp.Rational(2, 3), 3) == "0.667"
    assert show_number(-(10**20)) == "-1e+20"
    assert show_number(0) == "0" and show_number(0.0) == "0"
    assert show_number(Fraction(10**400)) == "1e+400"
    assert show_number(Fraction(-3 * 10**400, 2), 15) == "-1.5e+400"
    assert show_number(Fraction(10**400, 3), 4) == "3.333e+399"
    assert show_number(sp.Rational(2 * 10**400, 3), 3) == "6.67e+399"
    assert show_number(10**400) == "1e+400"
    assert show_number(Fraction(1, 10**400)) == "1e-400"  # not rounded to 0
    assert show_number(float("inf")) == "inf"
    assert show_number(None) == "none"
    assert show_number(True) == "True" and show_number("abc") == "abc"
    assert show_number(object) == str(object)
