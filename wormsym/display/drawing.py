"""Pictures of one simulated motion: the figure of ``--plot`` and the animation of ``--animate``.

Plotting only: the data come from a :class:`wormsym.display.motion.Motion`. The figures are
built on :class:`matplotlib.figure.Figure` with the Agg canvas (no pyplot, no display,
no global backend switch), so that they work on a headless machine. This module
imports matplotlib; the command line imports it only when a picture is asked for.

The writers write to the path they are given; the command line gives them a temporary
file beside the output, staged by the one writer
(:func:`wormsym.app.outputs.write_motion_outputs`, :class:`wormsym.verbs.outdir.OutputTransaction`).

Artists the tests read back carry a ``gid``: ``stick-<i>`` (block ``i``'s stick
intervals, one rectangle per interval), ``E-<k>`` (excursion ``k``'s extremes); in the
side-by-side figure of :func:`plot_motions` (``optimize --plot``: the returned gait and
the paper's class gait) column ``c > 0`` prefixes them with ``c<c>-``.
"""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.legend import Legend
from matplotlib.text import Text
from matplotlib.transforms import Bbox

if TYPE_CHECKING:
    from wormsym.display.motion import Motion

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


def performance(motion: Motion) -> dict[str, float]:
    """What the motion achieves over its reported period (the paper's indices).

    ``X`` is the distance the centre of mass moves (eqn_X_P), ``V = X / T`` (eqn_V_T),
    ``A = sum_k int f_k d_k' dt`` the actuators' signed work, ``P_u = A / (2 T X)``
    (eqn_P_U with the paper's ``W = A / 2``, the normalisation of
    :func:`wormsym.simulate.result.summary`) and ``A / X``, the actuator work per distance
    (the gait's cost). Each force is constant between two events, so its work there is the
    force times the change of ``d_k``: exact up to the sampler's rounding.

    Parameters
    ----------
    motion : Motion
        The simulated span; its reported period is ``[report_start, t_end]``.

    Returns
    -------
    dict
        ``T, X, V, A, P_u, A_per_X`` (floats; ``P_u`` and ``A_per_X`` are NaN where
        ``X = 0``).
    """
    a, b = motion.report_start, motion.t_end
    ev = motion.events
    t = np.unique(np.concatenate([[a, b], ev[(ev > a) & (ev < b)]]))
    x, _ = motion.sampler(t)
    X = float(np.diff(motion.com(x)[[0, -1]])[0])
    f = motion.force_at(t[:-1])
    A = float(np.sum(f * np.diff(x[1:] - x[:-1], axis=1)))
    T = float(motion.period)
    with np.errstate(divide="ignore", invalid="ignore"):
        P_u = A / (2 * T * X) if X else float("nan")
        per = A / X if X else float("nan")
    return {"T": T, "X": X, "V": X / T, "A": A, "P_u": P_u, "A_per_X": per}


