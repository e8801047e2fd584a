"""Pictures of one simulated motion: the figure of ``--plot`` and the animation of ``--animate``.

Plotting only: the data come from a :class:`wormsym.app.motion.Motion`. The figures are
built on :class:`matplotlib.figure.Figure` with the Agg canvas (no pyplot, no display,
no global backend switch), so that they work on a headless machine. This module
imports matplotlib; the command line imports it only when a picture is asked for.

The writers write to the path they are given; the command line gives them a temporary
file beside the output, staged by the one writer
(:func:`wormsym.app.outputs.write_motion_outputs`, :class:`wormsym.app.outdir.OutputTransaction`).

Artists the tests read back carry a ``gid``: ``stick-<i>`` (block ``i``'s stick
intervals, one rectangle per interval), ``E-<k>`` (excursion ``k``'s extremes); in the
side-by-side figure of :func:`plot_motions` (``optimize --plot``: the returned gait and
the paper's class gait) column ``c > 0`` prefixes them with ``c<c>-``.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

if TYPE_CHECKING:
    from wormsym.app.motion import Motion

UNITS = "all quantities in nondimensional units (those of the model: masses, forces, times)"
#: animation: frames per second
FPS = 15
#: animation: frames drawn per period of the motion
FRAMES_PER_PERIOD = 40
#: animation: the frame budget of one animation
MAX_FRAMES = 100
#: animation: dots per inch of its frames
ANIMATION_DPI = 72
#: the JavaScript player's button icons (matplotlib's template loads them from a CDN)
ICONS = {
    "fa-minus": "&minus;",
    "fa-fast-backward": "&#x23EE;",
    "fa-step-backward": "&#x25C0;|",
    "fa-play fa-flip-horizontal": "&#x25C0;",
    "fa-pause": "&#x275A;&#x275A;",
    "fa-play": "&#x25B6;",
    "fa-step-forward": "|&#x25B6;",
    "fa-fast-forward": "&#x23ED;",
    "fa-plus": "+",
}


def _colour(i: int) -> str:
    return f"C{i % 10}"


def _new_figure(size: tuple[float, float], dpi: float) -> Figure:
    fig = Figure(figsize=size, dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def plot_motion(motion: Motion, positions: str = "relative") -> Figure:
    """The motion against time: positions, velocities, forces, excursions, stick intervals.

    Parameters
    ----------
    motion : Motion
        The simulated span.
    positions : {"relative", "absolute"}
        Positions relative to the centre of mass (default) or as simulated.

    Returns
    -------
    matplotlib.figure.Figure
        Five panels sharing the time axis.
    """
    return plot_motions([("", motion)], positions)


def plot_motions(motions: Sequence[tuple[str, Motion]], positions: str = "relative") -> Figure:
    """Motions side by side, one column each, in the panels of :func:`plot_motion`.

    Parameters
    ----------
    motions : sequence of (str, Motion)
        A column heading (``""`` for none) and the motion. The artists of column ``c > 0``
        carry the gids of :func:`plot_motion` prefixed with ``"c<c>-"`` (``c1-stick-0``).
    positions : {"relative", "absolute"}
        Positions relative to the centre of mass (default) or as simulated.

    Returns
    -------
    matplotlib.figure.Figure
        Five rows of panels; the rows share their value axes (the columns compare).
    """
    if positions not in ("relative", "absolute"):
        raise ValueError(f"positions must be 'relative' or 'absolute', got {positions!r}")
    if not motions:
        raise ValueError("no motion to draw")
    cols = len(motions)
    n = max(m.n for _, m in motions)
    fig = _new_figure((8.0 if cols == 1 else 4.8 * cols, 11.0), 100)  # <= 9.6 in for two
    axes = fig.subplots(
        5,
        cols,
        sharex="col",
        sharey="row",
        squeeze=False,
        gridspec_kw={"height_ratios": [3, 3, 2.4, 3, 0.4 + 0.35 * n]},
    )
    for c, (heading, motion) in enumerate(motions):
        _draw_column(list(axes[:, c]), motion, positions, "" if c == 0 else f"c{c}-", c == 0)
        if heading:
            axes[0, c].set_title(heading, fontsize=9)
    fig.suptitle(motions[0][1].title, fontsize=9)  # the other columns: their headings
    fig.text(0.5, 0.005, UNITS, ha="center", va="bottom", fontsize=8, style="italic")
    fig.tight_layout(rect=(0, 0.02, 1, 0.98))
    return fig


def _draw_column(axes: list, motion: Motion, positions: str, gid: str, labels: bool) -> None:
    """The five panels of one motion on ``axes``; ``gid`` prefixes the artists' gids."""
    n = motion.n
    t = motion.curve_times()
    x, v = motion.sampler(t)
    xc = motion.com(x)
    ax_x, ax_v, ax_f, ax_d, ax_s = axes
    for i in range(n):
        lab = f"block {i}"
        y = x[i] - xc if positions == "relative" else x[i]
        ax_x.plot(t, y, color=_colour(i), lw=1.4, label=lab)
        ax_v.plot(t, v[i], color=_colour(i), lw=1.2, label=lab)
    if positions == "absolute":
        ax_x.plot(t, xc, color="k", ls="--", lw=1, label="centre of mass")
    if labels:
        ax_x.set_ylabel(
            "position x_i" if positions == "absolute" else "x_i - x_c\n(x_c: centre of mass)"
        )
        ax_v.set_ylabel("velocity x_i'")
        ax_f.set_ylabel("actuator force f_k\n(> 0 pushes apart)")
        ax_d.set_ylabel("excursion d_k\n(dots: min, max)")
        ax_s.set_ylabel("stuck", rotation=0, ha="right", va="center")
    ax_v.axhline(0, color="k", lw=0.6)
    ev = motion.events
    f = motion.force_at(ev)
    f[:, -1] = f[:, -2]  # the end of the span: the last piece's value (not the next period's)
    for k in range(n - 1):
        ax_f.step(
            ev, f[k], where="post", color=_colour(k), lw=1.3, label=f"f_{k} (blocks {k}, {k + 1})"
        )
    ax_f.axhline(0, color="k", lw=0.6)
    for k, e in enumerate(motion.excursions):
        c = _colour(k)
        ax_d.plot(t, x[k + 1] - x[k], color=c, lw=1.3, label=f"d_{k} = x_{k + 1} - x_{k}")
        a, b = motion.report_start, motion.t_end
        ax_d.hlines([e["d_min"], e["d_max"]], a, b, colors=c, linestyles=":", lw=0.9)
        (mk,) = ax_d.plot(
            [e["t_min"], e["t_max"]], [e["d_min"], e["d_max"]], "o", color=c, ms=5, mec="k"
        )
        mk.set_gid(f"{gid}E-{k}")
        xe = b - (0.02 + 0.05 * k) * (b - motion.t_start)
        ax_d.annotate(
            "",
            (xe, e["d_max"]),
            (xe, e["d_min"]),
            arrowprops={"arrowstyle": "<->", "color": c, "lw": 1},
        )
        ax_d.text(  # one line per excursion, stacked at the lower right
            0.995,
            0.03 + 0.075 * (len(motion.excursions) - 1 - k),
            f"E_{k} = {e['E']:.6g}",
            transform=ax_d.transAxes,
            ha="right",
            va="bottom",
            fontsize=8,
            color=c,
            bbox={"fc": "white", "ec": "none", "alpha": 0.7, "pad": 1},
        )
    if motion.report_start > motion.t_start:
        for ax in (ax_x, ax_v, ax_f, ax_d):
            ax.axvline(motion.report_start, color="0.5", lw=0.8, ls="--")
        ax_d.annotate(
            "reported period",
            (motion.report_start, 0.0),
            xycoords=("data", "axes fraction"),
            xytext=(3, 3),
            textcoords="offset points",
            va="bottom",
            fontsize=8,
            color="0.35",
        )
    for i in range(n):
        ivs = motion.stick[i]
        coll = ax_s.broken_barh(
            [(a, b - a) for a, b in ivs], (i - 0.4, 0.8), facecolors=_colour(i), alpha=0.7
        )
        coll.set_gid(f"{gid}stick-{i}")
    ax_s.set_yticks(range(n), [f"block {i}" for i in range(n)], fontsize=8)
    ax_s.set_ylim(-0.6, n - 0.4)
    ax_s.set_xlabel("time t")
    ax_s.set_xlim(motion.t_start, motion.t_end)
    for ax in (ax_x, ax_v, ax_f, ax_d):
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", fontsize=7, ncol=min(n, 5), framealpha=0.7)
    for ax in axes:
        for side in ("top", "right"):
            ax.spines[side].set_visible(False)


