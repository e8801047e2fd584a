"""``wormsym simulate``: from typed arguments to typed results.

The two-block gait (:func:`simulate_point`) and an N-block crawler model
(:func:`simulate_crawler`).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from fractions import Fraction

from wormsym.design import EvaluationOptions, GaitRun, simulate_gait
from wormsym.model.crawler import MAX_PERIODS_ASKED, Crawler, load_model
from wormsym.model.labels import show_number
from wormsym.model.params import (
    ROUTE_WORDS,
    ROUTES,
    GaitParameters,
    Number,
    ParameterError,
    Route,
    shorten,
)
from wormsym.simulate.crawler import CrawlerRun, render_run, simulate_model
from wormsym.simulate.verified import DEFAULT_DIGITS, check_digits
from wormsym.verbs.evaluate import GaitRequest, finite

__all__ = [
    "CrawlerRun",
    "SimulateModelRequest",
    "render_run",
    "simulate_crawler",
    "simulate_model_json",
    "simulate_point",
]  # the app's names

#: the tolerance of ``solve_ivp`` a simulation takes: ``RTOL_RANGE[0] <= rtol <= RTOL_RANGE[1]``
RTOL_RANGE = (1e-13, 1e-3)
#: the default of ``--rtol``
DEFAULT_RTOL = Fraction(1, 10**10)


def checked_rtol(rtol: Number) -> float:
    """``rtol`` as a float in :data:`RTOL_RANGE` (both routes of ``simulate``), or an error.

    Parameters
    ----------
    rtol : number
        The tolerance.

    Returns
    -------
    float
    """
    x = float(rtol)
    if not RTOL_RANGE[0] <= x <= RTOL_RANGE[1]:
        raise ParameterError(f"--rtol must satisfy 1e-13 <= rtol <= 1e-3, got {show_number(rtol)}")
    return x


#: the default of ``--route`` on both paths (two-block and ``--model``)
DEFAULT_ROUTE: Route = "double"
#: the routes of the two-block gait (``rational`` runs crawler models)
TWO_BLOCK_ROUTES: tuple[Route, ...] = ("double", "ivp")
#: the former spellings of ``--route``: per path (two-block, ``--model``), the route meant
FORMER_ROUTES: dict[str, tuple[Route, Route]] = {
    "exact": ("double", "rational"),  # the two-block "exact" route ran in doubles
    "float": ("double", "double"),
}


def checked_route(route: str, model: bool) -> Route:
    """``route`` as a :data:`~wormsym.model.params.Route` of the path, or an error.

    Parameters
    ----------
    route : str
        A value of ``--route``.
    model : bool
        The ``--model`` path (N blocks; every route) or the two-block gait (``double``
        and ``ivp``).

    Returns
    -------
    Route

    Raises
    ------
    ParameterError
        A former spelling (one line naming the route it meant on this path) or a route
        the path does not have.
    """
    if route in FORMER_ROUTES:
        two, crawler = FORMER_ROUTES[route]
        new = crawler if model else two
        path = "" if two == crawler else " with --model" if model else " for the two-block gait"
        meant = f": what {route} meant{path}" if path else ""
        raise ParameterError(
            f"--route {route} was replaced by --route {new} ({ROUTE_WORDS[new]}{meant})"
        )
    if route not in ROUTES:
        raise ParameterError(
            f"argument --route: invalid choice: {shorten(repr(route))} (choose from "
            f"{', '.join(ROUTES)})"
        )
    if not model and route not in TWO_BLOCK_ROUTES:
        raise ParameterError(
            f"--route {route} needs --model (the two-block gait has the routes "
            f"{' and '.join(TWO_BLOCK_ROUTES)})"
        )
    return route  # type: ignore[return-value]


@dataclass(frozen=True)
class SimulateResult:
    """One simulated period of the two-block gait: the point, its values, the run, summary.

    ``summary`` is the object ``wormsym simulate --json`` prints (finite numbers only).
    """

    point: GaitParameters
    values: dict
    run: GaitRun
    summary: dict

    def as_json(self) -> dict[str, object]:
        """The object ``wormsym simulate --json`` prints."""
        return finite("", self.summary)  # type: ignore[return-value]

    @property
    def unattainable_note(self) -> str | None:
        """The note of an optimal design whose ``L`` is not attainable (None: none)."""
        if self.run.kind != "optimal" or self.run.meets_L:
            return None
        v = self.values
        return (
            f"L = {float(self.point.L):.12g} is not attainable "
            f"(E in [{float(v['E_min']):.12g}, {float(v['E_max']):.12g}]); "
            "H and I are constant, so E(T) != L"
        )


def simulate_point(
    point: GaitParameters,
    design: str = "optimal",
    route: Route = DEFAULT_ROUTE,
    rtol: Number = DEFAULT_RTOL,
    check: bool = True,
    strict: bool = False,
) -> SimulateResult:
    """Build the gait's force over one period from the derived values and simulate it.

    Parameters
    ----------
    point : GaitParameters
        The nine parameters of the gait.
    design : {"optimal", "constant"}
        The design of :func:`wormsym.design.simulate_gait`.
    route : {"double", "ivp"}
        The simulator's route (``checked_route``).
    rtol : number
        ``solve_ivp``'s tolerance (``checked_rtol``).
    check, strict : bool
        As in :func:`wormsym.design.evaluate_gait` (the values are exact).

    Returns
    -------
    SimulateResult
    """
    route = checked_route(route, model=False)
    tol = checked_rtol(rtol)
    evaluation = EvaluationOptions("rational", check, strict)
    run = simulate_gait(point, design, route=route, rtol=tol, evaluation=evaluation)
    out = run.summary()
    if out["X"] == 0:
        raise ParameterError(
            "P_u = W / (T X) is undefined: the simulated gait does not move (X = 0)"
        )
    finite("", out)  # also in the table: no silent NaN or inf
    return SimulateResult(point, run.values, run, out)


def checked_periods(periods: object) -> int | None:
    """``--periods`` as an int in ``[1, MAX_PERIODS_ASKED]`` (None: until it repeats).

    Parameters
    ----------
    periods : object
        None, an int or its text.

    Returns
    -------
    int or None
    """
    if periods is None:
        return None
    text = str(periods).strip()
    ok = text.isascii() and text.isdigit() and len(text) <= 6
    if not ok or not 1 <= int(text) <= MAX_PERIODS_ASKED:
        raise ParameterError(
            f"--periods must be an integer in [1, {MAX_PERIODS_ASKED}], got "
            f"{shorten(repr(periods))}"
        )
    return int(text)


def simulate_crawler(
    model: Crawler,
    periods: int | None = None,
    route: Route = DEFAULT_ROUTE,
    rtol: Number = DEFAULT_RTOL,
    digits: int | str | None = None,
) -> CrawlerRun:
    """``wormsym simulate --model``: an N-block crawler, period by period.

    Parameters
    ----------
    model : Crawler
        The crawler model.
    periods : int, optional
        Simulate this many periods (default: until the motion repeats).
    route : {"double", "rational", "ivp", "closed-form", "verified"}
        The simulator's route (``checked_route``).
    rtol : number
        The ODE route's tolerance (``checked_rtol``).
    digits : int or str, optional
        The verified route's digits (``--digits``, in
        ``wormsym.simulate.verified.DIGITS_RANGE``; default 30); only with ``verified``.

    Returns
    -------
    CrawlerRun
    """
    route = checked_route(route, model=True)
    if digits is not None and route != "verified":
        raise ParameterError(f"--digits applies to --route verified only, not --route {route}")
    places = DEFAULT_DIGITS if digits is None else check_digits(digits)
    return simulate_model(model, periods, route, rtol=checked_rtol(rtol), digits=places)


@dataclass(frozen=True)
class SimulateRequest(GaitRequest):
    """``wormsym simulate``'s two-block arguments; a sweep's point is ``replace(request, L=x)``."""

    design: str = "optimal"
    route: Route = DEFAULT_ROUTE
    rtol: Number = DEFAULT_RTOL
    check: bool = True
    strict: bool = False
    periods: int | None = None

    def __post_init__(self) -> None:
        checked_route(self.route, model=False)  # a sweep refuses it before any point

    def run(self) -> SimulateResult:
        """:func:`simulate_point` at this request's point (``periods`` needs a model)."""
        if None not in self.numbers().values() and self.periods is not None:
            raise ParameterError("--periods needs --model")
        p = self.gait(" (or give --model FILE)")
        return simulate_point(p, self.design, self.route, self.rtol, self.check, self.strict)


