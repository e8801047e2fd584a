"""Figures of the reproduction, in one style. Plotting only: data come from the caller.

Each function returns a :class:`matplotlib.figure.Figure` (shown inline in a notebook);
:func:`save` writes it as PNG and SVG with deterministic metadata. Every axis is labelled;
the model is nondimensional, which each figure says once (:func:`nondimensional`).
Figures are at most :data:`MAX_WIDTH` inches wide, so that the book's ~700 px column shows
them at (nearly) full size, and legends sit beside or below the data, not on it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from wormsym.display.drawing import text_overlaps
from wormsym.verbs.outdir import OutputTransaction

MODE_COLORS = {
    1: "#1f77b4",
    2: "#ff7f0e",
    3: "#2ca02c",
    4: "#d62728",
    5: "#9467bd",
    6: "#8c564b",
    None: "#7f7f7f",
}
FIGSIZE = (6.4, 4.2)
#: the resolution of raster figures, dots per inch
DPI = 100
#: the widest figure (inches, at :data:`DPI`): the book's text column is about 700 px
MAX_WIDTH = 7.2
#: the note every figure carries once: the model has no units
NOTE = "nondimensional units"


def nondimensional(fig, legend_below: bool = False):
    """Lay ``fig`` out and add the note :data:`NOTE` once, at its bottom right corner.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (its axes labelled by the caller).
    legend_below : bool
        Leave room at the bottom for a figure legend (``fig.legend(loc="lower center")``).

    Returns
    -------
    matplotlib.figure.Figure
        ``fig``.
    """
    fig.tight_layout(rect=(0, 0.12 if legend_below else 0.04, 1, 1))
    fig.text(0.995, 0.005, NOTE, ha="right", va="bottom", fontsize=7.5, color="0.35")
    return fig


def held(fig):
    """Raise unless ``fig`` holds its text (:func:`wormsym.display.drawing.text_overlaps`).

    The book's inline figures call it before they are shown, so a label over the data or
    another label, or one clipped at the edge, fails the build.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A drawn or undrawn figure.

    Returns
    -------
    matplotlib.figure.Figure
        ``fig``.

    Raises
    ------
    ValueError
        Every place where the text fails to hold, one a line.
    """
    bad = text_overlaps(fig)
    if bad:
        raise ValueError("the figure does not hold its text:\n" + "\n".join(bad))
    return fig


def _outside(ax, ncol: int = 1, **kw) -> None:
    """The legend of ``ax`` below it, off the data."""
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=ncol, fontsize=7.5, **kw)


def _style(*axes) -> None:
    for ax in axes:
        ax.grid(True, alpha=0.3)
        for side in ("top", "right"):
            ax.spines[side].set_visible(False)


def t2_figure(rho, measured, derived, printed, T: float):
    """Case-2 duration against ``rho``: simulated, derived and printed ``T2`` (chapter 2).

    The printed formula exceeds ``T/2`` and grows without bound as ``rho -> 1``: the y axis
    stops above ``T/2`` and the curve's way out is marked. ``rho, measured, derived,
    printed`` are arrays of one length.
    """
    rho, printed = np.asarray(rho, dtype=float), np.asarray(printed, dtype=float)
    top = 1.25 * T
    fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=DPI)
    ax.plot(rho, measured, "o", label="simulated case-2 duration")
    ax.plot(rho, derived, "k-", label="derived T2")
    ax.plot(rho, printed, "r--", label="printed eqn_T2 (leaves the plot)")
    ax.axhline(T / 2, color="gray", lw=1, ls="-.", label=f"T/2 = {T / 2:g} (half period)")
    ax.text(rho[0], T / 2, "  T/2", va="bottom", ha="left", fontsize=8, color="0.35")
    out = printed > top
    if out.any():
        k = int(np.argmax(out))  # the curve leaves between samples k - 1 and k
        x_out = float(np.interp(top, printed[k - 1 : k + 1], rho[k - 1 : k + 1])) if k else rho[0]
        ax.annotate(
            f"printed T2 off scale:\n{printed[-1]:.3g} at rho = {rho[-1]:g}",
            xy=(x_out, top),
            xytext=(0.6, 0.62),
            textcoords="axes fraction",
            fontsize=8,
            color="r",
            arrowprops={"arrowstyle": "->", "color": "r"},
        )
    ax.set_ylim(0, top)
    ax.set_xlabel("rho = f_fw / f_bw")
    ax.set_ylabel("duration of case 2, T2")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), fontsize=8)
    _style(ax)
    return nondimensional(fig)


def energy_figure(t, work, dissipation, ends=None):
    """Cumulative actuator work and friction dissipation over one period (chapter 4).

    ``t, work, dissipation`` are arrays of one length (continuous curves, sampled densely
    by the caller); ``ends``: the times of the simulation's events (ticks on the axis).
    """
    fig, ax = plt.subplots(figsize=(6.4, 3.4), dpi=DPI)
    ax.plot(t, work, color="tab:blue", label="actuator work  ∫ f (x2' - x1') dt")
    ax.plot(t, dissipation, color="tab:orange", label="friction dissipation")
    if ends is not None:
        ax.plot(ends, np.zeros_like(ends), "|", color="0.4", ms=8, label="events (piece ends)")
    ax.set_xlabel("t")
    ax.set_ylabel("energy since t = 0")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), fontsize=8)
    _style(ax)
    return nondimensional(fig)


def v1_bounds_figure(u, v_lo, v_hi, v_lo_printed, point):
    """The feasible ``(u1, v1)`` region, the printed lower bound and a gait (chapter 6).

    Left: the region, as the paper draws it; right: the same measured from the derived
    lower bound (``v1 - v1_lo``), where the printed bound and the point between the two
    bounds are apart. ``u, v_lo, v_hi, v_lo_printed`` are arrays over ``u1``; ``point``
    is ``(u1, v1)``.
    """
    u, v_lo, v_hi = (np.asarray(x, dtype=float) for x in (u, v_lo, v_hi))
    v_lo_printed = np.asarray(v_lo_printed, dtype=float)
    pu, pv = point
    fig, (a, b) = plt.subplots(1, 2, figsize=(MAX_WIDTH, 3.9), dpi=DPI)
    a.fill_between(u, v_lo, v_hi, alpha=0.3, label="feasible (derived)")
    a.plot(u, v_lo_printed, "r--", label="printed lower bound of v1")
    a.plot(pu, pv, "k*", ms=10, label="simulated gait")
    a.set_xlabel("u1")
    a.set_ylabel("v1")
    a.set_title("(a) the region", fontsize=9)
    lo_at = float(np.interp(pu, u, v_lo))
    b.axhline(0, color="tab:blue", lw=1.5, label="derived lower bound (0)")
    b.plot(u, v_lo_printed - v_lo, "r--", label="printed lower bound")
    b.plot(pu, pv - lo_at, "k*", ms=10, label="simulated gait")
    b.fill_between(
        u, 0, v_lo_printed - v_lo, color="r", alpha=0.08, lw=0, label="feasible, excluded by print"
    )
    b.set_xlabel("u1")
    b.set_ylabel("v1 - derived lower bound")
    b.set_title("(b) zoom: measured from the derived bound", fontsize=9)
    _outside(a)
    _outside(b)
    _style(a, b)
    return nondimensional(fig)


def figure2(sample: dict, modes: np.ndarray, title: str):
    """(v, u) and (d, v) projections of a periodic orbit, coloured by mode."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(MAX_WIDTH, 4.4), dpi=DPI)
    for c in range(1, 7):
        m = modes == c
        a.plot(
            np.where(m, sample["v"], np.nan),
            np.where(m, sample["u"], np.nan),
            color=MODE_COLORS[c],
            lw=2,
        )
        b.plot(
            np.where(m, sample["d"], np.nan),
            np.where(m, sample["v"], np.nan),
            color=MODE_COLORS[c],
            lw=2,
        )
    lim = 1.1 * max(np.abs(sample["v"]).max(), np.abs(sample["u"]).max())
    vv = np.linspace(-lim, lim, 3)
    a.plot(vv, vv, "k--", lw=0.8, label="x1' = 0 (u = v)")
    a.plot(vv, -vv, "k:", lw=0.8, label="x2' = 0 (u = -v)")
    b.axhline(0, color="k", lw=0.8, ls="--")
    a.set_xlabel("v = (x2' - x1')/2")
    a.set_ylabel("u = (x1' + x2')/2")
    a.set_title("(a) (v, u) plane", fontsize=9)
    b.set_xlabel("d = x2 - x1")
    b.set_ylabel("v")
    b.set_title("(b) (d, v) plane; v = 0 dashed", fontsize=9)
    handles = [
        plt.Line2D([], [], color=MODE_COLORS[c], lw=2, label=f"case {c}") for c in range(1, 7)
    ]
    _outside(b, ncol=3, handles=handles)
    _outside(a, ncol=1)
    _style(a, b)
    fig.suptitle(title, fontsize=9)
    return nondimensional(fig)


