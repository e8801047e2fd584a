"""``wormsym simulate``: from typed arguments to typed results.

The two-block gait (:func:`simulate_point`) and an N-block crawler model
(:func:`simulate_crawler`).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from wormsym.design import GaitRun, simulate_gait
from wormsym.model.crawler import MAX_PERIODS_ASKED, Crawler
from wormsym.model.labels import show_number
from wormsym.model.params import GAIT_NAMES, GaitParameters, Number, ParameterError, shorten
from wormsym.simulate.crawler import CrawlerRun, render_run, simulate_model
from wormsym.verbs.evaluate import finite, gait_point

__all__ = ["CrawlerRun", "render_run", "simulate_crawler", "simulate_point"]  # the app's names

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


def _two_block(route: str) -> None:
    if route == "float":
        raise ParameterError(
            "--route float needs --model (the two-block simulation has the routes exact and ivp)"
        )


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
    route: str = "exact",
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
    route : {"exact", "ivp"}
        The simulator's route.
    rtol : number
        ``solve_ivp``'s tolerance (:func:`checked_rtol`).
    check, strict : bool
        As in :func:`wormsym.design.evaluate_gait` (the values are exact).

    Returns
    -------
    SimulateResult
    """
    _two_block(route)
    tol = checked_rtol(rtol)
    run = simulate_gait(point, design, method=route, rtol=tol, check=check, strict=strict)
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
    model: Crawler, periods: int | None = None, route: str = "float", rtol: Number = DEFAULT_RTOL
) -> CrawlerRun:
    """``wormsym simulate --model``: an N-block crawler, period by period.

    Parameters
    ----------
    model : Crawler
        The crawler model.
    periods : int, optional
        Simulate this many periods (default: until the motion repeats).
    route : {"exact", "float", "ivp"}
        The simulator's route.
    rtol : number
        The ODE route's tolerance (:func:`checked_rtol`).

    Returns
    -------
    CrawlerRun
    """
    tol = checked_rtol(rtol)
    method = "ivp" if route == "ivp" else "exact"
    return simulate_model(model, periods, route == "exact", method=method, rtol=tol)


@dataclass(frozen=True)
class SimulateRequest:
    """``wormsym simulate``'s two-block arguments; a sweep's point is ``replace(request, L=x)``."""

    T: Number | None = None
    f_bw: Number | None = None
    f_fw: Number | None = None
    f_u: Number | None = None
    L: Number | None = None
    T1: Number | None = None
    u1: Number | None = None
    v1: Number | None = None
    Tmin: Number | None = None
    design: str = "optimal"
    route: str = "exact"
    rtol: Number = DEFAULT_RTOL
    check: bool = True
    strict: bool = False
    periods: int | None = None

    def run(self) -> SimulateResult:
        """:func:`simulate_point` at this request's point (``periods`` needs a model)."""
        numbers = {k: getattr(self, k) for k in GAIT_NAMES}
        if None not in numbers.values() and self.periods is not None:
            raise ParameterError("--periods needs --model")
        _two_block(self.route)
        p = gait_point(numbers, " (or give --model FILE)")
        return simulate_point(p, self.design, self.route, self.rtol, self.check, self.strict)


def simulate_json(request: SimulateRequest) -> dict[str, object]:
    """The object ``wormsym simulate --json`` prints for ``request`` (a sweep's point)."""
    return request.run().as_json()
