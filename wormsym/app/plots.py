"""Figures of the reproduction, in one style. Plotting only: data come from the caller.

Each function returns a :class:`matplotlib.figure.Figure` (shown inline in a notebook);
:func:`save` writes it as PNG and SVG with deterministic metadata.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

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
DPI = 110


def _style(*axes) -> None:
    for ax in axes:
        ax.grid(True, alpha=0.3)
        for side in ("top", "right"):
            ax.spines[side].set_visible(False)


def _modes_legend(ax) -> None:
    handles = [
        plt.Line2D([], [], color=MODE_COLORS[c], lw=2, label=f"case {c}") for c in range(1, 7)
    ]
    ax.legend(handles=handles, loc="best", ncol=2, fontsize=8)


def figure2(sample: dict, modes: np.ndarray, title: str):
    """(v, u) and (d, v) projections of a periodic orbit, coloured by mode."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(9.6, 4.2), dpi=DPI)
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
    a.set_title("(a) (v, u) plane")
    b.set_xlabel("d = x2 - x1")
    b.set_ylabel("v")
    b.set_title("(b) (d, v) plane; v = 0 dashed")
    _modes_legend(b)
    a.legend(loc="lower right", fontsize=8)
    _style(a, b)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return fig


def figure3(T1r, Tminr, P_u, attainable, line_Tminr, paper_point, feasible, title: str):
    """P_u over (T1r, Tminr) with the line of minima and the paper's point.

    Attainability of L is outlined, the infeasible region (STEP 4) hatched.
    """
    fig, ax = plt.subplots(figsize=FIGSIZE, dpi=DPI)
    pc = ax.pcolormesh(T1r, Tminr, P_u.T, shading="auto", cmap="viridis")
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
        ax.plot([], [], " ", label="hatched: no feasible gait (STEP 4)")
    if attainable.any():
        ax.contour(T1r, Tminr, attainable.T.astype(float), levels=[0.5], colors="w", linestyles=":")
    ax.set_xlabel("T1r (relative position of T1 in its interval)")
    ax.set_ylabel("Tminr (relative position of Tmin in its interval)")
    ax.set_title(title, fontsize=9)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return fig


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
    ax.legend(loc="lower left", fontsize=8)
    _style(ax)
    fig.tight_layout()
    return fig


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
    ax.legend(loc="upper left", fontsize=8)
    _style(ax)
    fig.tight_layout()
    return fig


def mass_ratio_figure(ratio, X, W, X_sim, W_sim, valid, T: float):
    """V and work per distance of the unequal gait against ``m2/m1``; ``valid`` shaded.

    ``ratio, X, W, X_sim, W_sim`` are arrays of one length (closed forms and simulation);
    ``valid`` is a boolean array (where the derivation's conditions hold); ``T`` the period.
    """
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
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
        a.legend(fontsize=8)
    _style(*ax)
    fig.tight_layout()
    return fig


def wave_figure(n, V, V_sim, wpd, wpd_sim, wpd_positive):
    """V and work per distance of the block wave against ``N`` (closed forms, simulation).

    All arguments are arrays over ``n``; ``wpd_positive`` is the simulated positive
    actuator work per distance.
    """
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
    ax[0].plot(n, V, "-", label="generic route (closed form)")
    ax[0].plot(n, V_sim, "o", label="exact simulation")
    ax[1].plot(n, wpd, "-", label="W/X, closed form")
    ax[1].plot(n, wpd_sim, "o", label="W/X, exact simulation")
    ax[1].plot(n, wpd_positive, "s--", ms=4, label="positive actuator work / X (simulation)")
    for a, lab in zip(ax, ("V", "work per distance"), strict=True):
        a.set_xlabel("N (blocks)")
        a.set_ylabel(lab)
        a.set_xticks(list(n))
        a.legend(fontsize=8)
    _style(*ax)
    fig.tight_layout()
    return fig


def excursions_figure(t, d, lows, highs):
    """Excursions ``d_k(t)`` over one period (rows of ``d``) with closed-form extremes.

    ``t``: sample times; ``d``: array ``(N - 1, len(t))``; ``lows, highs``: the derived
    ``min d_k`` and ``max d_k`` (dashed lines).
    """
    fig, ax = plt.subplots(figsize=FIGSIZE)
    for k, row in enumerate(np.atleast_2d(d)):
        (line,) = ax.plot(t, row, label=f"d_{k} (exact simulation)")
        ax.axhline(lows[k], ls="--", lw=0.8, color=line.get_color())
        ax.axhline(highs[k], ls="--", lw=0.8, color=line.get_color())
    ax.set_xlabel("t")
    ax.set_ylabel("d_k = x_(k+1) - x_k")
    ax.legend(fontsize=8, title="dashed: min d_k and min d_k + E_k (derived)", title_fontsize=8)
    _style(ax)
    fig.tight_layout()
    return fig


def save(fig, path_stem, tx=None) -> list[str]:
    """Save as PNG and SVG (deterministic metadata); return the paths.

    With ``tx`` (a :class:`wormsym.app.outdir.OutputTransaction`), ``path_stem`` is a
    name in its folder and the files are staged in it (renamed in when it commits).
    """
    out = []
    for ext in ("png", "svg"):
        p = f"{path_stem}.{ext}"
        meta = {"Software": None} if ext == "png" else {"Date": None}
        dest = p if tx is None else tx.path(f"{Path(path_stem).name}.{ext}")
        with plt.rc_context({"svg.hashsalt": "wormsym"}):
            fig.savefig(dest, format=ext, metadata=meta)
        out.append(p if tx is None else str(tx.folder / f"{Path(path_stem).name}.{ext}"))
    plt.close(fig)
    return out
