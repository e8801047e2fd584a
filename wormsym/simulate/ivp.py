"""The ODE route: ``scipy.integrate.solve_ivp`` with mode switching at events.

Each block's friction regime (+1, -1, stuck) is fixed while integrating; terminal
events stop the integration where a moving block's velocity reaches zero or a
stuck block's push leaves the static band, so the integrator never crosses a
discontinuity of ``sign(x')``. Force breakpoints are never crossed either.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from ..params import Friction
from .common import acceleration, friction_power, regime_at_rest, sign, threshold_edge
from .force import Profile
from .result import Piece, SimulationResult

MAX_EVENTS = 100_000
SNAP = 1e-9  #: events this close (relative to the segment) to a break coincide


def simulate_ivp(
    fr: Friction,
    force: Profile,
    y0: tuple[float, float, float, float],
    t0: float,
    t1: float,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    method: str = "DOP853",
) -> SimulationResult:
    """Integrate the two-block equations with ``solve_ivp`` on ``[t0, t1]``.

    Parameters
    ----------
    fr : Friction
        Friction coefficients and masses.
    force : Profile
        The signed actuator force with its breakpoints.
    y0 : tuple
        ``(x1, x2, x1', x2')`` at ``t0``.
    t0, t1 : float
        Time span.
    rtol, atol : float
        Tolerances passed to ``solve_ivp``.
    method : str
        A ``solve_ivp`` method (default ``DOP853``).
    """
    masses = (fr.m1, fr.m2)
    cuts = [t0, *force.breaks_in(t0, t1), t1]
    y = np.array([*y0, 0.0, 0.0, 0.0])  # + work, positive work, dissipation
    pieces: list[Piece] = []
    n = 0
    for a, b in zip(cuts, cuts[1:], strict=False):
        tc = a
        while tc < b:
            n += 1
            if n > MAX_EVENTS:
                raise RuntimeError(f"more than {MAX_EVENTS} events: the motion chatters")
            f_c = force(tc + 1e-9 * (b - tc))
            regime = tuple(
                sign(y[2 + i]) if y[2 + i] != 0 else regime_at_rest((-f_c, f_c)[i], fr)
                for i in (0, 1)
            )

            def rhs(t, z, regime=regime):
                f = force(t)
                acc = [acceleration((-f, f)[i], regime[i], masses[i], fr) for i in (0, 1)]
                p = f * (z[3] - z[2])
                diss = sum(friction_power(regime[i], fr) * abs(z[2 + i]) for i in (0, 1))
                return [z[2], z[3], acc[0], acc[1], p, max(p, 0.0), diss]

            events = []
            kinds = []
            for i in (0, 1):
                if regime[i] != 0:

                    def ev(t, z, i=i):
                        return z[2 + i]

                    ev.terminal, ev.direction = True, -regime[i]
                    events.append(ev)
                    kinds.append(("stop", i))
                else:
                    sgn = -1 if i == 0 else 1

                    def up(t, z, s=sgn):
                        return s * force(t) - fr.f_fw

                    up.terminal, up.direction = True, 1

                    def dn(t, z, s=sgn):
                        return s * force(t) + fr.f_bw

                    dn.terminal, dn.direction = True, -1
                    events += [up, dn]
                    kinds += [("break", i), ("break", i)]

            def vzero(t, z):
                return z[3] - z[2]

            vzero.terminal = False
            events.append(vzero)
            sol = solve_ivp(
                rhs,
                (tc, b),
                y,
                method=method,
                rtol=rtol,
                atol=atol,
                events=events,
                dense_output=True,
            )
            if sol.status == -1:
                raise RuntimeError(f"solve_ivp failed: {sol.message}")
            te = b
            stop_idx: list[int] = []
            for k, (tev, _kind) in enumerate(zip(sol.t_events[:-1], kinds, strict=True)):
                for tt in tev:
                    if tt >= tc:  # an event at tc itself: a velocity that starts at ~0
                        if tt < te:
                            te, stop_idx = float(tt), [k]
                        elif tt == te:
                            stop_idx.append(k)
                        break
            if stop_idx and b - te <= SNAP * (b - a):
                te = b  # an event at a force break, up to the event tolerance: the same time
            y_end = sol.sol(te)
            for k in stop_idx:
                if kinds[k][0] == "stop":
                    y_end[2 + kinds[k][1]] = 0.0
            for i in (0, 1):
                if regime[i] == 0:
                    y_end[2 + i] = 0.0
            vz = tuple(float(tt) for tt in sol.t_events[-1] if tc <= tt <= te)
            dense = sol.sol
            pieces.append(
                Piece(
                    t0=tc,
                    t1=te,
                    y0=tuple(float(c) for c in y[:4]),  # type: ignore[arg-type]
                    y1=tuple(float(c) for c in y_end[:4]),  # type: ignore[arg-type]
                    regime=regime,
                    sign_f=sign(f_c),  # type: ignore[arg-type]
                    work=float(y_end[4] - y[4]),
                    work_positive=float(y_end[5] - y[5]),
                    dissipation=float(y_end[6] - y[6]),
                    state=(lambda t, dense=dense: tuple(dense(t)[:4])),
                    v_zeros=vz,
                    edge=threshold_edge(regime, (-f_c, f_c), fr),
                )
            )
            y, tc = y_end, te
    return SimulationResult(pieces, "ivp", {"m1": fr.m1, "m2": fr.m2, "rtol": rtol})
