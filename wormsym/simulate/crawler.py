"""A crawler model simulated period by period, and the report of its last period.

The runner of :mod:`wormsym.model.crawler`'s models (data): :func:`simulate_model`
simulates a :class:`~wormsym.model.crawler.Crawler` on a :data:`~wormsym.model.params.Route`
(the event-driven :func:`~wormsym.simulate.chain.simulate_chain` in rationals or in
doubles, or ``solve_ivp``, :func:`~wormsym.simulate.ivp.simulate_chain_ivp`) until the
motion repeats, and
:class:`CrawlerRun` is what ``wormsym simulate --model`` reports.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING

from wormsym.model.crawler import MAX_PERIODS_ASKED, Crawler
from wormsym.model.force import MAX_SEGMENTS
from wormsym.model.params import ROUTE_WORDS, ROUTES, ParameterError, Route, shorten
from wormsym.simulate.chain import ChainResult, simulate_chain
from wormsym.simulate.closed import simulate_chain_closed_form
from wormsym.simulate.common import check_tolerance
from wormsym.simulate.ivp import IvpOptions, simulate_chain_ivp, simulate_linked_chain
from wormsym.simulate.strokes import MAX_MODES, simulate_strokes, simulate_strokes_quasistatic
from wormsym.simulate.verified import (
    ATTEMPTS,
    DEFAULT_DIGITS,
    GUARD_BITS,
    GUARD_GROWTH,
    UndecidedError,
    VerifiedChainResult,
    ball_json,
    ball_text,
    check_digits,
    enclosure_text,
    simulate_chain_verified,
)

if TYPE_CHECKING:
    from wormsym.simulate.ivp import IvpChainResult

#: At most this many periods when waiting for the motion to repeat.
MAX_PERIODS = 50
#: ``periodic`` on float data: ``period_error <= PERIODIC_REL * (1 + max |v| + max |d|)``
#: (the ODE route: ``max(PERIODIC_REL, IVP_PERIODIC_RTOL * rtol)`` instead of ``PERIODIC_REL``).
PERIODIC_REL = 1e-10
#: The routes of a model with length actuators (a prescribed shape).
STROKE_ROUTES: tuple[Route, ...] = ("rational", "double", "quasistatic")
#: The ODE route's periodicity band, in units of its ``rtol``.
IVP_PERIODIC_RTOL = 100
#: The ODE route's budget of actuator segments (periods x segments per period): about
#: 1-2 ms each (measured on the built-ins), so a run stays under a minute.
IVP_MAX_SEGMENTS = 20_000


@dataclass(frozen=True)
class CrawlerRun:
    """The reported period of a crawler's simulation.

    Attributes
    ----------
    model : Crawler
        The model.
    result : ChainResult or IvpChainResult
        The last simulated period, ``[(K-1) T, K T]`` (the same properties either way).
    periods : int
        ``K``, the number of periods simulated.
    periodic : bool
        ``period_error`` at round-off (exactly 0 on rational data; within the
        tolerance band of :func:`wormsym.simulate.crawler.simulate_model` for the ODE route).
    route : str
        ``"rational"``, ``"double"``, ``"ivp"``, ``"closed-form"`` or ``"verified"``
        (:data:`~wormsym.model.params.ROUTE_WORDS`).
    history : tuple
        Every simulated period's result, in order (``history[-1] is result``).
    lowest : tuple
        Per actuator ``k``, the least ``d_k`` over all simulated periods.
    drift : tuple of int or None
        The actuators whose ``d_k`` drifts (``drifting``); ``None`` when it cannot be
        told: one period simulated and the motion not periodic.
    """

    model: Crawler
    result: ChainResult | IvpChainResult
    periods: int
    periodic: bool
    route: Route = "rational"
    history: tuple = ()
    lowest: tuple = ()
    drift: tuple | None = ()

    @property
    def crossing(self) -> tuple[int, ...]:
        """The actuators ``k`` whose excursion ``d_k`` went below 0 in a simulated period.

        The blocks are points on a line, rear to front: ``d_k < 0`` means blocks ``k``
        and ``k + 1`` passed through each other.
        """
        return tuple(k for k, d in enumerate(self.lowest) if d < 0)

    def warnings(self) -> list[str]:
        """One line per problem of the motion: blocks passing through each other, drift."""
        out = []
        if self.crossing:
            parts = ", ".join(
                f"d_{k} = x_{k + 1} - x_{k} reaches {float(self.lowest[k]):.6g}"
                for k in self.crossing
            )
            out.append(
                f"blocks pass through each other ({parts}; the blocks are points in rear-to-front "
                "order: start them further apart with [initial] x, or change the forces)"
            )
        if self.drift:
            (xa, _), (xb, _) = self.result.initial_state, self.result.final_state
            parts = ", ".join(
                f"d_{k} {'grows' if (xb[k + 1] - xb[k]) > (xa[k + 1] - xa[k]) else 'shrinks'} "
                f"by {float(abs((xb[k + 1] - xb[k]) - (xa[k + 1] - xa[k]))):.6g}"
                for k in self.drift
            )
            out.append(
                f"the blocks drift apart period after period ({parts} in period "
                f"{self.periods}, no less than in the period before: the motion has no "
                "periodic gait)"
            )
        return out

    def report(self) -> dict:
        """The JSON-ready summary of the reported period (floats).

        Its keys are :func:`wormsym.simulate.crawler.report_keys` (of ``bool(links)``),
        and on the verified route also ``digits`` and ``enclosure``: every number of the
        report as ``{"mid", "rad"}`` (a decimal midpoint and a radius: a ball proved to
        hold the true value), with the final state and the event times; the plain keys
        then hold the midpoints as floats.
        """
        r = self.result
        ext = [r.excursion_extrema(k) for k in range(r.n - 1)]

        def fl(x):
            return [float(v) for v in x]

        return {
            "model": self.model.name,
            "N": r.n,
            "period": float(self.model.period),
            "periods": self.periods,
            "t_start": float(r.t_start),
            "t_end": float(r.t_end),
            "route": self.route,
            **route_accuracy(self),
            "X": float(r.com_distance),
            "V": float(r.V),
            "block_displacement": fl(r.block_displacement),
            "actuator_work": fl(r.actuator_work),
            "actuator_work_positive": fl(r.actuator_work_positive),
            "actuator_work_absolute": fl(r.actuator_work_absolute),
            "dissipation": fl(r.dissipation),
            **(
                {
                    "damper_dissipation": fl(r.damper_dissipation),
                    "spring_energy_change": float(r.spring_energy_change),
                }
                if self.model.links
                else {}
            ),
            "kinetic_energy_change": float(r.kinetic_energy_change),
            **(self._stroke_report() if self.model.prescribed else {}),
            "excursion_min": [float(e["d_min"]) for e in ext],
            "excursion_max": [float(e["d_max"]) for e in ext],
            "E": [float(e["d_max"] - e["d_min"]) for e in ext],
            "period_error": float(r.period_error),
            "periodic": self.periodic,
            "crossing": list(self.crossing),
            "drift": None if self.drift is None else list(self.drift),
            "modes": [
                [
                    {"start": float(m["start"]), "end": float(m["end"]), "state": m["state"]}
                    for m in r.modes(i)
                ]
                for i in range(r.n)
            ],
            **(self._enclosures() if self.route == "verified" else {}),
        }

    def _stroke_report(self) -> dict:
        """The actuator forces of a prescribed shape (an output): extremes and impulses."""
        r = self.result
        ext = [r.force_extrema(k) for k in range(r.n - 1)]
        return {
            "actuator_force_min": [float(lo) for lo, _ in ext],
            "actuator_force_max": [float(hi) for _, hi in ext],
            "actuator_impulses": [
                [[float(imp.t), float(imp.impulse[k])] for imp in r.impulses]
                for k in range(r.n - 1)
            ],
        }

    def _enclosures(self) -> dict[str, object]:
        """The verified route's ``digits`` and ``enclosure`` (and its midpoints as floats)."""
        r = self.result
        assert isinstance(r, VerifiedChainResult) and r.balls is not None
        digits = r.balls.digits
        balls = r.enclosed
        mids: dict[str, object] = {}
        enc: dict[str, object] = {}
        for key, val in balls.items():
            if isinstance(val, list):
                enc[key] = [ball_json(b, digits) for b in val]
                mids[key] = [float(b.mid()) for b in val]
            else:
                enc[key] = ball_json(val, digits)
                mids[key] = float(val.mid())
        for key in ("x_end", "v_end", "event_times"):
            del mids[key]
        return {**mids, "digits": digits, "enclosure": enc}


