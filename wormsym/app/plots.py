"""Figures of the reproduction, in one style. Plotting only: data come from the caller.

Each function returns a :class:`matplotlib.figure.Figure` (shown inline in a notebook);
:func:`save` writes it as PNG and SVG with deterministic metadata.
"""

from __future__ import annotations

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


def save(fig, path_stem) -> list[str]:
    """Save as PNG and SVG (deterministic metadata); return the paths."""
    out = []
    for ext in ("png", "svg"):
        p = f"{path_stem}.{ext}"
        meta = {"Software": None} if ext == "png" else {"Date": None}
        with plt.rc_context({"svg.hashsalt": "wormsym"}):
            fig.savefig(p, metadata=meta)
        out.append(p)
    plt.close(fig)
    return out
