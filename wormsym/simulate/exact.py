"""Exact event-driven simulation for piecewise-constant forces.

Within a segment of constant force each block's acceleration is constant, so its
velocity is linear and its position quadratic in time. The simulation advances
from event to event (segment boundaries, velocity zeros) with closed-form
expressions only: no time stepping, accurate to round-off.
"""

from __future__ import annotations

import numpy as np

from ..params import Friction, ParameterError
from .common import acceleration, friction_power, regime_at_rest, sign, threshold_edge
from .force import PiecewiseConstant
from .result import Piece, SimulationResult

MAX_EVENTS = 1_000_000
SNAP = 64 * 2.220446049250313e-16  #: events this close (relative) to a break coincide


def _poly_state(tc: float, y: tuple[float, ...], acc: tuple[float, float]):
    x1, x2, w1, w2 = y
    a1, a2 = acc

    def state(t):
        s = np.asarray(t, dtype=float) - tc
        return (
            x1 + w1 * s + 0.5 * a1 * s * s,
            x2 + w2 * s + 0.5 * a2 * s * s,
            w1 + a1 * s,
            w2 + a2 * s,
        )

    return state


def _positive_part_integral(p0: float, p1: float, dt: float) -> float:
    """``int max(p, 0)`` for p linear from p0 to p1 over dt."""
    if p0 >= 0 and p1 >= 0:
        return 0.5 * (p0 + p1) * dt
    if p0 <= 0 and p1 <= 0:
        return 0.0
    pos, neg = (p0, p1) if p0 > 0 else (p1, p0)
    return 0.5 * pos * dt * pos / (pos - neg)


def simulate_exact(
    fr: Friction,
    force: PiecewiseConstant,
    y0: tuple[float, float, float, float],
    t0: float,
    t1: float,
) -> SimulationResult:
    """Integrate the two-block equations exactly on ``[t0, t1]``.

    Parameters
    ----------
    fr : Friction
        Friction coefficients and masses.
    force : PiecewiseConstant
        The signed actuator force.
    y0 : tuple
        ``(x1, x2, x1', x2')`` at ``t0``.
    t0, t1 : float
        Time span.
    """
    if not isinstance(force, PiecewiseConstant):
        raise ParameterError(
            "the exact route needs a PiecewiseConstant force; use method='ivp' for others"
        )
    masses = (fr.m1, fr.m2)
    y = list(y0)
    pieces: list[Piece] = []
    n = 0
    for a, b, f in force.segments(t0, t1):
        tc = a
        while tc < b:
            n += 1
            if n > MAX_EVENTS:
                raise RuntimeError(f"more than {MAX_EVENTS} events: the motion chatters")
            applied = (-f, f)
            w = (y[2], y[3])
            regime = tuple(
                sign(w[i]) if w[i] != 0 else regime_at_rest(applied[i], fr) for i in (0, 1)
            )
            acc = tuple(acceleration(applied[i], regime[i], masses[i], fr) for i in (0, 1))
            # next velocity zero of a moving block decelerating towards rest
            te, hits = b, []
            for i in (0, 1):
                if w[i] != 0 and acc[i] != 0 and sign(acc[i]) != sign(w[i]):
                    tz = tc - w[i] / acc[i]
                    if tz < te:
                        te, hits = tz, [i]
                    elif tz == te:
                        hits.append(i)
            te = max(te, tc)
            if hits and b - te <= SNAP * max(1.0, abs(b)):
                te = b  # a velocity zero at a force break, up to round-off: the same event
            state = _poly_state(tc, tuple(y), acc)  # type: ignore[arg-type]
            y_end = [float(c) for c in state(te)]
            for i in hits:
                y_end[2 + i] = 0.0
            dt = te - tc
            dx1, dx2 = y_end[0] - y[0], y_end[1] - y[1]
            p0 = f * (w[1] - w[0])
            p1 = f * (y_end[3] - y_end[2])
            diss = sum(friction_power(regime[i], fr) * abs(dx) for i, dx in ((0, dx1), (1, dx2)))
            vz: tuple[float, ...] = ()
            da = acc[1] - acc[0]
            if da != 0:
                tz = tc + (w[0] - w[1]) / da
                if tc <= tz <= te:
                    vz = (tz,)
            elif w[1] == w[0]:
                vz = (tc,)
            pieces.append(
                Piece(
                    t0=tc,
                    t1=te,
                    y0=tuple(y),
                    y1=tuple(y_end),
                    regime=regime,  # type: ignore[arg-type]
                    sign_f=sign(f),
                    work=f * (dx2 - dx1),
                    work_positive=_positive_part_integral(p0, p1, dt),
                    dissipation=diss,
                    state=state,
                    v_zeros=vz,
                    edge=threshold_edge(regime, applied, fr),
                )
            )
            y, tc = y_end, te
    return SimulationResult(pieces, "exact", {"m1": fr.m1, "m2": fr.m2})