@dataclass(frozen=True)
class Figure3Map:
    """What Fig. 3 draws: P_u over the grid of (T1r, Tminr), its regions and its points.

    Attributes
    ----------
    T1r, Tminr : numpy.ndarray
        The grid's axes.
    P_u : numpy.ndarray
        ``P_u`` at each ``(T1r, Tminr)``, shape ``(len(T1r), len(Tminr))``.
    attainable, feasible : numpy.ndarray of bool
        Where L is attainable (outlined) and where a gait exists (STEP 4 as derived; the
        rest is hatched), of the shape of ``P_u``.
    line_Tminr : float
        The ``Tminr`` of the minimum over ``Tminr`` (the same for every ``T1r``).
    paper_point : tuple of float
        The paper's minimum ``(T1r, Tminr)``.
    """

    T1r: np.ndarray
    Tminr: np.ndarray
    P_u: np.ndarray
    attainable: np.ndarray
    feasible: np.ndarray
    line_Tminr: float
    paper_point: tuple[float, float]

    @classmethod
    def of(cls, fig3: Mapping[str, object], paper_point: tuple[float, float]) -> Figure3Map:
        """From the reproduction's data, ``wormsym.paper.reproduce``'s ``fig3``."""
        keys = ("T1r", "Tminr", "P_u", "attainable", "feasible", "line_Tminr")
        return cls(**{k: fig3[k] for k in keys}, paper_point=paper_point)  # type: ignore[arg-type]


