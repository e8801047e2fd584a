"""wormsym.export.errors: the rounding-error model and its scalar tier, by hand-worked cases."""

import pytest
import sympy as sp

from wormsym.export import errors


def test_a_polynomial_node_has_the_gamma_bound_of_its_roundings():
    """``x*y + 3``: ``x``, ``y`` one rounding each, ``*`` one, ``+`` one (3 is exact), so
    ``k = 4`` on the absolute values ``A_x A_y + 3``; a non-dyadic 1/3 counts one more."""
    x, y = sp.symbols("x y", real=True)
    ax, ay = (sp.Symbol(f"A_{n}", nonnegative=True) for n in "xy")
    m = errors.error_model(x * y + 3)
    assert m.poly and m.k == 4 and m.deg == 2
    assert m.M == ax * ay + 3
    u = 2.0**-53
    assert float(sp.cancel(m.abs_err() / (ax * ay + 3))) == pytest.approx(
        4 * u / (1 - 4 * u), rel=1e-15
    )
    assert errors.error_model(x * y + sp.Rational(1, 3)).k == 4  # max(2 + 1, 1) + 1
    assert errors.error_model(x**3).deg == 3


def test_a_quotient_adds_relative_errors():
    """``x / y``: each input one rounding, the division one, ``y**-1`` two more: the
    relative bound is ``(2*2 + 1 + 1 + 2) u`` times ``|x/y|``."""
    x, y = sp.symbols("x y", real=True)
    m = errors.error_model(x / y)
    assert not m.poly and m.deg == 2
    u = 2.0**-53
    assert sp.simplify(m.err / sp.Abs(x / y) - 8 * u) == 0


def test_value_and_bound_doubles_the_model():
    from wormsym.export.catalog import catalog

    f = next(f for f in catalog() if f.name == "T2")
    value, bound, deg = errors.value_and_bound(f)
    assert value == f.code
    assert sp.simplify(bound - errors._SAFETY * errors.error_model(f.code).abs_err()) == 0
    assert deg >= 1 and errors.EXP_BUDGET // deg > 0


def test_scalarise_puts_the_extreme_magnitudes_where_the_bound_is_monotone():
    """An upper bound over all entries: ``max |q|`` in numerators, ``min |q|`` under a
    negative power, the ``A_x`` as they are; a negative number or an ``A_x`` under a
    negative power (not monotone the right way) is refused."""
    A = sp.Symbol("A_T", nonnegative=True)
    q, r = sp.symbols("q r")
    spans = {}

    def span(e):
        return spans.setdefault(e, (sp.Symbol(f"lo_{e}"), sp.Symbol(f"hi_{e}")))

    got = errors.scalarise(3 * A / sp.Abs(q) + A**2 * sp.Max(sp.Abs(r), 2), True, span)
    assert got == 3 * A / spans[q][0] + A**2 * sp.Max(spans[r][1], 2)
    for bad in (A - sp.Abs(q), 1 / (A + sp.Abs(q)), sp.sqrt(sp.Abs(q))):
        with pytest.raises(errors.NoScalarError):
            errors.scalarise(bad, True, span)


def test_ratio_to_value_is_proved_not_guessed():
    x, y = sp.symbols("x y", real=True)
    value = (x + y) / (2 * x)
    assert errors.ratio_to_value(-(x + y) / x, value) == sp.Rational(-1, 2)
    assert errors.ratio_to_value((2 * x + 2 * y) / (4 * x**2) * x, value) == 1
    assert errors.ratio_to_value((x + 2 * y) / x, value) is None  # not proportional
    assert errors.ratio_to_value(x, value) is None
