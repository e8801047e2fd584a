"""Actuator force profiles ``f(t)``, the simulator's input (signed, as in ``eqn_dyn``).

Data of the model layer: :mod:`wormsym.simulate` takes these profiles (and re-exports
:class:`PiecewiseConstant` and ``Profile``).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction

from wormsym.model.params import Number, ParameterError, as_number, shorten

#: Most force segments a simulation may cover (per actuator), checked before any work.
MAX_SEGMENTS = 1_000_000


def _plain(xs: tuple) -> bool:
    """Every entry a finite float, an int (not a bool) or a Fraction: ``as_number`` keeps it."""
    kinds = set(map(type, xs))
    if not kinds <= {float, int, Fraction}:
        return False
    return float not in kinds or all(map(math.isfinite, (x for x in xs if type(x) is float)))


def to_float(name: str, x: object) -> float:
    """``float(x)``, or a :class:`ParameterError` naming ``name`` beyond the float range."""
    try:
        y = float(x)  # type: ignore[arg-type]
    except OverflowError:
        y = math.inf
    if not math.isfinite(y):
        raise ParameterError(f"{name} = {x!s:.40} is outside the float range of this route")
    return y


@dataclass(frozen=True)
class PiecewiseConstant:
    """A piecewise-constant force, optionally periodic.

    Parameters
    ----------
    breaks : sequence of numbers
        Increasing times ``b_0 < b_1 < ... < b_n``; the force is ``values[k]`` on
        ``[b_k, b_{k+1})``.
    values : sequence of numbers
        ``n`` finite force values (signed: ``f > 0`` pushes the blocks apart).
    periodic : bool, default False
        Repeat with period ``b_n - b_0``; otherwise the force is 0 outside.

    Notes
    -----
    Numbers keep their type: ints and :class:`~fractions.Fraction` stay exact (the
    exact simulator then runs in rational arithmetic), floats stay floats; strings
    such as ``"9/4"`` are parsed exactly. Bools, complex numbers and ``None`` are
    rejected with a message naming the entry.
    """

    breaks: tuple[Number, ...]
    values: tuple[Number, ...]
    periodic: bool = False

    def __post_init__(self) -> None:
        try:
            b, v = tuple(self.breaks), tuple(self.values)
            # fast path (long schedules): finite floats, ints and Fractions are kept as they are
            if not (_plain(b) and _plain(v)):
                b = tuple(as_number(f"force break {i}", x) for i, x in enumerate(b))
                v = tuple(as_number(f"force value {i}", x) for i, x in enumerate(v))
        except TypeError:
            raise ParameterError("force breaks and values must be sequences of numbers") from None
        if len(b) < 2 or len(v) != len(b) - 1:
            raise ParameterError(
                "a piecewise-constant force needs n+1 breaks and n values "
                f"(got {len(b)} breaks, {len(v)} values)"
            )
        bad = next((i for i in range(1, len(b)) if not b[i] > b[i - 1]), None)
        if bad is not None:
            why = (
                " (a segment shorter than a double resolves at this time scale)"
                if isinstance(b[bad], float) and b[bad] == b[bad - 1] and b[bad] != 0
                else ""
            )
            raise ParameterError(
                f"force breaks must be strictly increasing: break {bad} = {shorten(b[bad])} "
                f"is not after break {bad - 1} = {shorten(b[bad - 1])}{why}"
            )
        if not math.isfinite(float(b[-1] - b[0])):
            raise ParameterError("the force's span b_n - b_0 must be finite")
        if not isinstance(self.periodic, bool):
            raise ParameterError(f"periodic must be a bool, got {self.periodic!r}")
        object.__setattr__(self, "breaks", b)
        object.__setattr__(self, "values", v)

    def as_float(self) -> PiecewiseConstant:
        """The same force with float breaks and values (ParameterError beyond the range)."""
        return PiecewiseConstant(
            tuple(to_float(f"force break {i}", x) for i, x in enumerate(self.breaks)),
            tuple(to_float(f"force value {i}", x) for i, x in enumerate(self.values)),
            self.periodic,
        )

    def converted(self, conv: Callable[[Number], Number]) -> PiecewiseConstant:
        """The same force with ``conv`` applied to every break and value.

        Already validated: no second check; ``self`` if nothing changes.
        """
        b = tuple(conv(x) for x in self.breaks)
        v = tuple(conv(x) for x in self.values)
        if all(type(x) is type(y) for x, y in zip(b + v, self.breaks + self.values, strict=True)):
            return self
        out = object.__new__(PiecewiseConstant)
        object.__setattr__(out, "breaks", b)
        object.__setattr__(out, "values", v)
        object.__setattr__(out, "periodic", self.periodic)
        return out

    def count_segments(self, t0: Number, t1: Number) -> int:
        """An upper bound on ``len(self.segments(t0, t1))``, computed without building it."""
        n = len(self.values)
        if not self.periodic:
            return n + 2
        periods = (float(t1) - float(t0)) / float(self.period)
        if not math.isfinite(periods) or periods > 1e15:
            return MAX_SEGMENTS + 1 + n  # beyond any limit
        return (math.floor(periods) + 2) * n

    def check_segments(self, t0: Number, t1: Number, name: str = "the force") -> None:
        """Refuse a span of more than :data:`MAX_SEGMENTS` segments, before any work."""
        n = self.count_segments(t0, t1)
        if n > MAX_SEGMENTS:
            raise ParameterError(
                f"{name} has about {n:.3g} constant segments on [{float(t0):.6g}, "
                f"{float(t1):.6g}]; at most {MAX_SEGMENTS} are simulated (shorten the span)"
            )

    @property
    def period(self) -> float:
        """``b_n - b_0``."""
        return self.breaks[-1] - self.breaks[0]

    def segments(self, t0: Number, t1: Number) -> list[tuple[Number, Number, Number]]:
        """``[(a, b, value), ...]`` covering ``[t0, t1]`` with constant force on each.

        Raises :class:`~wormsym.model.params.ParameterError` for more than
        :data:`MAX_SEGMENTS` segments (checked before the list is built).
        """
        self.check_segments(t0, t1)
        out: list[tuple[Number, Number, Number]] = []
        b0, P = self.breaks[0], self.period
        if self.periodic:
            k = math.floor((t0 - b0) / P)
            while True:
                shift = k * P
                for a, b, val in zip(self.breaks, self.breaks[1:], self.values, strict=False):
                    lo, hi = max(a + shift, t0), min(b + shift, t1)
                    if hi > lo:
                        out.append((lo, hi, val))
                k += 1
                if self.breaks[0] + k * P >= t1:
                    break
        else:
            if t0 < self.breaks[0]:
                out.append((t0, min(self.breaks[0], t1), 0 * self.values[0]))
            for a, b, val in zip(self.breaks, self.breaks[1:], self.values, strict=False):
                lo, hi = max(a, t0), min(b, t1)
                if hi > lo:
                    out.append((lo, hi, val))
            if t1 > self.breaks[-1]:
                out.append((max(self.breaks[-1], t0), t1, 0 * self.values[0]))
        return out

    def __call__(self, t: float) -> float:
        """The force at time ``t`` (right-continuous)."""
        b0 = self.breaks[0]
        if self.periodic:
            t = b0 + (t - b0) % self.period
        elif t < b0 or t >= self.breaks[-1]:
            return 0 * self.values[0]
        k = bisect.bisect_right(self.breaks, t) - 1
        return self.values[min(max(k, 0), len(self.values) - 1)]


@dataclass(frozen=True)
class Profile:
    """A general force ``f(t)``: a callable, with the times where it may jump.

    Parameters
    ----------
    func : callable
        ``f(t) -> float``, finite.
    breakpoints : sequence of float, optional
        Times of discontinuities of ``f`` (the ODE route never integrates across them).
    period : float, optional
        If given, ``breakpoints`` are repeated with this period.
    """

    func: Callable[[float], float]
    breakpoints: Sequence[float] = ()
    period: float | None = None

    def __call__(self, t: float) -> float:
        """``f(t)``; a non-finite value is an error."""
        val = float(self.func(t))
        if not math.isfinite(val):
            raise ParameterError(f"the force is not finite at t = {t}: f(t) = {val}")
        return val

    def breaks_in(self, t0: float, t1: float) -> list[float]:
        """Breakpoints strictly inside ``(t0, t1)``."""
        pts: list[float] = []
        if self.period:
            for b in self.breakpoints:
                k = math.ceil((t0 - b) / self.period)
                while b + k * self.period < t1:
                    x = b + k * self.period
                    if x > t0:
                        pts.append(x)
                    k += 1
        else:
            pts = [b for b in self.breakpoints if t0 < b < t1]
        return sorted(set(pts))


def as_profile(force: PiecewiseConstant | Profile | Callable[[float], float]) -> Profile:
    """Wrap any force as a :class:`Profile` (for the ODE route)."""
    if isinstance(force, Profile):
        return force
    if isinstance(force, PiecewiseConstant):
        pc = force.as_float()
        return Profile(pc, pc.breaks, pc.period if pc.periodic else None)
    if callable(force):
        return Profile(force)
    raise ParameterError(f"a force must be callable or piecewise constant, got {force!r}")
