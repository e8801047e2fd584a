"""wormsym.model.stroke: prescribed strokes, exact, periodic, piecewise quadratic."""

from fractions import Fraction as R

import pytest

from wormsym.model.params import ParameterError
from wormsym.model.stroke import Stroke


def test_points_are_piecewise_linear_and_rates_quadratic():
    s = Stroke.from_points([(0, 1), (3, R(3, 2)), (4, 1)])
    assert s.rates == (R(1, 6), R(-1, 2)) and s.curvatures == (0, 0) and s.period == 4
    assert s.jump(0) == R(1, 6) + R(1, 2) and s.jump(1) == R(-1, 2) - R(1, 6) and s.rate_jumps
    q = Stroke.from_rates(R(1), [(0, 0), (1, R(1, 2)), (3, R(-1, 2)), (4, 0)])
    # d(t) = d0 + int r: 1/4 at t = 1, then 1/4 + (1/2 - 1/2) = 1/4 at t = 3, back to 0
    assert q.values == (1, R(5, 4), R(5, 4), 1) and not q.rate_jumps
    assert q.curvatures == (R(1, 2), R(-1, 2), R(1, 2))


def test_pieces_repeat_each_period_in_absolute_time():
    s = Stroke.from_rates(R(2), [(0, 1), (1, -1), (2, 1)])
    got = list(s.pieces(R(1, 2), R(5, 2)))
    assert [(a, b) for a, b, *_ in got] == [(R(1, 2), 1), (1, 2), (2, R(5, 2))]
    a, b, d, r, q = got[0]
    # d(1/2) = 2 + 1/2 - (1/2)^2 = 9/4 on the first piece (r = 1 - 2 t, q = -2)
    assert (d, r, q) == (R(9, 4), 0, -2)
    assert got[2][2:] == (2, 1, -2)  # the next period starts again at d = 2, r = 1
    f = list(s.converted(float).pieces(0.5, 2.5))
    assert [p[:2] for p in f] == [(0.5, 1.0), (1.0, 2.0), (2.0, 2.5)]


@pytest.mark.parametrize(
    "make, msg",
    [
        (lambda: Stroke.from_points([(0, 1)]), "at least 2 points"),
        (lambda: Stroke.from_points([(1, 1), (2, 1)]), "first time must be 0"),
        (lambda: Stroke.from_points([(0, 1), (2, 2), (2, 1)]), "increase strictly"),
        (lambda: Stroke.from_points([(0, 1), (2, 2)]), "d(T) = 2 must equal d(0) = 1"),
        (lambda: Stroke.from_rates(1, [(0, 1), (2, 0)]), "r(T) = 0 must equal r(0) = 1"),
        (lambda: Stroke.from_rates(1, [(0, 1), (2, 1)]), "zero mean"),
    ],
)
def test_bad_strokes_get_one_line(make, msg):
    with pytest.raises(ParameterError, match=None) as exc:
        make()
    assert msg in str(exc.value) and "\n" not in str(exc.value)