def performance_lines(motion: Motion) -> list[str]:
    """The lines a motion's column states: ``X``, ``V``, ``P_u``, its cost, every ``E_k``."""
    p = performance(motion)
    return [
        f"reported period (T = {p['T']:g}): X = {p['X']:.6g}, V = {p['V']:.6g}",
        f"P_u = {p['P_u']:.6g}, actuator work per distance A/X = {p['A_per_X']:.6g}",
        ", ".join(f"E_{k} = {e['E']:.6g}" for k, e in enumerate(motion.excursions)),
    ]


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
        Five panels sharing the time axis, headed by what the reported period achieves
        (:func:`performance_lines`); the legends beside the panels.
    """
    return plot_motions([("", motion)], positions)


#: the quantity each problem of ``optimize`` measures, as an axis names it
QUANTITY = {"energy": "P_u (energy per distance)", "speed": "V (speed)"}


def plot_motions(
    motions: Sequence[tuple[str, Motion]], positions: str = "relative", optimum=None
) -> Figure:
    """Motions side by side, one column each, in the panels of :func:`plot_motion`.

    Parameters
    ----------
    motions : sequence of (str, Motion)
        A column heading (``""`` for none) and the motion. The artists of column ``c > 0``
        carry the gids of :func:`plot_motion` prefixed with ``"c<c>-"`` (``c1-stick-0``).
    positions : {"relative", "absolute"}
        Positions relative to the centre of mass (default) or as simulated.
    optimum : OptimizeResult or CrawlerOptimum, optional
        ``optimize --plot``'s answer (``value, bound, gap, status, problem``): a panel on
        top draws each column's value beside the proved bound (gid ``bound``) and states
        the status and the gap.

    Returns
    -------
    matplotlib.figure.Figure
        Five rows of panels (six with ``optimum``); the rows share their value axes (the
        columns compare); the legends beside the last column.
    """
    if positions not in ("relative", "absolute"):
        raise ValueError(f"positions must be 'relative' or 'absolute', got {positions!r}")
    if not motions:
        raise ValueError("no motion to draw")
    cols = len(motions)
    n = max(m.n for _, m in motions)
    top = 1 if optimum is not None else 0
    ratios = [1.6] * top + [3, 3, 2.4, 3, 0.4 + 0.35 * n]
    fig = _new_figure((8.0 if cols == 1 else 4.6 * cols + 1.2, 12.0 + 1.8 * top), 100)
    gs = fig.add_gridspec(len(ratios), cols, height_ratios=ratios)
    axes = np.empty((5, cols), dtype=object)
    for c in range(cols):
        for r in range(5):
            axes[r, c] = fig.add_subplot(
                gs[top + r, c],
                sharex=axes[0, c] if r else None,
                sharey=axes[r, 0] if c else None,
            )
            axes[r, c].tick_params(labelbottom=r == 4, labelleft=c == 0)
    for c, (heading, motion) in enumerate(motions):
        last = c == cols - 1
        _draw_column(list(axes[:, c]), motion, positions, "" if c == 0 else f"c{c}-", c == 0, last)
        axes[0, c].set_title("\n".join([heading, *performance_lines(motion)]).strip(), fontsize=8)
    if optimum is not None:
        _draw_optimum(fig.add_subplot(gs[0, :]), optimum, motions)
    fig.suptitle(motions[0][1].title, fontsize=9)  # the other columns: their headings
    fig.supxlabel(UNITS, fontsize=8, style="italic")
    # constrained: each gap as its texts need (a grid's one spacing would take the largest)
    fig.set_layout_engine("constrained", h_pad=0.03, w_pad=0.03, hspace=0.0, wspace=0.0)
    return fig


def _draw_optimum(ax, res, motions: Sequence[tuple[str, Motion]]) -> None:
    """Each column's value (bars, ``value`` first) and the proved bound; status and gap."""
    kind = getattr(res.problem, "problem", res.problem)
    values = [float(res.value)]
    paper = getattr(res, "paper_class", None)
    if paper is not None and len(motions) > 1:
        values.append(float(paper.P_u if kind == "energy" else paper.V))
    names = ["returned gait", "paper's class gait"][: len(values)]
    y = np.arange(len(values))[::-1]
    ax.barh(y, values, height=0.55, color=["C2", "C7"][: len(values)], label="measured value")
    ax.set_yticks(y, names, fontsize=8)
    ax.set_ylim(-0.7, len(values) - 0.3)
    ax.set_xlabel(QUANTITY[kind], fontsize=8)
    ax.tick_params(labelsize=8)
    ax.grid(True, axis="x", alpha=0.3)
    side = "lower" if kind == "energy" else "upper"
    if res.bound is not None:
        (b,) = ax.plot([res.bound] * 2, [-0.7, len(values) - 0.3], "k--", lw=1.4)
        b.set_label(f"proved {side} bound")
        b.set_gid("bound")
        gap = "none" if res.gap is None else f"{100 * float(res.gap):.3g} %"
        said = f"proved {side} bound {float(res.bound):.6g}, gap {gap}"
    else:
        said = "no bound proved" + (
            f" ({res.bound_reason})" if getattr(res, "bound_reason", None) else ""
        )
    lo = min([*values, res.bound if res.bound is not None else values[0]])
    ax.set_xlim(0 if lo >= 0 else 1.1 * lo, None)
    ax.set_title(
        f"status {res.status}: {kind.replace('energy', 'P_u').replace('speed', 'V')} = "
        f"{float(res.value):.6g} measured, {said}",
        fontsize=9,
    )
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), borderaxespad=0, fontsize=7)
    for s in ("top", "right"):
        ax.spines[s].set_visible(False)