def save_figure(fig: Figure, path: str | os.PathLike[str]) -> Path:
    """Write ``fig`` as PNG, SVG or PDF (by suffix), with fixed metadata."""
    import matplotlib

    fmt = Path(path).suffix.lower().lstrip(".")
    meta = {"png": {"Software": None}, "svg": {"Date": None}, "pdf": {"CreationDate": None}}
    with matplotlib.rc_context({"svg.hashsalt": "wormsym"}):
        fig.savefig(path, format=fmt, metadata=meta[fmt])
    return Path(path)


def _spring(xa: float, xb: float, y: float, amp: float, coils: int = 6) -> tuple:
    s = np.linspace(0.0, 1.0, 2 * coils + 3)
    ys = np.full(s.size, y)
    ys[1:-1:2] += amp
    ys[2:-1:2] -= amp
    ys[1], ys[-2] = y, y
    return xa + (xb - xa) * s, ys


def animation_frames(motion: Motion) -> np.ndarray:
    """The frame times: :data:`FRAMES_PER_PERIOD` per period, at most :data:`MAX_FRAMES`."""
    count = int(min(MAX_FRAMES, FRAMES_PER_PERIOD * motion.periods))
    return np.linspace(motion.t_start, motion.t_end, count)


def offline_html(text: str) -> str:
    """Make matplotlib's JavaScript player self-contained.

    Its one external file (Font Awesome icons from a CDN) goes: the stylesheet link is
    dropped and the icons become Unicode symbols.
    """
    import re

    text = re.sub(r"<link[^>]*font-awesome[^>]*>", "", text)

    def icon(m: re.Match) -> str:
        return ICONS.get(m.group(1).strip(), "?")

    return re.sub(r'<i class="fa ([^"]*)"></i>', icon, text)


