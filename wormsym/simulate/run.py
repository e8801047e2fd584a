"""The one entry point of the simulator: the event-driven route in doubles or solve_ivp.

Re-exported as :func:`wormsym.simulate.simulate`; a module of its own so that the
package's modules (periodic orbits) can call it without importing the package.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from wormsym.model.force import PiecewiseConstant, Profile, as_profile
from wormsym.model.params import Friction, ParameterError, Route
from wormsym.simulate.common import SimulationError, as_friction, check_span, check_state
from wormsym.simulate.exact import simulate_exact
from wormsym.simulate.ivp import simulate_ivp
from wormsym.simulate.result import SimulationResult


def simulate(
    friction: Friction | Sequence[float],
    force: PiecewiseConstant | Profile | Callable[[float], float],
    y0: Sequence[float],
    t_span: tuple[float, float] | None = None,
    periods: int | None = None,
    route: Route = "double",
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> SimulationResult:
    """Simulate the worm under an actuator force.

    Parameters
    ----------
    friction : Friction or tuple
        ``Friction(f_fw, f_bw, m1=1, m2=1)`` or ``(f_fw, f_bw[, m1, m2])``.
    force : PiecewiseConstant, Profile or callable
        The signed force ``f(t)`` (``f > 0`` pushes the blocks apart).
    y0 : sequence
        ``(x1, x2, x1', x2')`` at the start.
    t_span : (t0, t1), optional
        Time span. Either this or ``periods``.
    periods : int, optional
        Number of periods of a periodic force, from its first break.
    route : {"double", "ivp"}
        The event-driven simulator in doubles (piecewise-constant forces; closed form
        from event to event) or scipy's ``solve_ivp``. The ``"rational"`` route runs
        crawler models (:func:`wormsym.simulate.crawler.simulate_model`).
    rtol, atol : float
        Tolerances of the ``ivp`` route.

    Returns
    -------
    SimulationResult
    """
    fr = as_friction(friction)
    y = check_state(y0)
    if (t_span is None) == (periods is None):
        raise ParameterError("give exactly one of t_span and periods")
    if periods is not None:
        if isinstance(periods, bool) or not isinstance(periods, int) or periods < 1:
            raise ParameterError(f"periods must be a positive integer, got {periods!r}")
        if isinstance(force, PiecewiseConstant):
            P = force.period if force.periodic else None
        else:
            P = getattr(force, "period", None)
        if not P:
            raise ParameterError(
                "periods needs a periodic force (PiecewiseConstant(..., periodic=True) or a "
                "Profile with a period); give t_span instead"
            )
        start = force.breaks[0] if isinstance(force, PiecewiseConstant) else 0.0
        t_span = (start, start + periods * P)
    try:
        ta, tb = t_span  # type: ignore[misc]
    except (TypeError, ValueError):
        raise ParameterError(f"t_span must be a pair (t0, t1), got {t_span!r}") from None
    t0, t1 = check_span(ta, tb)
    if route == "double":
        result = simulate_exact(fr, force, y, t0, t1)  # type: ignore[arg-type]
    elif route == "ivp":
        for name, tol in (("rtol", rtol), ("atol", atol)):
            if isinstance(tol, bool) or not isinstance(tol, int | float) or not tol > 0:
                raise ParameterError(f"{name} must be a positive number, got {tol!r}")
        result = simulate_ivp(fr, as_profile(force), y, t0, t1, rtol=rtol, atol=atol)
    else:
        raise ParameterError(
            f"route must be 'double' or 'ivp' (the two-block worm; 'rational' runs crawler "
            f"models, simulate_model), got {route!r}"
        )
    totals = (result.actuator_work, result.dissipation, result.kinetic_energy_change)
    if not all(math.isfinite(x) and abs(x) <= 1e300 for x in totals):
        raise SimulationError(
            "the work or energy leaves the float range (forces or speeds too large): "
            "rescale forces or time"
        )
    return result