def _draw_column(
    axes: list, motion: Motion, positions: str, gid: str, labels: bool, legends: bool = True
) -> None:
    """The five panels of one motion on ``axes``; ``gid`` prefixes the artists' gids.

    ``labels``: the value axes' labels (the first column); ``legends``: the legends, beside
    the panels (the last column).
    """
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
    if motion.report_start > motion.t_start:
        for ax in (ax_x, ax_v, ax_f, ax_d):
            ax.axvline(motion.report_start, color="0.5", lw=0.8, ls="--")
        ax_x.lines[-1].set_label("start of the reported period")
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
        if legends:
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), borderaxespad=0, fontsize=7)
    if legends and motion.excursions:
        ax_d.get_legend().set_title("arrows: E_k = max - min", prop={"size": 7})
    for ax in axes:
        for side in ("top", "right"):
            ax.spines[side].set_visible(False)


# -- the text of a figure: inside it, apart, and legends off the data -----------------------


def _segments_hit(points: np.ndarray, box: Bbox) -> bool:
    """Whether the polyline ``points`` (display coordinates, NaN breaks it) enters ``box``.

    Liang-Barsky clipping of every segment against the rectangle, vectorised.
    """
    p0, p1 = points[:-1], points[1:]
    ok = np.isfinite(p0).all(axis=1) & np.isfinite(p1).all(axis=1)
    p0, p1 = p0[ok], p1[ok]
    if not len(p0):
        return False
    d = p1 - p0
    t0, t1 = np.zeros(len(p0)), np.ones(len(p0))
    hit = np.ones(len(p0), dtype=bool)
    for p, q in (
        (-d[:, 0], p0[:, 0] - box.x0),
        (d[:, 0], box.x1 - p0[:, 0]),
        (-d[:, 1], p0[:, 1] - box.y0),
        (d[:, 1], box.y1 - p0[:, 1]),
    ):
        flat = p == 0
        hit &= ~(flat & (q < 0))
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(flat, 0.0, q / np.where(flat, 1.0, p))
        t0 = np.where(~flat & (p < 0), np.maximum(t0, r), t0)
        t1 = np.where(~flat & (p > 0), np.minimum(t1, r), t1)
    return bool((hit & (t0 <= t1)).any())


def _points_in(points: np.ndarray, box: Bbox) -> bool:
    x, y = points[:, 0], points[:, 1]
    return bool(((x > box.x0) & (x < box.x1) & (y > box.y0) & (y < box.y1)).any())


def _drawn_tick_labels(axis) -> list:
    """The tick labels of ``axis`` that a draw shows (ticks inside the view interval)."""
    lo, hi = sorted(axis.get_view_interval())
    eps = 1e-9 * max(abs(lo), abs(hi), hi - lo, 1e-300)
    out = []
    for ticks in (
        axis.get_major_ticks(len(axis.get_majorticklocs())),
        axis.get_minor_ticks(len(axis.get_minorticklocs())),
    ):
        for tick in ticks:
            if not (tick.get_visible() and lo - eps <= tick.get_loc() <= hi + eps):
                continue
            out += [lab for lab in (tick.label1, tick.label2) if lab.get_visible()]
    return out


def _texts(fig: Figure) -> list:
    """``(name, artist)`` of every drawn text of ``fig``; a legend counts as one box."""
    items = [(f"figure text {t.get_text()!r}", t) for t in fig.texts]
    items += [(f"figure legend {i}", leg) for i, leg in enumerate(fig.legends)]
    for n, ax in enumerate(fig.axes):
        if not ax.get_visible():
            continue
        where = f"axes {n}"
        items.append((f"{where} title {ax.title.get_text()!r}", ax.title))
        for axis, nm in ((ax.xaxis, "x"), (ax.yaxis, "y")):
            items.append((f"{where} {nm} label {axis.label.get_text()!r}", axis.label))
            items.append((f"{where} {nm} offset text", axis.get_offset_text()))
            items += [
                (f"{where} {nm} tick label {t.get_text()!r}", t) for t in _drawn_tick_labels(axis)
            ]
        items += [(f"{where} text {t.get_text()!r}", t) for t in ax.texts]
        leg = ax.get_legend()
        if leg is not None:
            items.append((f"{where} legend", leg))
    return [
        (name, a)
        for name, a in items
        if a.get_visible() and (isinstance(a, Legend) or a.get_text().strip())
    ]


