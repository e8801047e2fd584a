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
    "figure_gaits",
    "figure_sweep",
    "figure_gaps",
    "REGIME_COLORS",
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


def figure_gaits(gaits: list[tuple[str, Gait]], f_fw: float, f_bw: float, T: float):
    """Force, ``d(t) - d(0)`` and regime timeline of each gait, one column per gait.

    Regimes are block 1 then block 2: ``+`` forward, ``-`` backward, ``0`` stuck.
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(
        3,
        len(gaits),
        figsize=(4.2 * len(gaits), 6.0),
        sharex=True,
        gridspec_kw={"height_ratios": [2, 2, 0.7]},
        squeeze=False,
    )
    for k, (title, g) in enumerate(gaits):
        t, s, modes = _trace(g, f_fw, f_bw, T)
        ax = axes[0][k]
        force = g.force()
        ax.step(t, [force(x) for x in t], where="post")
        ax.set_ylabel("f(t)")
        ax.set_title(title, fontsize=9)
        axes[1][k].plot(t, s["d"] - s["d"][0])
        axes[1][k].set_ylabel("d(t) - d(0)")
        ax3 = axes[2][k]
        for m in modes:
            ax3.axvspan(m["start"], m["end"], color=REGIME_COLORS.get(m["regime"], "#cccccc"))
        ax3.set_yticks([])
        ax3.set_xlabel("t")
        for a in axes[:, k]:
            a.grid(True, alpha=0.3)
    handles = [plt.Line2D([], [], color=c, lw=6, label=r) for r, c in REGIME_COLORS.items()]
    fig.legend(handles=handles, loc="lower center", ncol=9, fontsize=8)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    return fig


def figure_sweep(x, rows_by_problem: dict, xlabel: str):
    """Paper's class, best gait found and proved bound against ``x``, one panel per problem."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(rows_by_problem), figsize=(5.2 * len(rows_by_problem), 3.6))
    axes = np.atleast_1d(axes)
    for ax, (problem, rows) in zip(axes, rows_by_problem.items(), strict=True):
        ax.plot(x, [r.paper for r in rows], "o-", label="paper's class (sampled)")
        ax.plot(x, [r.value for r in rows], "s-", label="best gait found (measured)")
        ax.plot(x, [r.bound for r in rows], "k--", label="proved bound")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("P_u" if problem == "energy" else "V")
        ax.set_title(problem)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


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

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9.0, 3.6))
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
    a1.set_xlabel("L (nondimensional)")
    a1.set_ylabel("V (nondimensional)")
    a2.set_xlabel("L (nondimensional)")
    a2.set_ylabel("gap to the bound (%)")
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    return fig