def route_accuracy(run: CrawlerRun) -> dict[str, object]:
    """The report's ``accuracy`` and ``energy_balance_residual``.

    The residual is ``sum W - sum D - dKE`` of the reported period (with links also
    ``- sum D_c - dU``: the dampers' dissipation and the springs' stored energy change),
    computed in the route's own arithmetic (exactly 0 on the rational route) and reported
    as a float.
    """
    r = run.result
    residual = sum(r.actuator_work) - sum(r.dissipation) - r.kinetic_energy_change
    scale = float(sum(abs(w) for w in r.actuator_work) + sum(abs(d) for d in r.dissipation))
    words = "sum |W| + sum |D|"
    if run.model.links:
        words = "sum |W| + sum |D| + sum D_c + |dU| + |dKE|"
        residual = residual - sum(r.damper_dissipation) - r.spring_energy_change
        scale += float(sum(r.damper_dissipation)) + abs(float(r.spring_energy_change))
        scale += abs(float(r.kinetic_energy_change))
    rel = f"{float(abs(residual)) / scale:.1e} of {words}" if scale else "no work"
    if run.route == "quasistatic":
        text = (
            f"exact: {ROUTE_WORDS['quasistatic']}; no kinetic energy, the actuator work is the "
            f"dissipation exactly (residual {residual})"
        )
    elif run.route == "rational":
        text = (
            "exact: every event time and state is a rational number; work, dissipation "
            f"and kinetic energy balance exactly (residual {residual})"
        )
    elif run.route == "verified":
        b = r.balls
        ball = r.enclosed["energy_balance_residual"]
        holds = "contains 0" if ball.contains(0) else "does NOT contain 0 (a bug: report it)"
        text = (
            f"verified: {ROUTE_WORDS['verified']}; every number an enclosure at {b.prec} bits "
            f"(--digits {b.digits}: radius <= 10^-{b.digits} x max(1, |value|)); the energy "
            f"balance residual's enclosure {ball_text(ball, 6)} {holds}"
        )
        residual = ball.mid()
    elif run.route == "closed-form":
        text = (
            f"round-off: {ROUTE_WORDS['closed-form']}; energy balance residual "
            f"{float(residual):.1e} ({rel})"
        )
    elif run.route == "double":
        text = (
            "round-off: event times and states in doubles, a velocity zero within "
            "64 ulp of a force break taken at the break; energy balance residual "
            f"{float(residual):.1e} ({rel}); --exact for the rational route"
        )
    else:
        tol = getattr(r, "rtol", None)
        text = (
            f"{ROUTE_WORDS['ivp']}, integrator tolerance: states to about rtol = {tol:g} "
            f"(atol 1e-12); energy balance residual {float(residual):.1e} ({rel})"
        )
    return {
        "accuracy": text,
        "energy_balance_residual": float(residual),
    }


