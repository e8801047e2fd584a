"""The verdict of every optimiser: a measured value beside a proved bound, and one protocol.

:func:`verdict` is the one place where a gap to a bound and the word "optimal" are
decided, for both problems (energy: a lower bound on ``P_u``; speed: an upper bound on
``V``), both excursion conditions and the N-block crawlers
(:mod:`wormsym.optimize.chain_search`). :class:`GaitAnswer` is what every answer offers
its readers (the motion files and figures of the app, the JSON of ``wormsym optimize``).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Literal, Protocol

from wormsym.model.params import Objective

__all__ = ["OPTIMAL_GAP", "Verdict", "verdict", "Shown", "Rated", "GaitAnswer"]

#: the relative gap at or below which an answer is called optimal (a closed form or a
#: matched bound); above it the answer is the best gait found
OPTIMAL_GAP = 1e-9

Status = Literal["optimal", "best_found"]


@dataclass(frozen=True)
class Verdict:
    """A measured value beside a proved bound.

    Attributes
    ----------
    value : float
        ``P_u`` (energy) or ``V`` (speed) of the gait, measured.
    bound : float or None
        Proved lower bound on ``P_u`` / upper bound on ``V`` over every admissible
        force; None where none is proved.
    gap : float or None
        ``(value - bound) / bound`` (energy) or ``(bound - value) / bound`` (speed),
        ``>= 0``; None without a bound.
    status : str
        ``"optimal"`` only where ``gap <= OPTIMAL_GAP`` (the value meets the bound).
    """

    value: float
    bound: float | None
    gap: float | None
    status: Status

    @property
    def words(self) -> str:
        """The verdict in words (optimal, or the best found within the gap)."""
        if self.status == "optimal":
            return "optimal: the value meets the proved bound (gap <= 1e-9)"
        if self.gap is None:
            return "best gait found (no proved bound)"
        return f"best gait found, within {100 * self.gap:.3g} % of a proved bound"


def verdict(
    objective: Objective,
    value: float | Fraction,
    bound: float | Fraction | None,
    rtol: float = 1e-9,
) -> Verdict:
    """The verdict on ``value`` against ``bound``: the one rule for every optimiser.

    Parameters
    ----------
    objective : {"energy", "speed"}
        ``bound`` is a lower bound on ``value`` (energy) or an upper bound (speed).
    value : float or Fraction
        The measured value; a Fraction (an exact measurement) keeps the gap exact
        until it is rounded once.
    bound : float or Fraction or None
        The proved bound, or None where none is proved (``gap`` is then None and the
        status ``"best_found"``).
    rtol : float
        How far beyond its bound a measured value may lie (round-off of the
        measurement) before it is a bug.

    Returns
    -------
    Verdict
        ``value`` and ``bound`` as floats, ``gap >= 0`` (0 where the value meets or,
        within ``rtol``, passes the bound).

    Raises
    ------
    RuntimeError
        ``value`` beyond its own proved bound by more than ``rtol`` (a bug: never
        returned as a result).
    """
    if bound is None:
        return Verdict(float(value), None, None, "best_found")
    if objective == "energy":
        if not value >= bound * (1 - rtol):
            raise RuntimeError(
                f"P_u = {float(value):.12g} is below the proved floor {float(bound):.12g}"
            )
        short = value - bound
    else:
        if not value <= bound * (1 + rtol):
            raise RuntimeError(
                f"V = {float(value):.12g} exceeds the proved bound {float(bound):.12g}"
            )
        short = bound - value
    gap = float(short / bound) if short > 0 else 0.0
    status: Status = "optimal" if gap <= OPTIMAL_GAP else "best_found"
    return Verdict(float(value), float(bound), gap, status)


@dataclass(frozen=True)
class Shown:
    """One gait of an answer as it is drawn: a heading, a title and its exact simulation.

    Attributes
    ----------
    head : str
        The heading (the verdict's status and the value).
    title : str
        What the gait is (for an N-block run, the start of the title; the run's own
        description follows it).
    run : object
        The exact simulation: a :class:`wormsym.simulate.SimulationResult` (two blocks)
        or a :class:`wormsym.simulate.crawler.CrawlerRun` (N blocks).
    period : float
        The gait's period.
    """

    head: str
    title: str
    run: object
    period: float


class Rated:
    """The verdict's numbers and the objective as attributes of an answer that holds them.

    For the dataclasses of the N-block and the stroke searches (``CrawlerOptimum``,
    ``StrokeOptimum``): their ``verdict``, ``problem`` and ``bound_reason`` fields, read
    through one set of properties and written into ``--json`` by one method.
    """

    verdict: Verdict
    problem: Objective
    bound_reason: str | None

    def verdict_keys(self) -> dict:
        """The verdict's keys of ``--json``, in their order (with ``bound_reason``)."""
        return {
            "status": self.verdict.status,
            "value": self.verdict.value,
            "bound": self.verdict.bound,
            "bound_reason": self.bound_reason,
            "gap": self.verdict.gap,
        }

    @property
    def objective(self) -> Objective:
        """``"energy"`` or ``"speed"``."""
        return self.problem

    @property
    def value(self) -> float:
        """``P_u`` (energy) or ``V`` (speed), measured exactly (``verdict.value``)."""
        return self.verdict.value

    @property
    def bound(self) -> float | None:
        """The proved bound, or None (``verdict.bound``)."""
        return self.verdict.bound

    @property
    def gap(self) -> float | None:
        """The relative gap to the bound, or None (``verdict.gap``)."""
        return self.verdict.gap

    @property
    def status(self) -> str:
        """``"optimal"`` or ``"best_found"`` (``verdict.status``)."""
        return self.verdict.status


class GaitAnswer(Protocol):
    """What every optimiser's answer offers: the verdict, its gaits drawn, its JSON.

    :class:`wormsym.optimize.core.OptimizeResult` (two blocks) and
    ``wormsym.optimize.chain_search.CrawlerOptimum`` (N blocks) are both one.
    """

    @property
    def verdict(self) -> Verdict:
        """The measured value beside the proved bound."""
        ...

    @property
    def objective(self) -> Objective:
        """``"energy"`` or ``"speed"``."""
        ...

    def shown(self, periods: int) -> list[Shown]:
        """The gaits to draw, the returned one first, simulated exactly over ``periods``."""
        ...

    def as_json(self) -> dict:
        """The keys of ``wormsym optimize --json``."""
        ...
