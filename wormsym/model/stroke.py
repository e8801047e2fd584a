"""Prescribed strokes: the distance between two blocks as a periodic function of time.

A length actuator (``[[actuator]] kind = "length"`` in a model file,
:mod:`wormsym.model.crawler`) prescribes ``d(t) = x_{k+1}(t) - x_k(t)`` instead of a
force. One period ``[0, T]`` is cut at ``0 = t_0 < t_1 < ... < t_m = T``; on piece ``j``,
with ``s = t - t_j``,

    d(t) = d_j + r_j s + q_j s^2 / 2

(``d_j = d(t_j)``, ``r_j`` the rate just after ``t_j``, ``q_j`` the constant second
derivative). Two forms are read:

- ``points = [[t, d], ...]``: piecewise linear through the points (``q_j = 0``); the rate
  jumps at every corner.
- ``d0`` and ``rates = [[t, r], ...]``: piecewise quadratic with a continuous,
  piecewise-linear rate through the points (``r(0) = r(T)``) and zero mean (``int_0^T r
  dt = 0``, so that ``d(T) = d(0) = d0``).

In both the times run from ``0`` to the period, strictly increasing, and the stroke is
periodic: ``d(T) = d(0)``. Everything is exact (Fractions).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction

from wormsym.model.params import ParameterError, shorten

#: The two forms of a stroke in a model file.
STROKE_FORMS = ("points", "rates")


def _check_times(ts: tuple) -> None:
    """At least two times, the first 0, strictly increasing (one line naming the rule)."""
    if len(ts) < 2:
        raise ParameterError("a stroke needs at least 2 points (t = 0 and t = the period)")
    if ts[0] != 0:
        raise ParameterError(f"a stroke's first time must be 0, got {shorten(ts[0])}")
    for j in range(len(ts) - 1):
        if not ts[j + 1] > ts[j]:
            raise ParameterError(
                f"a stroke's times must increase strictly: t[{j + 1}] = {shorten(ts[j + 1])} "
                f"after t[{j}] = {shorten(ts[j])}"
            )


@dataclass(frozen=True)
class Stroke:
    """One period of a prescribed distance ``d(t)``, piecewise quadratic.

    Parameters
    ----------
    times : tuple of Fraction
        ``0 = t_0 < ... < t_m = T``.
    values : tuple of Fraction
        ``d(t_j)``, ``m + 1`` of them, the first equal to the last.
    rates : tuple of Fraction
        ``r_j``, the rate just after ``t_j`` (``m`` of them).
    curvatures : tuple of Fraction
        ``q_j``, the second derivative on piece ``j`` (``m`` of them; all 0 for
        ``points``).
    form : str
        ``"points"`` or ``"rates"``: how it was written.
    """

    times: tuple[Fraction, ...]
    values: tuple[Fraction, ...]
    rates: tuple[Fraction, ...]
    curvatures: tuple[Fraction, ...]
    form: str = "points"

    def __post_init__(self) -> None:
        m = len(self.times) - 1
        if len(self.values) != m + 1 or len(self.rates) != m or len(self.curvatures) != m:
            raise ParameterError("a stroke has m + 1 times and values, m rates and curvatures")
        _check_times(self.times)
        if self.values[0] != self.values[-1]:
            raise ParameterError(
                f"a stroke is periodic: d(T) = {shorten(self.values[-1])} must equal d(0) = "
                f"{shorten(self.values[0])}"
            )

    @classmethod
    def from_points(cls, points: list[tuple[Fraction, Fraction]]) -> Stroke:
        """Piecewise linear through ``[(t, d), ...]`` (t from 0 to the period)."""
        ts = tuple(Fraction(t) for t, _ in points)
        ds = tuple(Fraction(d) for _, d in points)
        _check_times(ts)
        m = len(ts) - 1
        rates = tuple((ds[j + 1] - ds[j]) / (ts[j + 1] - ts[j]) for j in range(m))
        return cls(ts, ds, rates, (Fraction(0),) * m, "points")

    @classmethod
    def from_rates(cls, d0: Fraction, points: list[tuple[Fraction, Fraction]]) -> Stroke:
        """Piecewise quadratic from ``d(0) = d0`` and a continuous piecewise-linear rate.

        ``points = [(t, r), ...]``, t from 0 to the period, ``r(0) = r(T)``, zero mean.
        """
        ts = tuple(Fraction(t) for t, _ in points)
        rs = tuple(Fraction(r) for _, r in points)
        _check_times(ts)
        if rs[0] != rs[-1]:
            raise ParameterError(
                f"a stroke's rate is periodic: r(T) = {shorten(rs[-1])} must equal r(0) = "
                f"{shorten(rs[0])}"
            )
        m = len(ts) - 1
        ds = [Fraction(d0)]
        qs = []
        for j in range(m):
            h = ts[j + 1] - ts[j]
            qs.append((rs[j + 1] - rs[j]) / h)
            ds.append(ds[-1] + (rs[j] + rs[j + 1]) * h / 2)
        if ds[-1] != ds[0]:
            raise ParameterError(
                f"a stroke's rate must have zero mean (int r dt = {shorten(ds[-1] - ds[0])} "
                "over the period, so d(T) != d(0))"
            )
        return cls(ts, tuple(ds), rs[:-1], tuple(qs), "rates")

    @property
    def period(self) -> Fraction:
        """``T = t_m``."""
        return self.times[-1]

    @property
    def start(self) -> Fraction:
        """``d(0)``."""
        return self.values[0]

    @property
    def rate_jumps(self) -> bool:
        """Whether the rate jumps somewhere (a corner of ``points``; never for ``rates``)."""
        return any(self.jump(j) != 0 for j in range(len(self.rates)))

    def jump(self, j: int) -> Fraction:
        """The rate's jump at ``t_j``: ``r_j`` minus the rate just before (periodic)."""
        m = len(self.rates)
        i = (j - 1) % m
        before = self.rates[i] + self.curvatures[i] * (self.times[i + 1] - self.times[i])
        return self.rates[j % m] - before

    def pieces(self, t0: Fraction, t1: Fraction) -> Iterator[tuple]:
        """``(a, b, d_a, r_a, q)`` per piece of ``[t0, t1]`` in absolute time, in order.

        ``d_a``, ``r_a`` are ``d`` and its rate just after ``a``; ``q`` the second
        derivative on ``[a, b]``. The cuts are the stroke's breaks (repeated each period)
        and the ends.
        """
        T = self.period
        # the period holding t0 (floats: one earlier, as rounding may overshoot; its
        # pieces before t0 are skipped)
        k = (t0 // T) if not isinstance(t0, float) else int(t0 // T) - 1
        t = t0
        while t < t1:
            base = k * T
            for j in range(len(self.rates)):
                a, b = base + self.times[j], base + self.times[j + 1]
                if b <= t:
                    continue
                lo, hi = max(a, t), min(b, t1)
                if hi <= lo:
                    break
                s = lo - a
                q = self.curvatures[j]
                yield (
                    lo,
                    hi,
                    self.values[j] + self.rates[j] * s + q * s * s / 2,
                    self.rates[j] + q * s,
                    q,
                )
                t = hi
                if t >= t1:
                    return
            k += 1

    def converted(self, conv) -> Stroke:
        """The same stroke with every number passed through ``conv`` (``float``)."""
        return Stroke(
            tuple(map(conv, self.times)),
            tuple(map(conv, self.values)),
            tuple(map(conv, self.rates)),
            tuple(map(conv, self.curvatures)),
            self.form,
        )