def figure3(data: Figure3Map, title: str, printed_T1r_max: float | None = None):
    """P_u over (T1r, Tminr) with the line of minima and the paper's point.

    Attainability of L is outlined, the infeasible region (STEP 4 as derived: ``feasible``
    false) hatched; ``printed_T1r_max``, if given, is drawn as a dashed line: where the
    paper's printed ``K`` of ``eqn_bound_final_v`` (an erratum) would end the feasible part.
    """
    T1r, Tminr, P_u, line_Tminr = data.T1r, data.Tminr, data.P_u, data.line_Tminr
    attainable, feasible, paper_point = data.attainable, data.feasible, data.paper_point
    fig, ax = plt.subplots(figsize=(6.4, 5.0), dpi=DPI)
    pc = ax.pcolormesh(T1r, Tminr, P_u.T, shading="auto", cmap="viridis", rasterized=True)
    fig.colorbar(pc, ax=ax, label="P_u (optimal G, E(T) = L)")
    ax.plot(
        T1r,
        np.full_like(T1r, line_Tminr),
        "w-",
        lw=1.5,
        label=f"minimum over Tminr (= {line_Tminr:.6f}) for every T1r",
    )
    ax.plot(*paper_point, "r*", ms=12, label="paper's minimum (0.363635, 0.563214)")
    if not feasible.all():
        ax.contourf(
            T1r,
            Tminr,
            (~feasible).T.astype(float),
            levels=[0.5, 1.5],
            colors="none",
            hatches=["//"],
        )
        ax.plot([], [], " ", label="hatched: no feasible gait (STEP 4, as derived)")
    if printed_T1r_max is not None:
        ax.axvline(printed_T1r_max, color="w", ls="--", lw=1)
        ax.plot(
            [],
            [],
            "--",
            color="0.3",
            lw=1,
            label="dashed: the paper's printed K (erratum) ends feasibility at "
            f"T1r = {printed_T1r_max:.4f}",
        )
    if attainable.any():
        ax.contour(T1r, Tminr, attainable.T.astype(float), levels=[0.5], colors="w", linestyles=":")
    ax.set_xlabel("T1r (relative position of T1 in its interval)")
    ax.set_ylabel("Tminr (relative position of Tmin in its interval)")
    ax.set_title(title, fontsize=9)
    _outside(ax, facecolor="0.75")  # grey: the white line of minima shows in the legend
    return nondimensional(fig)


