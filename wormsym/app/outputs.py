"""The files of the commands: the motion files, and the folder of ``wormsym export``.

The folder of ``wormsym export`` is written by :func:`write_export`. The motion files:

``--plot``, ``--positions``, ``--animate``, ``--trajectory`` and ``--dt``
(:func:`add_motion_options`), checked before any work (:func:`check_motion_options`,
:func:`check_output`: the suffix picks the format, the parent folder must exist, the
target passes :func:`wormsym.verbs.outdir.check_target`), and written all or nothing
through the one writer (:func:`write_motion_outputs`: one
:class:`~wormsym.verbs.outdir.OutputTransaction` for every file a command asks for). The
trajectory table (:func:`trajectory_columns`) is the simulator's own pieces as rows. The
:class:`~wormsym.display.motion.Motion` drawn and tabulated comes from
:mod:`wormsym.display.motion`; matplotlib is imported only to draw.
"""

from __future__ import annotations

import csv
import importlib.util
import math
import os
import shutil
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from wormsym.display.motion import Motion, optimize_motions
from wormsym.model.params import ParameterError, parse_number, shorten
from wormsym.verbs.outdir import (
    OutputTransaction,
    check_name,
    check_target,
    check_writable,
    write_file,
)

#: the formats of each output option, by suffix
PLOT_FORMATS = ("png", "svg", "pdf")
ANIMATION_FORMATS = ("html", "gif", "mp4")
TRAJECTORY_FORMATS = ("csv", "parquet")
#: ``--dt`` resampling: at most this many rows
MAX_ROWS = 1_000_000


# -- the trajectory table -----------------------------------------------------------------


def trajectory_times(motion: Motion, dt: float | None = None) -> np.ndarray:
    """The rows' times: every event, or ``t_start + j dt`` up to ``t_end`` with ``dt``.

    Parameters
    ----------
    motion : Motion
        The motion.
    dt : float, optional
        The step of the rows (``None``: a row at every event).

    Returns
    -------
    numpy.ndarray
        Increasing times in ``[t_start, t_end]``.

    Raises
    ------
    ParameterError
        More than :data:`MAX_ROWS` rows.
    """
    if dt is None:
        return motion.events
    count = math.floor((motion.t_end - motion.t_start) / dt * (1 + 1e-12)) + 1
    if count > MAX_ROWS:
        raise ParameterError(
            f"--dt {dt:g} gives {count} rows over [{motion.t_start:g}, {motion.t_end:g}]; at "
            f"most {MAX_ROWS} (a larger --dt)"
        )
    return motion.t_start + dt * np.arange(count)


def trajectory_columns(motion: Motion, dt: float | None = None) -> dict[str, np.ndarray]:
    """The trajectory table as columns: ``t``, ``x_i``, ``v_i``, ``f_k``, ``stuck_i``.

    Parameters
    ----------
    motion : Motion
        The motion.
    dt : float, optional
        Rows at ``t_start + j dt`` instead of at every event.

    Returns
    -------
    dict of str to numpy.ndarray
        One array per column, in the file's order.

    Notes
    -----
    What a row means: block ``i`` is 0-based, rear to front; ``x_i``, ``v_i`` are the
    state at ``t`` (continuous); ``f_k`` (actuator ``k``, joining blocks ``k`` and
    ``k + 1``, signed: ``> 0`` pushes them apart) and ``stuck_i`` (1 where block ``i`` is
    held by static friction) are the values that hold just after ``t``, i.e. on the
    simulator's piece that starts at or contains ``t`` -- with event rows, from that row to
    the next. Both are taken from the simulator's pieces (``Motion.forces``,
    ``Motion.stuck``), never recomputed from the schedule at ``t``, so a row at a force
    break carries the force after the break in every period. The last row (``t_end``) has
    nothing after it in the span: it carries the last piece's values (the left limits).
    With event rows, the actuator's work is then exactly
    ``sum_rows f_k(row) (d_k(next) - d_k(row))`` with ``d_k = x_{k+1} - x_k``, the
    ``actuator_work`` the simulator reports. With ``dt`` the same definition holds at each
    ``t_start + j dt``: the piece holding on ``[t, t + epsilon)``, the times compared as
    doubles with the events' doubles (a row on an event's double is at that event).
    """
    t = trajectory_times(motion, dt)
    x, v = motion.sampler(t)
    f = motion.force_at(t)
    stuck = motion.stuck_at(t)
    cols: dict[str, np.ndarray] = {"t": t}
    cols |= {f"x_{i}": x[i] for i in range(motion.n)}
    cols |= {f"v_{i}": v[i] for i in range(motion.n)}
    cols |= {f"f_{k}": f[k] for k in range(motion.n - 1)}
    cols |= {f"stuck_{i}": stuck[i].astype(int) for i in range(motion.n)}
    return cols