def _is_periodic(r: ChainResult | IvpChainResult, rel: float = PERIODIC_REL) -> bool:
    """``period_error == 0`` (rational) or ``<= rel * (1 + max |v| + max |d_k|)`` at the start."""
    err = r.period_error
    if isinstance(err, Fraction):
        return err == 0
    x, v = r.initial_state
    scale = 1 + max(abs(w) for w in v) + max(abs(x[k + 1] - x[k]) for k in range(r.n - 1))
    return float(err) <= rel * float(scale)


def simulate_model(
    model: Crawler,
    periods: int | None = None,
    route: Route = "rational",
    max_periods: int = MAX_PERIODS,
    rtol: float = 1e-10,
    digits: int = DEFAULT_DIGITS,
) -> CrawlerRun:
    """Simulate a crawler period by period and return the last period.

    Parameters
    ----------
    model : Crawler
        The crawler.
    periods : int, optional
        Simulate exactly this many periods. Default: until the velocities and the
        excursions repeat after a period (``periodic``), at most ``max_periods``.
    route : str
        ``"rational"`` (default): the event-driven route
        (:func:`~wormsym.simulate.chain.simulate_chain`) in exact rational arithmetic (a
        model is always rational); ``"double"``: the same event-driven algorithm in
        doubles (faster for long schedules); ``"ivp"``: ``solve_ivp`` with mode switching
        (:func:`~wormsym.simulate.ivp.simulate_chain_ivp`, DOP853, ``atol = 1e-12``);
        ``"closed-form"``: each mode's closed form in doubles
        (:func:`~wormsym.simulate.closed.simulate_chain_closed_form`); ``"verified"``: the
        same closed forms in arb balls, every number enclosed
        (:func:`~wormsym.simulate.verified.simulate_chain_verified`). A model with links
        (springs, dampers) runs on ``"ivp"``, ``"closed-form"`` and ``"verified"`` only.
    max_periods : int
        The limit without ``periods``.
    rtol : float
        The ODE route's relative tolerance (a positive number).
    digits : int
        The verified route's digits: every enclosure's radius at most
        ``10^-digits * max(1, |value|)`` (``wormsym.simulate.verified.DIGITS_RANGE``).

    Returns
    -------
    CrawlerRun
        Its ``route`` is ``route``.

    Raises
    ------
    ParameterError
        Bad input; on the verified route also
        :class:`~wormsym.simulate.verified.UndecidedError`, an event the enclosures cannot
        separate or decide, or enclosures that stay wider than asked.

    Notes
    -----
    ``periodic`` means ``period_error == 0`` on rational data and
    ``period_error <= rel * (1 + max_i |v_i| + max_k |d_k|)`` (at the period's start)
    otherwise, with ``rel = PERIODIC_REL`` (1e-10) for floats and the verified route's
    midpoints, and ``rel = max(PERIODIC_REL, IVP_PERIODIC_RTOL * rtol)`` (``100 rtol``)
    for the ODE route, whose states carry the integrator's error. The verified route
    starts at ``digits * log2(10) + GUARD_BITS`` bits and, where an enclosure of the
    reported period is wider than asked, runs again with the bits it lacked added (and a
    margin; at least twice the guard bits), or where an event is undecided, with
    ``GUARD_GROWTH`` times the guard bits (``ATTEMPTS`` runs at most; the enclosures grow
    from event to event, so long runs need more bits).
    """
    if route not in ROUTES:
        raise ParameterError(
            f"route must be one of {', '.join(ROUTES)}, got {shorten(repr(route))}"
        )
    rtol = check_tolerance("rtol", rtol)
    digits = check_digits(digits)
    if periods is not None and (
        isinstance(periods, bool)
        or not isinstance(periods, int)
        or not 1 <= periods <= MAX_PERIODS_ASKED
    ):
        raise ParameterError(
            f"periods must be an integer in [1, {MAX_PERIODS_ASKED}], got {shorten(repr(periods))}"
        )
    limit = periods if periods is not None else max_periods
    work = limit * sum(
        len(a.stroke.rates) if a.stroke is not None else len(a.segments) for a in model.actuators
    )
    if work > MAX_SEGMENTS:
        raise ParameterError(
            f"{limit} periods of {shorten(repr(model.name))} are {work} actuator segments; at most "
            f"{MAX_SEGMENTS} are simulated (fewer periods)"
        )
    if route == "ivp" and work > IVP_MAX_SEGMENTS:
        raise ParameterError(
            f"{limit} periods of {shorten(repr(model.name))} are {work} actuator segments; "
            f"the ODE route simulates at most {IVP_MAX_SEGMENTS} (about 2 ms each; fewer "
            "periods, or the exact route)"
        )
    if model.links and route not in ("ivp", "closed-form", "verified"):
        raise ParameterError(
            f"model {shorten(repr(model.name))} has springs or dampers ([[link]]); the "
            f"{route} route is event-driven for piecewise-constant forces alone: use --route "
            "ivp, --route closed-form or --route verified"
        )
    if model.prescribed and route not in STROKE_ROUTES:
        raise ParameterError(
            f"model {shorten(repr(model.name))} prescribes lengths (kind = 'length'); the "
            f"{route} route integrates given forces: use --route {', '.join(STROKE_ROUTES)}"
        )
    if route == "quasistatic" and not model.prescribed:
        raise ParameterError(
            f"the quasistatic route is the inertia-free limit of prescribed strokes; model "
            f"{shorten(repr(model.name))} has force actuators (use kind = 'length' actuators, "
            "or another route)"
        )
    if route == "verified":
        return _verified_run(model, periods, limit, digits)
    exact = route in ("rational", "quasistatic")
    if model.prescribed:
        cuts = len({t for a in model.actuators if a.stroke is not None for t in a.stroke.times})
        if limit * cuts * model.n > MAX_MODES:
            raise ParameterError(
                f"{limit} periods of {shorten(repr(model.name))} are at least "
                f"{limit * cuts * model.n} block pieces (breaks of the strokes times blocks); at "
                f"most {MAX_MODES} are simulated (fewer periods)"
            )
        rel = PERIODIC_REL
        strokes = model.strokes

        if route == "quasistatic":

            def step(x, v, ta, tb):
                return simulate_strokes_quasistatic(model.blocks, strokes, x, (ta, tb), exact)
        else:

            def step(x, v, ta, tb):
                return simulate_strokes(model.blocks, strokes, x, v, (ta, tb), exact)
    elif route == "closed-form":
        rel = PERIODIC_REL

        def step(x, v, ta, tb):
            return simulate_chain_closed_form(model.blocks, forces, model.links, (x, v), (ta, tb))
    elif route == "ivp" and model.links:
        rel = max(PERIODIC_REL, IVP_PERIODIC_RTOL * rtol)

        def step(x, v, ta, tb):
            return simulate_linked_chain(
                model.blocks, forces, model.links, (x, v), (ta, tb), IvpOptions(rtol=rtol)
            )
    elif route == "ivp":
        rel = max(PERIODIC_REL, IVP_PERIODIC_RTOL * rtol)

        def step(x, v, ta, tb):
            return simulate_chain_ivp(model.blocks, forces, x, v, (ta, tb), rtol=rtol)
    else:
        rel = PERIODIC_REL

        def step(x, v, ta, tb):
            return simulate_chain(model.blocks, forces, x, v, (ta, tb), exact=exact)

    conv = Fraction if exact else float
    forces = None if model.prescribed else model.forces(exact)
    start = ([conv(c) for c in model.x0], [conv(c) for c in model.v0])
    return _periods(model, route, step, start, (conv(model.period), limit, periods is None), rel)