def figure4(t: np.ndarray, f: np.ndarray, marks: dict, title: str):
    """The actuator force over one period."""
    fig, ax = plt.subplots(figsize=FIGSIZE, dpi=DPI)
    ax.step(t, f, where="post", color="k", lw=1.5, label="f(t)")
    top = float(np.max(f))
    for name, x in marks.items():
        ax.axvline(x, color="r", ls=":", lw=1)
        ax.annotate(name, (x, 0.55 * top), rotation=90, fontsize=8, ha="right", color="r")
    ax.set_xlabel("t")
    ax.set_ylabel("actuator force f")
    ax.set_title(title, fontsize=9)
    _style(ax)
    return nondimensional(fig)


def figure5(sample: dict, title: str):
    """x1, x2 and the centre of mass over one period."""
    fig, ax = plt.subplots(figsize=FIGSIZE, dpi=DPI)
    ax.plot(sample["t"], sample["x2"], color="tab:blue", label="x2 (head)")
    ax.plot(
        sample["t"], (sample["x1"] + sample["x2"]) / 2, color="k", ls="--", label="centre of mass"
    )
    ax.plot(sample["t"], sample["x1"], color="tab:red", label="x1 (tail)")
    ax.set_xlabel("t")
    ax.set_ylabel("position")
    ax.set_title(title, fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), fontsize=8)
    _style(ax)
    return nondimensional(fig)


def mass_ratio_figure(ratio, X, W, X_sim, W_sim, valid, T: float):
    """V and work per distance of the unequal gait against ``m2/m1``; ``valid`` shaded.

    ``ratio, X, W, X_sim, W_sim`` are arrays of one length (closed forms and simulation);
    ``valid`` is a boolean array (where the derivation's conditions hold); ``T`` the period.
    """
    fig, ax = plt.subplots(1, 2, figsize=(MAX_WIDTH, 3.8), dpi=DPI)
    r = np.asarray(ratio)
    ok = np.asarray(valid, dtype=bool)
    # the closed forms are the gait's values only where the conditions hold: gaps elsewhere
    Xc = np.where(ok, np.asarray(X, dtype=float), np.nan)
    Wc = np.where(ok, np.asarray(W, dtype=float), np.nan)
    ax[0].plot(r, Xc / T, "-", label="closed form (where its conditions hold)")
    ax[0].plot(r, np.asarray(X_sim) / T, "o", ms=3, label="exact simulation")
    ax[1].plot(r, Wc / Xc, "-", label="closed form")
    ax[1].plot(r, np.asarray(W_sim) / np.asarray(X_sim), "o", ms=3, label="exact simulation")
    for a, lab in zip(ax, ("V", "work per distance W/X"), strict=True):
        if ok.any():
            a.axvspan(r[ok].min(), r[ok].max(), color="0.92", zorder=0)
        a.set_xlabel("m2/m1")
        a.set_ylabel(lab)
        _outside(a)
    _style(*ax)
    return nondimensional(fig)


def wave_figure(n, V, V_sim, wpd, wpd_sim, wpd_positive):
    """V and work per distance of the block wave against ``N`` (closed forms, simulation).

    All arguments are arrays over ``n``; ``wpd_positive`` is the simulated positive
    actuator work per distance.
    """
    fig, ax = plt.subplots(1, 2, figsize=(MAX_WIDTH, 4.0), dpi=DPI)
    ax[0].plot(n, V, "-", label="generic route (closed form)")
    ax[0].plot(n, V_sim, "o", label="exact simulation")
    ax[1].plot(n, wpd, "-", label="W/X, closed form")
    ax[1].plot(n, wpd_sim, "o", label="W/X, exact simulation")
    ax[1].plot(n, wpd_positive, "s--", ms=4, label="positive actuator work / X (simulation)")
    for a, lab in zip(ax, ("V", "work per distance"), strict=True):
        a.set_xlabel("N (blocks)")
        a.set_ylabel(lab)
        a.set_xticks(list(n))
        _outside(a)
    _style(*ax)
    return nondimensional(fig)


def excursions_figure(t, d, lows, highs):
    """Excursions ``d_k(t)`` over one period (rows of ``d``) with closed-form extremes.

    ``t``: sample times; ``d``: array ``(N - 1, len(t))``; ``lows, highs``: the derived
    ``min d_k`` and ``max d_k`` (dashed lines).
    """
    fig, ax = plt.subplots(figsize=FIGSIZE, dpi=DPI)
    for k, row in enumerate(np.atleast_2d(d)):
        (line,) = ax.plot(t, row, label=f"d_{k} (exact simulation)")
        ax.axhline(lows[k], ls="--", lw=0.8, color=line.get_color())
        ax.axhline(highs[k], ls="--", lw=0.8, color=line.get_color())
    ax.set_xlabel("t")
    ax.set_ylabel("d_k = x_(k+1) - x_k")
    _outside(ax, ncol=2, title="dashed: min d_k and min d_k + E_k (derived)", title_fontsize=8)
    _style(ax)
    return nondimensional(fig)