def write_trajectory(
    motion: Motion,
    path: str | os.PathLike[str],
    dt: float | None = None,
    tx: OutputTransaction | None = None,
) -> Path:
    """Write the trajectory table (:func:`trajectory_columns`) as CSV or Parquet, by suffix.

    Parameters
    ----------
    motion : Motion
        The motion.
    path : str or path-like
        The file: ``.csv`` or ``.parquet``.
    dt : float, optional
        Rows at ``t_start + j dt`` instead of at every event.
    tx : OutputTransaction, optional
        Stage the file in this transaction (renamed in when it commits); without it, the
        file is written on its own (:func:`~wormsym.verbs.outdir.write_file`).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    cols = trajectory_columns(motion, dt)

    def write_csv(tmp: str) -> None:
        with open(tmp, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(cols)
            ints = {k for k in cols if k.startswith("stuck_")}
            for row in zip(*(c.tolist() for c in cols.values()), strict=True):
                w.writerow(
                    [
                        str(int(v)) if k in ints else repr(float(v))
                        for k, v in zip(cols, row, strict=True)
                    ]
                )

    def write_parquet(tmp: str) -> None:
        import pyarrow as pa
        import pyarrow.parquet as pq

        pq.write_table(pa.table({k: pa.array(c) for k, c in cols.items()}), tmp)

    writer = write_parquet if Path(path).suffix.lower() == ".parquet" else write_csv
    if tx is None:
        return write_file(path, writer, "--trajectory")
    return tx.write(path, writer, "--trajectory")


# -- output files -------------------------------------------------------------------------


def check_output(path: str, option: str, formats: Sequence[str]) -> str:
    """Check an output file before any work; return its format (the suffix, lower case).

    Raises
    ------
    ParameterError
        An unknown suffix, a name too long, a target the writer refuses
        (:func:`~wormsym.verbs.outdir.check_target`), a missing or unwritable parent folder,
        a parquet file without pyarrow, an MP4 without ffmpeg.
    """
    text = os.fspath(path)
    if not text.strip() or "\0" in text:
        raise ParameterError(f"{option} must name a file, got {text!r}")
    p = Path(text)
    fmt = p.suffix.lower().lstrip(".")
    if fmt not in formats:
        raise ParameterError(
            f"{option} {text!r}: the suffix picks the format, one of "
            f"{', '.join('.' + f for f in formats)} (got {p.suffix or 'none'!r})"
        )
    shown = shorten(repr(text))
    check_name(p.name, option, shown)  # before any stat: a long name raises ENAMETOOLONG
    check_target(p, option)  # the writer's rules: no link, folder, special or read-only file
    parent = p.parent
    if not parent.is_dir():
        raise ParameterError(
            f"{option} {text!r}: the folder {str(parent)!r} does not exist (create it first)"
        )
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ParameterError(f"{option} {text!r}: the folder {str(parent)!r} is not writable")
    check_writable(parent, option, shown, p.name)
    if fmt == "parquet" and importlib.util.find_spec("pyarrow") is None:
        raise ParameterError(
            f"{option} {text!r}: Parquet needs pyarrow, which is not installed (pip install "
            "pyarrow, or write .csv)"
        )
    if fmt == "mp4" and shutil.which("ffmpeg") is None:
        raise ParameterError(
            f"{option} {text!r}: MP4 needs ffmpeg, which is not on PATH (write .html or .gif "
            "instead)"
        )
    return fmt


def add_motion_options(parser, plot_help: str = "") -> None:
    """Add ``--plot``, ``--positions``, ``--animate``, ``--trajectory``, ``--dt`` to a verb.

    ``plot_help`` is added to the help of ``--plot`` (what the verb draws besides).
    """
    g = parser.add_argument_group("pictures and tables of the motion")
    g.add_argument(
        "--plot",
        metavar="FILE",
        help="draw the simulated motion (positions, velocities, forces, excursions with their "
        "extremes and E, stick intervals) to FILE: .png, .svg or .pdf" + plot_help,
    )
    g.add_argument(
        "--positions",
        choices=("relative", "absolute"),
        default="relative",
        help="with --plot: positions relative to the centre of mass (default) or absolute",
    )
    g.add_argument(
        "--animate",
        metavar="FILE",
        help="animate the crawler to FILE: .html (self-contained JavaScript, plays offline), "
        ".gif, or .mp4 (needs ffmpeg)",
    )
    g.add_argument(
        "--trajectory",
        metavar="FILE",
        help="write the motion as rows (t, x_i, v_i, f_k, stuck_i) at every event to FILE: "
        ".csv, or .parquet (needs pyarrow); f_k and stuck_i hold from the row to the next "
        "(the values just after t; the last row: just before the end)",
    )
    g.add_argument(
        "--dt",
        metavar="X",
        help="with --trajectory: rows at t0, t0 + dt, ... instead of at the events (f_k and "
        "stuck_i just after each row's t)",
    )


def check_motion_options(ns) -> float | None:
    """Check the output options before any work (one-line errors); return ``dt`` or None."""
    outs = [
        (o, getattr(ns, a))
        for o, a in (("--plot", "plot"), ("--animate", "animate"), ("--trajectory", "trajectory"))
    ]
    given = [(o, p) for o, p in outs if p is not None]
    seen: dict[str, str] = {}
    for opt, path in given:
        key = os.path.realpath(path)
        if key in seen:
            raise ParameterError(f"{seen[key]} and {opt} name the same file {path!r}")
        seen[key] = opt
    formats = {
        "--plot": PLOT_FORMATS,
        "--animate": ANIMATION_FORMATS,
        "--trajectory": TRAJECTORY_FORMATS,
    }
    for opt, path in given:
        check_output(path, opt, formats[opt])
    if ns.positions != "relative" and ns.plot is None:
        raise ParameterError("--positions needs --plot")
    if ns.dt is None:
        return None
    if ns.trajectory is None:
        raise ParameterError("--dt needs --trajectory")
    dt = float(parse_number("--dt", ns.dt))
    if not dt > 0:
        raise ParameterError(f"--dt must be > 0, got {ns.dt}")
    return dt


def write_motion_outputs(
    ns,
    motion: Callable[[], Motion | list[tuple[str, Motion]]],
    dt: float | None,
    optimum: object = None,
) -> list[Path]:
    """Write what ``--plot``, ``--animate`` and ``--trajectory`` ask for; return the paths.

    ``motion`` builds the :class:`~wormsym.display.motion.Motion`, or the figure's columns
    ``[(heading, Motion), ...]`` (only when an output is asked for); the animation and the
    trajectory are of the first; ``optimum``, ``optimize``'s answer, adds the panel of its
    value beside the proved bound (:func:`wormsym.display.drawing.plot_motions`). All or
    nothing: one
    :class:`~wormsym.verbs.outdir.OutputTransaction` for every file. matplotlib is imported
    only for ``--plot`` and ``--animate``.
    """
    if ns.plot is None and ns.animate is None and ns.trajectory is None:
        return []
    built = motion()
    columns = built if isinstance(built, list) else [("", built)]
    m = columns[0][1]
    with OutputTransaction() as tx:
        if ns.trajectory is not None:
            write_trajectory(m, ns.trajectory, dt, tx)
        if ns.plot is not None or ns.animate is not None:
            from wormsym.display import drawing

            if ns.plot is not None:
                fig = drawing.plot_motions(columns, ns.positions, optimum)
                tx.write(ns.plot, lambda tmp: drawing.save_figure(fig, tmp), "--plot")
            if ns.animate is not None:
                tx.write(ns.animate, lambda tmp: drawing.animate_motion(m, tmp), "--animate")
    return tx.paths


def write_optimize_outputs(ns, res, dt: float | None) -> list[Path]:
    """``optimize --plot / --animate / --trajectory``: the returned gait (and the paper's).

    The figure puts the paper's class gait beside the returned one where there is one;
    the animation and the trajectory are the returned gait's.
    """
    return write_motion_outputs(ns, lambda: optimize_motions(res), dt, optimum=res)


# -- the files of ``wormsym export`` ---------------------------------------------------------


def register_status(label: str) -> str:
    """The status of a paper label in the register (``"not registered"`` if absent)."""
    from wormsym.paper.register import by_label

    e = by_label().get(label)
    return e.status if e else "not registered"


def write_export(
    lang: str, out: str | Path, what: str = "out", progress: Callable[[str], None] | None = None
) -> list[Path]:
    """Write the files of ``wormsym export --lang LANG`` into the folder ``out``.

    The texts are :func:`wormsym.export.languages.sources` (the LaTeX and JSON documents
    with each formula's :func:`register_status`); ``out`` is created. All or nothing
    (:class:`~wormsym.verbs.outdir.OutputTransaction`): the files are written next to
    their targets and renamed into place together; a target that is a symbolic link, a
    folder, a special file or a read-only file is a
    :class:`~wormsym.model.params.ParameterError` (``what`` names ``out`` in it) and
    nothing is written. Returns the written paths.

    ``progress``, if given, hears ``"[k/n] what"`` before each step: the derivations
    (:data:`wormsym.verbs.report.STEPS`, cached for the catalogue), the catalogue, the
    printing, the writing.
    """
    from wormsym.export.catalog import catalog
    from wormsym.export.languages import sources
    from wormsym.verbs.report import STEPS, run_derivations

    n = len(STEPS) + 3

    def step(k: int, text: str) -> None:
        if progress:
            progress(f"[{k}/{n}] {text}")

    if progress:  # the steps one by one; without progress ``sources`` runs them (cached)
        run_derivations(progress, n)
        step(n - 2, "the catalogue of formulas")
        catalog()
    step(n - 1, f"printing the formulas as {lang}")
    files = sources(lang, status=register_status)
    step(n, f"writing {len(files)} file{'s' * (len(files) != 1)} into {out}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with OutputTransaction(out, what) as tx:
        for name, text in files.items():
            tx.write_text(name, text)
    return tx.paths