class _BlittedFrames:
    """The figure as matplotlib's animation writers see it, each frame drawn by blitting.

    The writers grab a frame with ``fig.savefig(sink, format=..., dpi=...)``, a full draw
    (ticks, labels, colour bar: about 0.1 s a frame). Here the static part is drawn once
    (:meth:`background`) and each frame restores it and draws only the moving artists;
    ``savefig`` then writes that buffer as the writer asks (``rgba`` raw, or ``png``).
    Everything else is the figure's own.
    """

    def __init__(self, fig: Figure, moving: Sequence) -> None:
        self._fig, self._moving = fig, list(moving)
        self._canvas = fig.canvas
        for a in self._moving:
            a.set_animated(True)  # left out of the full draw below
        self._canvas.draw()
        self._background = self._canvas.copy_from_bbox(fig.bbox)

    def __getattr__(self, name: str):
        return getattr(self._fig, name)

    def render(self) -> None:
        """Draw the current frame: the stored background, then the moving artists."""
        self._canvas.restore_region(self._background)
        for a in self._moving:
            self._fig.draw_artist(a)

    def savefig(self, sink, format: str | None = None, dpi: float | None = None, **kw) -> None:
        """Write the rendered frame to ``sink``: ``rgba`` bytes, or a PNG, JPEG or TIFF image.

        Raises
        ------
        ValueError
            Another format (e.g. ``svg`` from ``rcParams["animation.frame_format"]``): a
            whole draw would leave the moving artists out.
        """
        rgba = np.asarray(self._canvas.buffer_rgba())
        if format == "rgba":
            sink.write(rgba.tobytes())
            return
        if format not in ("png", "jpeg", "tiff"):
            raise ValueError(f"animation frames are rgba, png, jpeg or tiff, not {format!r}")
        from PIL import Image

        im = Image.fromarray(rgba)
        (im.convert("RGB") if format == "jpeg" else im).save(sink, format=format)


