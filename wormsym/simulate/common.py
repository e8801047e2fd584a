"""What both routes share: input validation, the simulation error, chain quantities.

:class:`ChainQuantities` holds what an N-block result computes from its end states
and its excursion extrema (``X``, ``V``, ``E_k``, ``period_error``), for both routes.

The friction law itself (static band, kinetic forces) is written once per route:
``wormsym.simulate.chain._block_track`` (exact) and
:func:`wormsym.simulate.ivp.integrate_chain` (ODE).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from wormsym.model.force import to_float  # noqa: F401 (re-exported: the routes use it)
from wormsym.model.params import Friction, Number, ParameterError, as_number


class SimulationError(ParameterError, RuntimeError):
    """A simulation that cannot finish (too many events, overflow, integrator failure).

    It is a :class:`~wormsym.model.params.ParameterError` (so the CLI reports it as one line,
    exit 2: the inputs ask for what cannot be computed) and a :class:`RuntimeError`.
    """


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


def check_tolerance(name: str, tol: object) -> float:
    """A ``solve_ivp`` tolerance: a positive finite int or float (bools refused), by name."""
    if (
        isinstance(tol, bool)
        or not isinstance(tol, int | float)
        or not (math.isfinite(tol) and tol > 0)
    ):
        raise ParameterError(f"{name} must be a positive number, got {tol!r}")
    return float(tol)


class ChainQuantities:
    """What an N-block result computes from its end states and excursion extrema.

    Shared by :class:`wormsym.simulate.chain.ChainResult` (exact / float events) and
    :class:`wormsym.simulate.ivp.IvpChainResult` (``solve_ivp``), so both routes
    define ``X``, ``V``, the kinetic energy change, ``E_k`` and ``period_error`` in one
    place. A subclass provides ``blocks`` (rear to front, each with ``mass``),
    ``t_start``, ``t_end``, ``initial_state`` and ``final_state`` (each ``(x, v)``: two
    lists of ``N`` numbers, block 0 first) and ``excursion_extrema(k)`` (a dict with
    ``d_min``, ``d_max``); the arithmetic is that of those numbers (exact Fractions stay
    exact).
    """

    blocks: Sequence
    t_start: Number
    t_end: Number

    @property
    def n(self) -> int:
        """Number of blocks ``N``."""
        return len(self.blocks)

    @property
    def block_displacement(self) -> list:
        """``x_i(t_end) - x_i(t_start)`` per block (a list of ``N``)."""
        (xa, _), (xb, _) = self.initial_state, self.final_state
        return [b - a for a, b in zip(xa, xb, strict=True)]

    @property
    def com_distance(self) -> Number:
        """``X``: displacement of the mass-weighted centre of mass."""
        blocks = self.blocks
        M = sum(b.mass for b in blocks)
        disp = self.block_displacement
        return sum(b.mass * dx for b, dx in zip(blocks, disp, strict=True)) / M

    @property
    def V(self) -> Number:
        """``X / (t_end - t_start)``: mean velocity of the centre of mass."""
        return self.com_distance / (self.t_end - self.t_start)

    @property
    def kinetic_energy_change(self) -> Number:
        """``KE(t_end) - KE(t_start)``."""
        (_, va), (_, vb) = self.initial_state, self.final_state
        blocks = self.blocks
        return (
            sum(b.mass * (w1 * w1 - w0 * w0) for b, w0, w1 in zip(blocks, va, vb, strict=True)) / 2
        )

    @property
    def spring_energy_change(self) -> Number:
        """The springs' stored energy change; 0 here (a route with links overrides it)."""
        return 0 * self.t_start

    @property
    def damper_dissipation(self) -> list:
        """Per damper, its dissipation; none here (a route with links overrides it)."""
        return []

    @property
    def excursion_min(self) -> list:
        """``min d_k`` on the span, per actuator."""
        return [self.excursion_extrema(k)["d_min"] for k in range(self.n - 1)]

    @property
    def excursion_max(self) -> list:
        """``max d_k`` on the span, per actuator."""
        return [self.excursion_extrema(k)["d_max"] for k in range(self.n - 1)]

    @property
    def excursion(self) -> list:
        """``E_k = max d_k - min d_k`` on the span (the paper's ``E(T)`` for N = 2)."""
        out = []
        for k in range(self.n - 1):
            e = self.excursion_extrema(k)
            out.append(e["d_max"] - e["d_min"])
        return out

    @property
    def period_error(self) -> Number:
        """Largest change from ``t_start`` to ``t_end`` of any velocity or any ``d_k``."""
        (xa, va), (xb, vb) = self.initial_state, self.final_state
        errs = [abs(b - a) for a, b in zip(va, vb, strict=True)]
        errs += [abs((xb[k + 1] - xb[k]) - (xa[k + 1] - xa[k])) for k in range(self.n - 1)]
        return max(errs)