def _extent(artist, renderer) -> Bbox:
    """The window extent of a text (without an annotation's arrow) or of a legend."""
    if isinstance(artist, Legend):
        return artist.get_window_extent(renderer)
    return Text.get_window_extent(artist, renderer)


def text_overlaps(fig: Figure, tol: float = 0.5) -> list[str]:
    """Every place where the text of ``fig`` fails to hold: one line each, empty if none.

    Drawn on its canvas, from the renderer's bounding boxes (display pixels): every text
    (titles, axis and tick labels, texts and annotations, figure texts) and every legend
    (one box) must lie inside the figure; no two of them may overlap; no legend may cover a
    data line of any axes (the line's drawn path: its segments, or its markers where it has
    no line style, clipped to its axes); no text or legend may lie on an annotation's arrow
    other than its own.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure, with a canvas (``FigureCanvasAgg``, or pyplot's).
    tol : float
        Pixels by which two boxes may touch (anti-aliasing, rounding).

    Returns
    -------
    list of str
        The violations, each naming the artists.
    """
    if not hasattr(fig.canvas, "get_renderer"):  # a bare Figure(): no canvas of its own
        FigureCanvasAgg(fig)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    items = [(name, a, _extent(a, renderer)) for name, a in _texts(fig)]
    items = [(n, a, b) for n, a, b in items if b.width > 0 and b.height > 0]
    out = []
    page = fig.bbox
    for name, _, b in items:
        if (
            b.x0 < page.x0 - tol
            or b.y0 < page.y0 - tol
            or b.x1 > page.x1 + tol
            or b.y1 > page.y1 + tol
        ):
            out.append(f"{name} is clipped: {_box(b)} outside the figure {_box(page)}")
    for i, (na, _, ba) in enumerate(items):
        for nb, _, bb in items[i + 1 :]:
            w = min(ba.x1, bb.x1) - max(ba.x0, bb.x0)
            h = min(ba.y1, bb.y1) - max(ba.y0, bb.y0)
            if w > tol and h > tol:
                out.append(f"{na} overlaps {nb} ({w:.0f} x {h:.0f} px)")
    lines = [(n, ln) for n, ax in enumerate(fig.axes) if ax.get_visible() for ln in ax.get_lines()]
    arrows = [
        (a, a.arrow_patch)
        for ax in fig.axes
        for a in ax.texts
        if getattr(a, "arrow_patch", None) is not None and a.get_visible()
    ]
    for name, art, b in items:
        box = Bbox.from_extents(b.x0 + tol, b.y0 + tol, b.x1 - tol, b.y1 - tol)
        if isinstance(art, Legend):
            for n, ln in lines:
                if not ln.get_visible() or not len(ln.get_xydata()):
                    continue
                region = box
                if ln.get_clip_on() and ln.get_clip_box() is not None:
                    region = Bbox.intersection(box, ln.get_clip_box())
                    if region is None:
                        continue
                pts = ln.get_transform().transform(ln.get_path().vertices)
                styled = ln.get_linestyle() not in ("None", " ", "")
                if _segments_hit(pts, region) if styled else _points_in(pts, region):
                    out.append(f"{name} covers data line {ln.get_label()!r} of axes {n}")
        for owner, patch in arrows:
            if owner is art:
                continue
            path = patch.get_transform().transform_path(patch.get_path())
            if _segments_hit(path.vertices, box):
                out.append(f"{name} lies on the arrow of {owner.get_text()!r}")
    return out


def _box(b: Bbox) -> str:
    return f"[{b.x0:.0f}, {b.x1:.0f}] x [{b.y0:.0f}, {b.y1:.0f}] px"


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
