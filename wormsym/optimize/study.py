"""Data of the chapter "How good is the paper's gait?" (no logic in the notebook).

:func:`sweep` runs :func:`wormsym.optimize.core.optimize` over a list of points and returns one
row per point; :func:`gait_trace` simulates one period of a gait; :func:`read_gaps` and
:func:`bench_table` read the benches' tables. The figures are drawn in the app layer
(``wormsym.display.plots.figure_gaits``, ``figure_sweep``, ``figure_gaps``).
"""

from __future__ import annotations

import csv
import re
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from wormsym.model.params import Constants, Excursion, Objective, ParameterError
from wormsym.optimize.core import OptimizeResult, _relay_gait, optimize, relay_on_curve
from wormsym.optimize.problem import Gait, Problem
from wormsym.simulate import simulate

__all__ = [
    "Row",
    "GapRow",
    "sweep",
    "read_gaps",
    "MapRow",
    "read_gap_map",
    "gap_map_summary",
    "bench_table",
    "gait_trace",
    "CostRow",
    "cost_table",
    "cost_table_markdown",
]


@dataclass(frozen=True)
class Row:
    """One point of a sweep: its constants, the problem, the result or the error."""

    constants: Constants
    problem: Objective
    result: OptimizeResult | None
    error: str

    @property
    def value(self) -> float:
        """The measured value of the best gait found (nan if none)."""
        return self.result.value if self.result else float("nan")

    @property
    def bound(self) -> float:
        """The proved bound (nan if the point is infeasible)."""
        return self.result.bound if self.result else float("nan")

    @property
    def paper(self) -> float:
        """The paper's class value at the point (nan if the class has none)."""
        pc = self.result.paper_class if self.result else None
        if pc is None:
            return float("nan")
        return pc.P_u if self.problem == "energy" else pc.V


def sweep(
    points: list[Constants],
    problem: Objective,
    fast: bool = True,
    excursion: Excursion = "equal",
    paper: bool = True,
    solve: Callable[..., OptimizeResult] = optimize,
) -> list[Row]:
    """``optimize`` at each point's constants; errors become rows too.

    ``excursion`` and ``paper`` are those of :class:`~wormsym.optimize.problem.Problem`
    and :func:`~wormsym.optimize.core.optimize` (``paper=False``: no paper's class).
    ``solve`` is called as ``optimize`` is (the book passes
    :meth:`wormsym.verbs.stored.Store.optimize`, which reads the search from a file).
    """
    rows = []
    for c in points:
        try:
            res = solve(Problem(problem, excursion, c), fast=fast, paper=paper)
            rows.append(Row(c, problem, res, ""))
        except ParameterError as exc:
            rows.append(Row(c, problem, None, str(exc)))
    return rows


def gait_trace(g: Gait, f_fw: float, f_bw: float, T: float) -> tuple:
    """One simulated period of ``g``: ``(t, sample, modes)`` on 801 times in ``[0, T]``.

    The data of the chapter's gait figure (``wormsym.display.plots.figure_gaits``): the
    exact simulation's sample (:meth:`~wormsym.simulate.result.SimulationResult.sample`)
    and its modes (:meth:`~wormsym.simulate.result.SimulationResult.modes`).
    """
    r = simulate((f_fw, f_bw), g.force(), (0.0, 0.0, *g.state0), periods=1)
    t = np.linspace(0, T, 801)
    return t, r.sample(t), r.modes()


@dataclass(frozen=True)
class GapRow:
    """One row of ``bench/speed_gaps.csv`` (written by ``bench/bench_optimize.py --grid``).

    ``value``, ``bound``, ``gap`` and ``E`` are nan and ``strokes`` 0 where no gait was
    found (``status`` then says why).
    """

    L: float
    excursion: str
    value: float
    bound: float
    gap: float
    status: str
    strokes: int
    E: float


def _cell(x: str) -> float:
    """A bench CSV's number cell: nan where it is empty (no gait found)."""
    return float(x) if x else float("nan")


def read_gaps(path) -> list[GapRow]:
    """The rows of a speed-gap CSV (columns as :class:`GapRow`, then ``seconds``)."""
    num = _cell
    with open(path, newline="") as fh:
        return [
            GapRow(
                float(r["L"]),
                r["excursion"],
                num(r["value"]),
                num(r["bound"]),
                num(r["gap"]),
                r["status"],
                int(r["strokes"]) if r["strokes"] else 0,
                num(r["E"]),
            )
            for r in csv.DictReader(fh)
        ]


@dataclass(frozen=True)
class MapRow:
    """One row of ``bench/gap_map.csv`` (written by ``bench/gap_map.py``).

    ``value``, ``bound`` and ``gap`` are nan where no admissible gait was found (``status``
    then says why).
    """

    ratio: float
    problem: str
    excursion: str
    L: float
    value: float
    bound: float
    gap: float
    status: str


