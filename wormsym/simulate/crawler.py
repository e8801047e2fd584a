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
        ``"rational"``, ``"double"``, ``"ivp"`` or ``"closed-form"``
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

        Its keys are :func:`wormsym.simulate.crawler.report_keys` (of ``bool(links)``).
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
        (:func:`~wormsym.simulate.closed.simulate_chain_closed_form`). A model with links
        (springs, dampers) runs on ``"ivp"`` and ``"closed-form"`` only.
    max_periods : int
        The limit without ``periods``.
    rtol : float
        The ODE route's relative tolerance (a positive number).

    Returns
    -------
    CrawlerRun
        Its ``route`` is ``route``.

    Notes
    -----
    ``periodic`` means ``period_error == 0`` on rational data and
    ``period_error <= rel * (1 + max_i |v_i| + max_k |d_k|)`` (at the period's start)
    otherwise, with ``rel = PERIODIC_REL`` (1e-10) for floats and
    ``rel = max(PERIODIC_REL, IVP_PERIODIC_RTOL * rtol)`` (``100 rtol``) for the ODE
    route, whose states carry the integrator's error.
    """
    if route not in ROUTES:
        raise ParameterError(
            f"route must be one of {', '.join(ROUTES)}, got {shorten(repr(route))}"
        )
    rtol = check_tolerance("rtol", rtol)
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
    if model.links and route not in ("ivp", "closed-form"):
        raise ParameterError(
            f"model {shorten(repr(model.name))} has springs or dampers ([[link]]); the "
            f"{route} route is event-driven for piecewise-constant forces alone: use --route "
            "ivp or --route closed-form"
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
    x, v = [conv(c) for c in model.x0], [conv(c) for c in model.v0]
    T = conv(model.period)
    res = None
    periodic = False
    history = []
    lowest: list = []
    for k in range(limit):
        res = step(x, v, k * T, (k + 1) * T)
        history.append(res)
        low = [res.excursion_extrema(j)["d_min"] for j in range(model.n - 1)]
        lowest = low if not lowest else [min(a, b) for a, b in zip(lowest, low, strict=True)]
        x, v = res.final_state
        periodic = _is_periodic(res, rel)
        if periods is None and periodic:
            break
    assert res is not None
    drift = () if periodic else None if len(history) < 2 else drifting(history, rel)
    return CrawlerRun(model, res, k + 1, periodic, route, tuple(history), tuple(lowest), drift)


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

    Floats are shown to 12 significant digits; ``--json`` carries them in full.
    """

    def show(val: object) -> str:  # floats at 12 significant digits (the JSON keeps all)
        if isinstance(val, float):
            return f"{val:.12g}"
        if isinstance(val, list | tuple):
            return "[" + ", ".join(show(v) for v in val) + "]"
        return str(val)

    lines = []
    for k, val in rep.items():
        if k == "modes":
            continue
        lines.append(f"{k:24s} {show(val)}")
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
