"""Data and figures of the chapter "How good is the paper's gait?" (no logic in the notebook).

:func:`sweep` runs :func:`wormsym.optimize.optimize` over a list of points and returns one
row per point; :func:`figure_gaits` draws the force, ``d(t)`` and the mode timeline of two
gaits side by side.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wormsym.optimize.core import OptimizeResult, optimize
from wormsym.optimize.problem import Gait
from wormsym.simulate import simulate

__all__ = [
    "Row",
    "GapRow",
    "sweep",
    "read_gaps",
    "bench_table",
    "figure_gaits",
    "figure_sweep",
    "figure_gaps",
    "REGIME_COLORS",
    "REGIME_KEY",
]


@dataclass(frozen=True)
class Row:
    """One point of a sweep."""

    params: dict
    problem: str
    result: OptimizeResult | None
    error: str

    @property
    def value(self) -> float:
        """The best gait found: its measured value (nan if none)."""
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


def sweep(points: list[dict], problem: str, fast: bool = True) -> list[Row]:
    """``optimize`` at each point (``T, f_bw, f_fw, f_u, L``); errors become rows too."""
    from wormsym.model.params import ParameterError

    rows = []
    for p in points:
        try:
            rows.append(Row(p, problem, optimize(problem, fast=fast, **p), ""))
        except ParameterError as exc:
            rows.append(Row(p, problem, None, str(exc)))
    return rows


REGIME_COLORS = {
    "++": "#2ca02c",
    "-+": "#d62728",
    "+-": "#ff7f0e",
    "0+": "#1f77b4",
    "+0": "#17becf",
    "00": "#7f7f7f",
    "-0": "#9467bd",
    "0-": "#8c564b",
    "--": "#000000",
}


def _trace(g: Gait, f_fw: float, f_bw: float, T: float):
    r = simulate((f_fw, f_bw), g.force(), (0.0, 0.0, *g.state0), periods=1)
    t = np.linspace(0, T, 801)
    return t, r.sample(t), r.modes()


#: how the regime codes read (the legend's title)
REGIME_KEY = "regime (block 1, block 2): + forward, - backward, 0 stuck"


def figure_gaits(gaits: list[tuple[str, Gait]], f_fw: float, f_bw: float, T: float):
    """Force, ``d(t) - d(0)`` and regime timeline of each gait, one column per gait.

    Regimes are block 1 then block 2: ``+`` forward, ``-`` backward, ``0`` stuck (the
    legend's title, :data:`REGIME_KEY`, says so). At most three gaits fit the book's
    column (:data:`wormsym.app.plots.MAX_WIDTH`).
    """
    import matplotlib.pyplot as plt

    from wormsym.app.plots import DPI, MAX_WIDTH, nondimensional

    n = len(gaits)
    fig, axes = plt.subplots(
        3,
        n,
        figsize=(min(MAX_WIDTH, 2.6 * n + 0.6), 6.6),
        dpi=DPI,
        sharex=True,
        gridspec_kw={"height_ratios": [2, 2, 0.6]},
        squeeze=False,
    )
    for k, (title, g) in enumerate(gaits):
        t, s, modes = _trace(g, f_fw, f_bw, T)
        ax = axes[0][k]
        force = g.force()
        ax.step(t, [force(x) for x in t], where="post")
        ax.set_ylabel("force f(t)")
        ax.set_title(title, fontsize=8)
        axes[1][k].plot(t, s["d"] - s["d"][0])
        axes[1][k].set_ylabel("d(t) - d(0)")
        ax3 = axes[2][k]
        for m in modes:
            ax3.axvspan(m["start"], m["end"], color=REGIME_COLORS.get(m["regime"], "#cccccc"))
        ax3.set_yticks([])
        ax3.set_ylabel("regime")
        ax3.set_xlabel("t")
        for a in axes[:, k]:
            a.grid(True, alpha=0.3)
            a.tick_params(labelsize=8)
            a.yaxis.label.set_size(8)
            a.xaxis.label.set_size(8)
    handles = [plt.Line2D([], [], color=c, lw=8, label=r) for r, c in REGIME_COLORS.items()]
    fig.legend(
        handles=handles,
        loc="lower center",
        ncol=9,
        fontsize=9,
        title=REGIME_KEY,
        title_fontsize=9,
        handlelength=1.6,
        columnspacing=1.0,
        bbox_to_anchor=(0.5, 0.025),
    )
    return nondimensional(fig, legend_below=True)


def figure_sweep(x, rows_by_problem: dict, xlabel: str):
    """Paper's class, best gait found and proved bound against ``x``, one panel per problem."""
    import matplotlib.pyplot as plt

    from wormsym.app.plots import DPI, MAX_WIDTH, nondimensional

    n = len(rows_by_problem)
    fig, axes = plt.subplots(1, n, figsize=(min(MAX_WIDTH, 3.6 * n), 3.6), dpi=DPI)
    axes = np.atleast_1d(axes)
    for ax, (problem, rows) in zip(axes, rows_by_problem.items(), strict=True):
        ax.plot(x, [r.paper for r in rows], "o-", label="paper's class (sampled)")
        ax.plot(x, [r.value for r in rows], "s-", label="best gait found (measured)")
        ax.plot(x, [r.bound for r in rows], "k--", label="proved bound")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("P_u (work per time and distance)" if problem == "energy" else "speed V")
        ax.set_title(problem, fontsize=9)
        ax.grid(True, alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8, bbox_to_anchor=(0.5, 0.03))
    return nondimensional(fig, legend_below=True)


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


def read_gaps(path) -> list[GapRow]:
    """The rows of a speed-gap CSV (columns as :class:`GapRow`, then ``seconds``)."""
    import csv

    def num(x: str) -> float:
        return float(x) if x else float("nan")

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


def figure_gaps(rows: list[GapRow]):
    """Best speed found and proved bound against ``L`` (left), the gap in % (right)."""
    import matplotlib.pyplot as plt

    from wormsym.app.plots import DPI, MAX_WIDTH, nondimensional

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(MAX_WIDTH, 3.8), dpi=DPI)
    for exc, mk in (("equal", "o-"), ("at-most", "s--")):
        rs = [r for r in rows if r.excursion == exc]
        a1.plot(
            [r.L for r in rs],
            [r.value for r in rs],
            mk,
            ms=3,
            label=f"best found, E {'=' if exc == 'equal' else '<='} L",
        )
        a2.plot(
            [r.L for r in rs],
            [100 * r.gap for r in rs],
            mk,
            ms=3,
            label=f"E {'=' if exc == 'equal' else '<='} L",
        )
    rs = [r for r in rows if r.excursion == "at-most"]
    a1.plot([r.L for r in rs], [r.bound for r in rs], "k:", label="proved bound")
    a1.set_xlabel("L (excursion window)")
    a1.set_ylabel("speed V")
    a2.set_xlabel("L (excursion window)")
    a2.set_ylabel("gap to the bound (%)")
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
        a.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), fontsize=7.5)
    return nondimensional(fig)


def bench_table(path, columns: list[str] | None = None) -> tuple[list[str], list[list[str]]]:
    """The first Markdown table of a bench file: ``(header, rows)``, optionally some columns.

    Cells keep their text, except that a parenthesised note after a value is dropped where
    ``columns`` are chosen (``"5.08 (E = 15, drift 3e-11)"`` -> ``"5.08"``), so that a table
    written for a terminal fits a book column.
    """
    import re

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