def read_gap_map(path) -> list[MapRow]:
    """The rows of a gap-map CSV (columns as :class:`MapRow`, then ``seconds``)."""
    num = _cell
    with open(path, newline="") as fh:
        return [
            MapRow(
                float(r["ratio"]),
                r["problem"],
                r["excursion"],
                float(r["L"]),
                num(r["value"]),
                num(r["bound"]),
                num(r["gap"]),
                r["status"],
            )  # fmt: skip
            for r in csv.DictReader(fh)
        ]


def gap_map_summary(rows: list[MapRow]) -> list[list[str]]:
    """Per ratio and problem: the points with a gait, the largest and the median gap (%).

    One row per ``(ratio, problem)``: ``[ratio, problem, "found/points", max %, median %]``
    over both variants.
    """
    out = []
    for ratio in sorted({r.ratio for r in rows}):
        for pb in ("speed", "energy"):
            rs = [r for r in rows if r.ratio == ratio and r.problem == pb]
            gaps = sorted(r.gap for r in rs if r.gap == r.gap)
            if gaps:
                h = len(gaps) // 2
                mid = gaps[h] if len(gaps) % 2 else (gaps[h - 1] + gaps[h]) / 2
                cells = [f"{100 * gaps[-1]:.1f}", f"{100 * mid:.1f}"]
            else:
                cells = ["—", "—"]
            out.append([f"{ratio:g}", pb, f"{len(gaps)}/{len(rs)}", *cells])
    return out


def bench_table(path, columns: list[str] | None = None) -> tuple[list[str], list[list[str]]]:
    """The first Markdown table of a bench file: ``(header, rows)``, optionally some columns.

    Cells keep their text, except that a parenthesised note after a value is dropped where
    ``columns`` are chosen (``"5.08 (E = 15, drift 3e-11)"`` -> ``"5.08"``), so that a table
    written for a terminal fits a book column.
    """
    lines = [ln.strip() for ln in open(path).read().splitlines()]
    start = next(i for i, ln in enumerate(lines) if ln.startswith("|"))
    block = []
    for ln in lines[start:]:
        if not ln.startswith("|"):
            break
        block.append([c.strip() for c in ln.strip("|").split("|")])
    header, rows = block[0], [r for r in block[2:]]
    if columns is None:
        return header, rows
    idx = [header.index(c) for c in columns]
    return columns, [[re.sub(r"\s*\(.*\)$", "", r[i]) for i in idx] for r in rows]


#: the excursions of the table of the three costs (chapter 10 and the README)
COST_TABLE_L = (10.0, 28.0, 45.0)


@dataclass(frozen=True)
class CostRow:
    """One excursion of :func:`cost_table`: the relay gait's three costs, the best per cost.

    Attributes
    ----------
    L : float
        The excursion ``E(T) = L``.
    floor : float
        ``f_fw / T``, the proved floor of every cost.
    relay : tuple of float
        ``(P_u, P_positive, P_absolute)`` of the net optimum, the relay gait of full relay
        force ``F = f_u`` (``P_u`` at the floor).
    best : dict
        Per cost, the answer of ``optimize(..., cost=cost, fast=True)``.
    """

    L: float
    floor: float
    relay: tuple[float, float, float]
    best: dict[str, OptimizeResult]


def cost_table(
    constants: Constants, Ls: tuple[float, ...] = COST_TABLE_L, fast: bool = True
) -> list[CostRow]:
    """The three costs at ``constants`` for each ``L`` in ``Ls``: one :class:`CostRow` each.

    Parameters
    ----------
    constants : Constants
        ``T, f_bw, f_fw, f_u`` (``L`` is replaced by each of ``Ls``).
    Ls : tuple of float
        The excursions.
    fast : bool
        ``optimize``'s ``fast`` (the searches are bounded by counts: the same table on
        every machine).

    Returns
    -------
    list of CostRow
    """
    rows = []
    for L in Ls:
        prob = Problem("energy", "equal", constants.replace(L=L))
        rg = relay_on_curve(prob, prob.L, prob.f_u)
        g = _relay_gait(rg, prob)
        best = {
            c: optimize(prob.replace(cost=c), fast=fast) for c in ("net", "positive", "absolute")
        }
        rows.append(CostRow(float(L), prob.floor, (g.P_u, g.P_positive, g.P_absolute), best))
    return rows


def cost_table_markdown(rows: list[CostRow]) -> str:
    """:func:`cost_table`'s rows as a Markdown table (4 significant digits)."""
    head = (
        "| L | relay gait: net | positive | absolute | best positive (gap) "
        "| best absolute (gap) |\n|---|---|---|---|---|---|\n"
    )
    body = []
    for r in rows:
        pos, ab = r.best["positive"], r.best["absolute"]
        body.append(
            f"| {r.L:g} | {r.relay[0]:.4g} | {r.relay[1]:.4g} | {r.relay[2]:.4g} "
            f"| {pos.value:.4g} ({100 * pos.gap:.0f} %) | {ab.value:.4g} ({100 * ab.gap:.0f} %) |"
        )
    return head + "\n".join(body)