def save(fig, path_stem, tx=None) -> list[str]:
    """Save as PNG and SVG (deterministic metadata); return the paths.

    With ``tx`` (a :class:`wormsym.verbs.outdir.OutputTransaction`), ``path_stem`` is a
    name in its folder and the files are staged in it (renamed in when it commits);
    without it, the two files are written together by a transaction of their own.
    """
    if tx is None:
        with OutputTransaction() as own:
            save(fig, path_stem, own)
        return [str(p) for p in own.paths]
    out = []
    for ext in ("png", "svg"):
        meta = {"Software": None} if ext == "png" else {"Date": None}
        name = f"{Path(path_stem).name}.{ext}" if tx.folder is not None else f"{path_stem}.{ext}"
        with plt.rc_context({"svg.hashsalt": "wormsym"}):
            fig.savefig(tx.path(name), format=ext, metadata=meta)
        out.append(str(tx.paths[-1]))
    plt.close(fig)
    return out


# -- the figures of the chapter "How good is the paper's gait?" (data: optimize.study) ----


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


#: how the regime codes read (the legend's title)
REGIME_KEY = "regime (block 1, block 2): + forward, - backward, 0 stuck"


def figure_gaits(gaits: list, f_fw: float, f_bw: float, T: float):
    """Force, ``d(t) - d(0)`` and regime timeline of each gait, one column per gait.

    Regimes are block 1 then block 2: ``+`` forward, ``-`` backward, ``0`` stuck (the
    legend's title, :data:`REGIME_KEY`, says so). At most three gaits fit the book's
    column (:data:`MAX_WIDTH`). ``gaits``: ``(title, wormsym.optimize.problem.Gait)`` pairs.
    """
    from wormsym.optimize.study import gait_trace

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
        t, s, modes = gait_trace(g, f_fw, f_bw, T)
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


def figure_gap_map(rows: list):
    """The gap to the proved bound (%) against ``L / E_max`` per friction ratio.

    ``rows``: ``wormsym.optimize.study.MapRow`` (``read_gap_map``); one panel per problem,
    one line per ratio ``f_fw/f_bw`` (``E = L`` solid, ``E <= L`` dashed); points where no
    gait was found are left out.
    """
    fig, axes = plt.subplots(1, 2, figsize=(MAX_WIDTH, 3.8), dpi=DPI)
    ratios = sorted({r.ratio for r in rows})
    colours = plt.get_cmap("viridis")(np.linspace(0, 0.9, len(ratios)))
    for a, pb in zip(axes, ("speed", "energy"), strict=True):
        for ratio, col in zip(ratios, colours, strict=True):
            for exc, ls in (("equal", "-"), ("at-most", "--")):
                rs = [r for r in rows if r.problem == pb and r.ratio == ratio
                      and r.excursion == exc and r.gap == r.gap]  # fmt: skip
                if not rs:
                    continue
                Ls = [r.L for r in rs]
                top = max(r.L for r in rows if r.ratio == ratio) / 0.95
                a.plot([x / top for x in Ls], [100 * r.gap for r in rs], ls, color=col,
                       marker="o", ms=2.5,
                       label=f"{ratio:g}" if exc == "equal" else None)  # fmt: skip
        a.set_title(f"{pb} (solid E = L, dashed E <= L)", fontsize=9)
        a.set_xlabel("L / E_max")
        a.set_ylabel("gap to the proved bound (%)")
        a.set_yscale("symlog", linthresh=1.0)
        a.grid(True, alpha=0.3)
    axes[0].legend(title="f_fw / f_bw", loc="upper center", bbox_to_anchor=(1.1, -0.2),
                   ncol=len(ratios), fontsize=7.5)  # fmt: skip
    return nondimensional(fig)


def figure_gaps(rows: list):
    """Best speed found and proved bound against ``L`` (left), the gap in % (right).

    ``rows``: ``wormsym.optimize.study.GapRow`` (``read_gaps``).
    """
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
