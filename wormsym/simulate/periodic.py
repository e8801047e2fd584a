"""Periodic orbits: initial velocities whose trajectory repeats after one period."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wormsym.model.params import Friction, ParameterError, Route
from wormsym.simulate.result import SimulationResult
from wormsym.simulate.run import simulate


@dataclass(frozen=True)
class PeriodicOrbit:
    """A periodic orbit of the velocities ``(x1', x2')``.

    Attributes
    ----------
    velocities : tuple
        ``(x1'(t0), x2'(t0))`` on the orbit.
    result : SimulationResult
        One period simulated from them.
    residual : float
        ``max |x'(t0 + T) - x'(t0)|``.
    iterations : int
        Map evaluations used.
    period : float
        ``T``.
    """

    velocities: tuple[float, float]
    result: SimulationResult
    residual: float
    iterations: int
    period: float

    @property
    def V(self) -> float:
        """Average velocity of the centre of mass, ``X / T``."""
        return self.result.com_distance / self.period

    @property
    def work_per_period(self) -> float:
        """The actuator's mechanical work over one period."""
        return self.result.actuator_work

    @property
    def d_drift(self) -> float:
        """``d(t0 + T) - d(t0)`` (zero on an orbit that is periodic in ``d`` too)."""
        a, b = self.result.pieces[0].y0, self.result.final_state
        return (b[1] - b[0]) - (a[1] - a[0])


def periodic_orbit(
    friction: Friction | Sequence[float],
    force,
    guess: Sequence[float] = (0.0, 0.0),
    d0: float = 0.0,
    route: Route = "double",
    tol: float = 1e-12,
    max_iter: int = 500,
    **kwargs,
) -> PeriodicOrbit:
    """Find ``(x1', x2')`` at the start of a period that return after one period.

    Fixed-point iteration of the period map (friction makes it contract in most
    cases), polished by ``scipy.optimize.root`` on ``P(w) - w``.

    Raises
    ------
    ParameterError
        If the force is not periodic.
    RuntimeError
        If no fixed point is found to ``tol``.
    """
    P = getattr(force, "period", None)
    if not P or not getattr(force, "periodic", True):
        raise ParameterError("a periodic orbit needs a periodic force")

    def run(w) -> SimulationResult:
        return simulate(friction, force, (0.0, d0, w[0], w[1]), periods=1, route=route, **kwargs)

    def pmap(w):
        r = run(w)
        return np.array(r.final_state[2:]), r

    w = np.array(guess, dtype=float)
    it = 0
    res = np.inf
    for it in range(1, max_iter + 1):  # noqa: B007 (it is reported)
        w_next, _ = pmap(w)
        res = float(np.max(np.abs(w_next - w)))
        w = w_next
        if res <= tol * max(1.0, float(np.max(np.abs(w)))):
            break
    if res > tol * max(1.0, float(np.max(np.abs(w)))):
        from scipy.optimize import root  # here: scipy.optimize costs ~0.5 s to import

        sol = root(lambda z: pmap(z)[0] - z, w, method="hybr", tol=tol)
        w = sol.x
        it += sol.nfev
    w_end, r = pmap(w)
    res = float(np.max(np.abs(w_end - w)))
    if res > 1e3 * tol * max(1.0, float(np.max(np.abs(w)))):
        raise RuntimeError(f"no periodic orbit found: residual {res:.3e} after {it} maps")
    return PeriodicOrbit((float(w[0]), float(w[1])), r, res, it, float(P))