def animate_motion(motion: Motion, path: str | os.PathLike[str]) -> Path:
    """Write an animation of the crawler: HTML (JavaScript, offline), GIF or MP4 by suffix.

    Blocks are boxes on a line (grey and marked "stuck" while static friction holds
    them), each actuator a spring coloured by its force, with a time bar below. The
    axes are drawn once and each frame only the moving artists (``_BlittedFrames``).
    """
    from matplotlib import animation, cm, colormaps, colors
    from matplotlib.patches import Rectangle

    fmt = Path(path).suffix.lower().lstrip(".")
    n = motion.n
    times = animation_frames(motion)
    X, _ = motion.sampler(times)
    F = motion.force_at(times)
    S = motion.stuck_at(times)
    lo, hi = float(X.min()), float(X.max())
    span = max(hi - lo, 1e-9)
    w = span / (4 * n + 4)
    fmax = float(np.max(np.abs(F))) or 1.0
    norm = colors.Normalize(-fmax, fmax)
    cmap = colormaps["coolwarm"]

    fig = _new_figure((7.2, 3.0), ANIMATION_DPI)
    ax = fig.add_axes((0.05, 0.42, 0.78, 0.46))
    ax_t = fig.add_axes((0.05, 0.19, 0.78, 0.06))
    ax_c = fig.add_axes((0.86, 0.42, 0.025, 0.46))
    fig.colorbar(cm.ScalarMappable(norm, cmap), cax=ax_c, label="actuator force")
    ax.set_xlim(lo - 2 * w, hi + 2 * w)
    ax.set_ylim(-0.9, 1.6)
    ax.set_yticks([])
    ax.axhline(0, color="0.3", lw=1)
    ax.set_xlabel("position x", fontsize=8, labelpad=1)
    ax.tick_params(labelsize=7)
    ax.set_title(motion.title, fontsize=8)
    fig.text(0.5, 0.005, UNITS, ha="center", va="bottom", fontsize=7, style="italic")
    boxes, marks, springs = [], [], []
    for i in range(n):
        r = Rectangle((X[i, 0] - w / 2, 0), w, 1.0, fc=_colour(i), ec="k", lw=1, alpha=0.85)
        ax.add_patch(r)
        boxes.append(r)
        marks.append(
            ax.text(X[i, 0], -0.45, "stuck", ha="center", va="center", fontsize=7, color="k")
        )
    for _ in range(n - 1):
        (ln,) = ax.plot([], [], lw=2)
        springs.append(ln)
    ax_t.set_xlim(motion.t_start, motion.t_end)
    ax_t.set_ylim(0, 1)
    ax_t.set_yticks([])
    ax_t.tick_params(labelsize=7)
    ax_t.set_xlabel("time t", fontsize=8, labelpad=1)
    bar = Rectangle((motion.t_start, 0), 0, 1, fc="0.4")
    ax_t.add_patch(bar)
    label = ax_t.text(1.01, 0.5, "", transform=ax_t.transAxes, ha="left", va="center", fontsize=8)

    def draw(j: int):
        for i in range(n):
            boxes[i].set_x(X[i, j] - w / 2)
            boxes[i].set_facecolor("0.45" if S[i, j] else _colour(i))
            marks[i].set_x(X[i, j])
            marks[i].set_visible(bool(S[i, j]))
        for k in range(n - 1):
            xs, ys = _spring(X[k, j] + w / 2, X[k + 1, j] - w / 2, 0.5, 0.18)
            springs[k].set_data(xs, ys)
            springs[k].set_color(cmap(norm(F[k, j])))
        bar.set_width(times[j] - motion.t_start)
        label.set_text(f"t = {times[j]:.4g}")
        return [*boxes, *marks, *springs, bar, label]

    if fmt == "html":
        writer = animation.HTMLWriter(fps=FPS, embed_frames=True, default_mode="loop")
    elif fmt == "gif":
        writer = animation.PillowWriter(fps=FPS)
    else:
        writer = animation.FFMpegWriter(fps=FPS)
    frames = _BlittedFrames(fig, draw(0))
    with writer.saving(frames, os.fspath(path), dpi=ANIMATION_DPI):
        for j in range(len(times)):
            draw(j)
            frames.render()
            writer.grab_frame()
    if fmt == "html":
        page = Path(path).read_text(encoding="utf-8")
        Path(path).write_text(offline_html(page), encoding="utf-8")
    return Path(path)