def simulate_json(request: SimulateRequest) -> dict[str, object]:
    """The object ``wormsym simulate --json`` prints for ``request`` (a sweep's point)."""
    return request.run().as_json()


@dataclass(frozen=True)
class SimulateModelRequest:
    """``wormsym simulate --model FILE``'s arguments; a sweep's point replaces its numbers.

    ``model`` is a built-in model's name or a model file's path (read at each point, so a
    sweep's workers need no model object); ``periods``, ``rtol`` and ``digits`` are the
    numbers a sweep may vary (``sweep simulate --model M --digits 10:40:10``), ``route``
    the simulator's route.
    """

    model: str
    periods: int | str | None = None
    route: Route = DEFAULT_ROUTE
    rtol: Number = DEFAULT_RTOL
    digits: int | str | None = None

    def __post_init__(self) -> None:
        checked_route(self.route, model=True)  # a sweep refuses it before any point

    def run(self) -> CrawlerRun:
        """:func:`simulate_crawler` on the model at this request's numbers."""
        periods = checked_periods(None if self.periods is None else _integer(self.periods))
        digits = None if self.digits is None else _integer(self.digits)
        return simulate_crawler(load_model(self.model), periods, self.route, self.rtol, digits)


def _integer(x: object) -> object:
    """A whole number given as a float or a Fraction (a sweep's value) as its int text."""
    if isinstance(x, float | Fraction) and x == int(x):
        return str(int(x))
    return x


def simulate_model_json(request: SimulateModelRequest) -> dict[str, object]:
    """The object ``wormsym simulate --model --json`` prints for ``request`` (a sweep's point)."""
    return json.loads(render_run(request.run(), True))