def _periods(model: Crawler, route: Route, step, start, plan, rel: float) -> CrawlerRun:
    """Period after period from ``start`` (``plan``: period, limit, stop when periodic)."""
    T, limit, until_periodic = plan
    x, v = start
    res = None
    periodic = False
    history = []
    lowest: list = []
    for k in range(limit):
        res = step(x, v, k * T, (k + 1) * T)
        history.append(res)
        low = [res.excursion_extrema(j)["d_min"] for j in range(model.n - 1)]
        lowest = low if not lowest else [min(a, b) for a, b in zip(lowest, low, strict=True)]
        x, v = (res.balls.x1, res.balls.v1) if route == "verified" else res.final_state
        periodic = _is_periodic(res, rel)
        if until_periodic and periodic:
            break
    assert res is not None
    drift = () if periodic else None if len(history) < 2 else drifting(history, rel)
    return CrawlerRun(model, res, k + 1, periodic, route, tuple(history), tuple(lowest), drift)


def _verified_run(model: Crawler, periods: int | None, limit: int, digits: int) -> CrawlerRun:
    """The verified route, period by period; again at more precision where too wide."""
    forces = model.forces(True)
    start = (tuple(model.x0), tuple(model.v0))
    guard = GUARD_BITS
    for attempt in range(ATTEMPTS):
        bits = math.ceil(digits * math.log2(10)) + guard

        def step(x, v, ta, tb, bits=bits):
            return simulate_chain_verified(
                model.blocks, forces, model.links, (x, v), (ta, tb), digits, bits
            )

        plan = (model.period, limit, periods is None)
        try:
            run = _periods(model, "verified", step, start, plan, PERIODIC_REL)
        except UndecidedError:
            # undecided at this precision: the enclosures may have grown too wide to tell
            # (they grow from event to event); only at the last precision is it final
            if attempt == ATTEMPTS - 1:
                raise
            guard *= GUARD_GROWTH
            continue
        wide, ratio = _too_wide(run.result, digits)
        if wide is None:
            return run
        # the radii scale with 2^-bits: the bits they lack, and a margin
        guard += max(math.ceil(math.log2(ratio)) + GUARD_BITS // 2, guard)
    raise UndecidedError(
        f"the verified route's enclosure of {wide} stays wider than 10^-{digits} x max(1, "
        f"|value|) at {bits} bits: ask for fewer --digits or fewer periods"
    )


def _too_wide(res: VerifiedChainResult, digits: int) -> tuple[str | None, float]:
    """The enclosed quantity whose radius most exceeds ``10^-digits max(1, |mid|)``.

    Returns its key and ``radius / (10^-digits max(1, |mid|))`` (``(None, ratio)`` when no
    radius exceeds it).
    """
    worst, ratio = None, 0.0
    for key, val in res.enclosed.items():
        for b in val if isinstance(val, list) else [val]:
            r = float(b.rad()) / (10.0**-digits * max(1.0, abs(float(b.mid()))))
            if r > ratio:
                ratio, worst = r, key
    return (worst if ratio > 1 else None), ratio


def drifting(history: Sequence[ChainResult | IvpChainResult], rel: float = PERIODIC_REL) -> tuple:
    """The actuators ``k`` whose excursion ``d_k`` drifts, period after period.

    ``d_k`` drifts when its change over each of the last two periods has the same sign
    and does not shrink (``|delta_K| >= |delta_(K-1)|``, up to ``rel`` times the scale
    ``1 + max |v| + max |d|`` on float data; exactly on rational data). A transient that
    settles shrinks its changes; a drift repeats them. Fewer than two periods: ``()``.
    """
    if len(history) < 2:
        return ()
    a, b = history[-2], history[-1]
    (xa, _), (xm, _) = a.initial_state, a.final_state
    (xb, vb) = b.final_state
    n = len(xa)
    exact = isinstance(xa[0], Fraction)
    scale = 1 + max(abs(w) for w in vb) + max(abs(xb[k + 1] - xb[k]) for k in range(n - 1))
    tol = 0 if exact else rel * float(scale)
    out = []
    for k in range(n - 1):
        d0, d1, d2 = (x[k + 1] - x[k] for x in (xa, xm, xb))
        first, second = d1 - d0, d2 - d1
        if abs(second) > tol and first * second > 0 and abs(second) >= abs(first) - tol:
            out.append(k)
    return tuple(out)


def report_keys(links: bool = False, strokes: bool = False) -> tuple[str, ...]:
    """The keys of :meth:`CrawlerRun.report`, in order.

    ``damper_dissipation`` and ``spring_energy_change`` appear only for a model with
    links (``[[link]]``, ``links=True``); ``actuator_force_min``, ``actuator_force_max``
    and ``actuator_impulses`` only for a prescribed shape (length actuators,
    ``strokes=True``).
    """
    keys = (
        "model",
        "N",
        "period",
        "periods",
        "t_start",
        "t_end",
        "route",
        "accuracy",
        "energy_balance_residual",
        "X",
        "V",
        "block_displacement",
        "actuator_work",
        "actuator_work_positive",
        "actuator_work_absolute",
        "dissipation",
        "damper_dissipation",
        "spring_energy_change",
        "kinetic_energy_change",
        "actuator_force_min",
        "actuator_force_max",
        "actuator_impulses",
        "excursion_min",
        "excursion_max",
        "E",
        "period_error",
        "periodic",
        "crossing",
        "drift",
        "modes",
    )
    drop = () if links else ("damper_dissipation", "spring_energy_change")
    if not strokes:
        drop += ("actuator_force_min", "actuator_force_max", "actuator_impulses")
    return tuple(k for k in keys if k not in drop)


def format_report(rep: Mapping) -> str:
    """The report as text lines (``wormsym simulate --model`` without ``--json``).

    Floats are shown to 12 significant digits; ``--json`` carries them in full. On the
    verified route every enclosed number is shown as ``[digits +/- radius]``, only the
    digits its enclosure guarantees, and the final state and event times follow.
    """

    def show(val: object) -> str:  # floats at 12 significant digits (the JSON keeps all)
        if isinstance(val, float):
            return f"{val:.12g}"
        if isinstance(val, list | tuple):
            return "[" + ", ".join(show(v) for v in val) + "]"
        return str(val)

    enc = rep.get("enclosure")

    def ball(val: object) -> str:  # the verified route: the digits each enclosure guarantees
        if isinstance(val, list):
            return "[" + ", ".join(ball(v) for v in val) + "]"
        return enclosure_text(val, rep["digits"])  # type: ignore[arg-type]

    lines = []
    for k, val in rep.items():
        if k in ("modes", "enclosure"):
            continue
        lines.append(f"{k:24s} {ball(enc[k]) if enc and k in enc else show(val)}")
    for k in ("x_end", "v_end", "event_times") if enc else ():
        lines.append(f"{k:24s} {ball(enc[k])}")
    lines.append("modes per block (state, start, end):")
    for i, ms in enumerate(rep["modes"]):
        lines.append(f"  block {i}:")
        for m in ms:
            lines.append(f"    {m['state']:9s} {m['start']:.12g}  {m['end']:.12g}")
    return "\n".join(lines)


def render_run(run: CrawlerRun, as_json: bool) -> str:
    """The report of ``run`` as ``wormsym simulate --model`` prints it (JSON or text)."""
    try:
        rep = run.report()
    except OverflowError:
        raise ParameterError(
            "a result of the simulation exceeds the float range and cannot be reported "
            "(rescale the model's masses, forces or period)"
        ) from None
    bad = [k for k, v in rep.items() if isinstance(v, float) and not math.isfinite(v)]
    bad += [
        k
        for k, v in rep.items()
        if isinstance(v, list) and any(isinstance(x, float) and not math.isfinite(x) for x in v)
    ]
    if bad:
        raise ParameterError(
            f"{', '.join(bad)} exceed the float range and cannot be reported (rescale the "
            "model's masses, forces or period)"
        )
    if as_json:
        return json.dumps(rep, indent=2, allow_nan=False)
    return format_report(rep)
