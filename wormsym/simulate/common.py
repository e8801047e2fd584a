"""What both routes share: input validation, the simulation error, ``sign``.

The friction law itself (static band, kinetic forces) is written once per route:
:func:`wormsym.simulate.chain._block_track` (exact) and
:func:`wormsym.simulate.ivp.integrate_chain` (ODE).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from wormsym.model.params import Friction, ParameterError, as_number


class SimulationError(ParameterError, RuntimeError):
    """A simulation that cannot finish (too many events, overflow, integrator failure).

    It is a :class:`~wormsym.model.params.ParameterError` (so the CLI reports it as one line,
    exit 2: the inputs ask for what cannot be computed) and a :class:`RuntimeError`.
    """


def to_float(name: str, x: object) -> float:
    """``float(x)``, or a :class:`ParameterError` naming ``name`` beyond the float range."""
    try:
        y = float(x)  # type: ignore[arg-type]
    except OverflowError:
        y = math.inf
    if not math.isfinite(y):
        raise ParameterError(f"{name} = {x!s:.40} is outside the float range of this route")
    return y


def as_friction(friction: Friction | Sequence[float]) -> Friction:
    """A :class:`~wormsym.model.params.Friction` from itself or ``(f_fw, f_bw[, m1, m2])``."""
    if isinstance(friction, Friction):
        return friction
    try:
        return Friction(*friction)
    except ParameterError as exc:
        raise ParameterError(f"friction: {exc}") from None
    except TypeError:
        raise ParameterError(
            "friction must be a Friction or a tuple (f_fw, f_bw[, m1, m2])"
        ) from None


def check_state(y0: Sequence[float]) -> tuple[float, float, float, float]:
    """``(x1, x2, x1', x2')`` as finite floats (bools, complex, None refused by name)."""
    try:
        vals = list(y0)
    except TypeError:
        raise ParameterError(f"the initial state y0 must be a sequence, got {y0!r}") from None
    if len(vals) != 4:
        raise ParameterError(f"the initial state y0 is (x1, x2, x1', x2'), got {len(vals)} values")
    names = ("x1", "x2", "x1'", "x2'")
    try:
        y = tuple(float(as_number(f"y0 ({n})", x)) for n, x in zip(names, vals, strict=True))
    except OverflowError:
        raise ParameterError(f"the initial state must be finite, got {y0!r}") from None
    if not all(math.isfinite(x) for x in y):
        raise ParameterError(f"the initial state must be finite, got {y0!r}")
    return y  # type: ignore[return-value]


def check_span(t0: float, t1: float) -> tuple[float, float]:
    """A non-empty, finite time span."""
    try:
        t0, t1 = float(as_number("t_span[0]", t0)), float(as_number("t_span[1]", t1))
    except OverflowError:
        raise ParameterError(f"the time span must be finite, got ({t0}, {t1})") from None
    if not (math.isfinite(t0) and math.isfinite(t1)):
        raise ParameterError(f"the time span must be finite, got ({t0}, {t1})")
    if not t1 > t0:
        raise ParameterError(f"the time span is empty: t1 = {t1} <= t0 = {t0}")
    return t0, t1


def sign(x: float) -> int:
    """``-1, 0, +1``."""
    return int(x > 0) - int(x < 0)
