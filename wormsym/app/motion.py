"""A simulated motion as plain arrays, for pictures and tables; output files, written safely.

:class:`Motion` is what ``wormsym simulate --plot / --animate / --trajectory`` draw and
write: the simulated span of either route of ``simulate`` -- the two-block designs
(:class:`wormsym.design.GaitRun`) and the N-block models
(:class:`wormsym.simulate.crawler.CrawlerRun`, every simulated period) -- as event times,
a state sampler, the actuator forces, each block's stick intervals and each
excursion's extremes over the reported period; ``wormsym optimize --plot / --animate /
--trajectory`` draw the returned gait the same way (:func:`optimize_motions`: three exactly
simulated periods, the paper's class gait beside it). Everything comes from the simulator's
own pieces of motion; nothing is recomputed. No matplotlib here (see
:mod:`wormsym.app.drawing`).

Output files (:func:`check_output`, :func:`write_atomic`): the suffix picks the format,
the parent folder must exist, and an existing path must be a regular file; a symbolic
link is refused (never written through). A file is written to a temporary file in the
same folder and moved into place with ``os.replace``, so a reader never sees half a
file.
"""

from __future__ import annotations

import bisect
import csv
import importlib.util
import math
import os
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from wormsym.app.outdir import TEMP_PREFIX, check_name, check_writable, temp_tail
from wormsym.model.params import ParameterError, shorten

#: the formats of each output option, by suffix
PLOT_FORMATS = ("png", "svg", "pdf")
ANIMATION_FORMATS = ("html", "gif", "mp4")
TRAJECTORY_FORMATS = ("csv", "parquet")
#: ``--dt`` resampling: at most this many rows
MAX_ROWS = 1_000_000


@dataclass(frozen=True)
class Motion:
    """A simulated motion of ``N`` blocks on ``[t_start, t_end]`` (floats).

    Attributes
    ----------
    title : str
        What was simulated (a model name, or the two-block design and its point).
    masses : tuple of float
        Per block, rear to front.
    events : numpy.ndarray
        Every event time, strictly increasing, from ``t_start`` to ``t_end`` (force
        breaks, velocity zeros, break-aways, period ends): the doubles of the
        simulator's own piece boundaries.
    sampler : callable
        ``sampler(t) -> (x, v)``: arrays ``(N, len(t))`` of positions and velocities.
    forces : numpy.ndarray
        ``(N - 1, len(events) - 1)``: actuator ``k``'s signed force on the event interval
        ``[events[j], events[j + 1])``, the force of the simulator's piece there (taken
        from the piece, never recomputed from the schedule at a time).
    stuck : numpy.ndarray
        ``(N, len(events) - 1)`` booleans: block ``i`` stuck (at rest, held by static
        friction; at a static threshold too) on that interval, from the simulator's piece.
    stick : tuple
        Per block, the ``(start, end)`` intervals where it is stuck, merged across events
        and periods (for drawing).
    excursions : tuple of dict
        Per actuator ``k``, over the reported period: ``d_min, t_min, d_max, t_max, E``.
    period : float
        ``T``.
    report_start : float
        Start of the reported period (its end is ``t_end``).
    """

    title: str
    masses: tuple[float, ...]
    events: np.ndarray
    sampler: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
    forces: np.ndarray
    stuck: np.ndarray
    stick: tuple[tuple[tuple[float, float], ...], ...]
    excursions: tuple[dict, ...]
    period: float
    report_start: float

    @property
    def n(self) -> int:
        """Number of blocks ``N``."""
        return len(self.masses)

    @property
    def t_start(self) -> float:
        """Start of the simulated span."""
        return float(self.events[0])

    @property
    def t_end(self) -> float:
        """End of the simulated span."""
        return float(self.events[-1])

    @property
    def periods(self) -> int:
        """Number of simulated periods."""
        return max(1, round((self.t_end - self.t_start) / self.period))

    def interval(self, t: np.ndarray) -> np.ndarray:
        """Per time, the index ``j`` of the event interval holding just after it.

        ``events[j] <= t < events[j + 1]``, the times compared as doubles (a time equal to an
        event's double is at that event, and gets the interval that starts there); at and
        after ``t_end`` the last interval (the span has nothing after its end), before
        ``t_start`` the first.
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))
        j = np.searchsorted(self.events, t, side="right") - 1
        return np.clip(j, 0, len(self.events) - 2)

    def force_at(self, t: np.ndarray) -> np.ndarray:
        """``(N - 1, len(t))``: the signed actuator forces just after ``t`` (at ``t_end``: before).

        Right-continuous: the force of the simulator's piece on ``[t, t + dt)`` (see
        :meth:`interval`), the force that holds from ``t`` to the next event.
        """
        return self.forces[:, self.interval(t)]

    def stuck_at(self, t: np.ndarray) -> np.ndarray:
        """Booleans ``(N, len(t))``: block ``i`` stuck just after ``t`` (at ``t_end``: before).

        The state of the simulator's piece on ``[t, t + dt)`` (see :meth:`interval`).
        """
        return self.stuck[:, self.interval(t)]

    def com(self, x: np.ndarray) -> np.ndarray:
        """The centre of mass of positions ``x`` (``(N, m)``), mass-weighted."""
        m = np.asarray(self.masses, dtype=float)[:, None]
        return (m * x).sum(axis=0) / m.sum()

    def curve_times(self, per_piece: int = 12, at_most: int = 6000) -> np.ndarray:
        """Times to draw smooth curves: every event and points between them.

        Positions are quadratic between events: ``per_piece`` points each suffice.
        """
        grid = np.linspace(self.t_start, self.t_end, max(2, min(at_most, 400 * self.periods)))
        ev = self.events
        if len(ev) * per_piece <= at_most:
            s = np.linspace(0.0, 1.0, per_piece + 1)[:-1]
            fine = (ev[:-1, None] + np.diff(ev)[:, None] * s[None, :]).ravel()
            grid = np.union1d(grid, fine)
        return np.union1d(grid, ev)


# -- building a Motion from the simulators' results ------------------------------------


def _merge(intervals: Sequence[tuple[float, float]]) -> tuple[tuple[float, float], ...]:
    out: list[list[float]] = []
    for a, b in intervals:
        if b <= a:
            continue
        if out and a <= out[-1][1]:
            out[-1][1] = max(out[-1][1], b)
        else:
            out.append([a, b])
    return tuple((a, b) for a, b in out)


def _on_intervals(events: np.ndarray, starts: Sequence[float], values: Sequence) -> np.ndarray:
    """Per event interval ``[events[j], events[j + 1])``, the value of the piece holding there.

    ``starts`` are the pieces' start times (non-decreasing, the doubles of the simulator's
    own times, so each equals an event exactly), ``values`` the pieces' values. Of pieces
    that start at the same double (a zero-length piece and its successor) the last one
    holds on the interval.
    """
    st = np.asarray(starts, dtype=float)
    j = np.searchsorted(st, events[:-1], side="right") - 1
    return np.asarray(values)[np.clip(j, 0, len(st) - 1)]


def _track_sampler(tracks_per_block: list[list]) -> Callable:
    """``(x, v)`` at ``t`` from the exact route's tracks (closed form per piece)."""
    cols = []
    for tracks in tracks_per_block:
        t0 = np.concatenate([np.asarray([float(c) for c in tr.t0]) for tr in tracks])
        x0 = np.concatenate([np.asarray([float(c) for c in tr.x0]) for tr in tracks])
        v0 = np.concatenate([np.asarray([float(c) for c in tr.v0]) for tr in tracks])
        a = np.concatenate([np.asarray([float(c) for c in tr.a]) for tr in tracks])
        cols.append((t0, x0, v0, a))

    def sample(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        xs, vs = np.empty((len(cols), t.size)), np.empty((len(cols), t.size))
        for i, (t0, x0, v0, a) in enumerate(cols):
            j = np.clip(np.searchsorted(t0, t, side="right") - 1, 0, len(t0) - 1)
            s = t - t0[j]
            xs[i] = x0[j] + v0[j] * s + a[j] * s * s / 2
            vs[i] = v0[j] + a[j] * s
        return xs, vs

    return sample


def _stretch_sampler(results: Sequence) -> Callable:
    """``(x, v)`` at ``t`` from the ODE route's dense output."""
    ends = [float(r.t_end) for r in results]

    def sample(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        n = results[0].n
        xs, vs = np.empty((n, t.size)), np.empty((n, t.size))
        for c, tc in enumerate(t):
            r = results[min(bisect.bisect_left(ends, tc), len(results) - 1)]
            x, v = r.state_at(float(min(max(tc, r.t_start), r.t_end)))
            xs[:, c], vs[:, c] = x, v
        return xs, vs

    return sample


def from_crawler_run(run) -> Motion:
    """The motion of every simulated period of a :class:`~wormsym.simulate.crawler.CrawlerRun`."""
    history = list(run.history) or [run.result]
    n = run.result.n
    if run.route == "ivp":
        times = {float(s.t0) for r in history for s in r.stretches}
        sampler = _stretch_sampler(history)
    else:
        times = {float(t) for r in history for tr in r.tracks for t in tr.t0}
        sampler = _track_sampler([[r.tracks[i] for r in history] for i in range(n)])
    times.add(float(history[-1].t_end))
    events = np.array(sorted(times))
    if run.route == "ivp":  # one stretch: every block's regime and every force fixed
        ss = [s for r in history for s in r.stretches]
        starts = [float(s.t0) for s in ss]
        forces = _on_intervals(events, starts, [[float(c) for c in s.force] for s in ss]).T
        stuck = _on_intervals(events, starts, [[c == 0 for c in s.state] for s in ss]).T
    else:  # per block, its own pieces: actuator k's force is fl of block k + 1's pieces
        tracks = [[r.tracks[i] for r in history] for i in range(n)]

        def per_block(i: int, values: Callable) -> np.ndarray:
            starts = [float(t) for tr in tracks[i] for t in tr.t0]
            return _on_intervals(events, starts, [v for tr in tracks[i] for v in values(tr)])

        forces = np.array([per_block(k + 1, lambda tr: map(float, tr.fl)) for k in range(n - 1)])
        stuck = np.array([per_block(i, lambda tr: (s == 0 for s in tr.state)) for i in range(n)])
    stick = []
    for i in range(n):
        ivs = [
            (float(m["start"]), float(m["end"]))
            for r in history
            for m in r.modes(i)
            if m["state"] == "stuck"
        ]
        stick.append(_merge(ivs))
    r = run.result
    ext = []
    for k in range(n - 1):
        e = r.excursion_extrema(k)
        d_min, d_max = float(e["d_min"]), float(e["d_max"])
        ext.append(
            {
                "d_min": d_min,
                "t_min": float(e["t_min"]),
                "d_max": d_max,
                "t_max": float(e["t_max"]),
                "E": float(e["d_max"] - e["d_min"]),
            }
        )
    m = run.model
    return Motion(
        title=f"model {m.name!r} ({n} blocks, {run.route} route, "
        + ("1 period)" if run.periods == 1 else f"{run.periods} periods; the last reported)"),
        masses=tuple(float(b.mass) for b in m.blocks),
        events=events,
        sampler=sampler,
        forces=forces.reshape(n - 1, len(events) - 1).astype(float),
        stuck=stuck.reshape(n, len(events) - 1).astype(bool),
        stick=tuple(stick),
        excursions=tuple(ext),
        period=float(m.period),
        report_start=float(r.t_start),
    )


def from_gait_run(run) -> Motion:
    """The motion of a two-block :class:`~wormsym.design.GaitRun` (one period)."""
    p = run.params
    return from_simulation(
        run.result,
        float(p.T),
        f"two-block worm, {run.kind} design ({run.result.route} route), T = {float(p.T):g}, "
        f"L = {float(p.L):g}, f_fw = {float(p.f_fw):g}, f_bw = {float(p.f_bw):g}",
    )


def from_simulation(res, T: float, title: str) -> Motion:
    """The motion of a two-block :class:`~wormsym.simulate.SimulationResult`.

    The reported period (excursion extremes) is the last one simulated; the force and
    the stuck flags on each event interval are those of the result's pieces
    (:attr:`~wormsym.simulate.result.Piece.force`, ``regime``).
    """
    events = np.unique(np.asarray(res.event_times, dtype=float))
    starts = [float(p.t0) for p in res.pieces]
    forces = _on_intervals(events, starts, [float(p.force) for p in res.pieces])
    stuck = _on_intervals(events, starts, [[r == 0 for r in p.regime] for p in res.pieces])
    stick = []
    for i in (0, 1):
        stick.append(_merge([(float(p.t0), float(p.t1)) for p in res.pieces if p.regime[i] == 0]))
    start = float(res.t1) - T if float(res.t1) - float(res.t0) > T * (1 + 1e-9) else res.t0
    ext = res.d_extrema(start, start + T)

    def sample(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        s = res.sample(np.clip(np.atleast_1d(np.asarray(t, dtype=float)), res.t0, res.t1))
        return np.vstack([s["x1"], s["x2"]]), np.vstack([s["x1dot"], s["x2dot"]])

    return Motion(
        title=title,
        masses=(1.0, 1.0),
        events=events,
        sampler=sample,
        forces=forces.reshape(1, len(events) - 1),
        stuck=stuck.T.reshape(2, len(events) - 1).astype(bool),
        stick=tuple(stick),
        excursions=(
            {
                "d_min": ext["d_min"],
                "t_min": ext["t_dmin"],
                "d_max": ext["d_max"],
                "t_max": ext["t_dmax"],
                "E": ext["d_max"] - ext["d_min"],
            },
        ),
        period=T,
        report_start=float(start),
    )


#: ``optimize --plot``: periods of the returned gait drawn (the verification's count)
OPTIMIZE_PERIODS = 3


def from_optimize_gait(gait, problem, title: str, periods: int = OPTIMIZE_PERIODS) -> Motion:
    """A two-block gait of ``wormsym optimize`` simulated exactly over ``periods`` periods.

    ``gait`` is a ``wormsym.optimize.problem.Gait`` (its ``segments`` and ``state0``),
    ``problem`` the ``Problem`` whose friction it moves under; the reported period is the
    last one.
    """
    from wormsym.simulate import simulate

    force = gait.force()
    res = simulate((problem.f_fw, problem.f_bw), force, (0.0, 0.0, *gait.state0), periods=periods)
    return from_simulation(res, float(problem.T), title)


def optimize_motions(res) -> list[tuple[str, Motion]]:
    """The motions ``optimize --plot`` draws, headed: the returned gait, then the paper's.

    ``res`` is an ``OptimizeResult`` (two blocks: the returned gait, and the best gait of
    the paper's class where there is one) or a ``CrawlerOptimum`` (``--model``: its exact
    re-simulation, every period).
    """
    if hasattr(res, "run"):  # the N-block answer
        m = from_crawler_run(res.run)
        name = res.model.name
        head = f"{res.problem} gait found for {name!r} ({res.status})"
        return [(head, replace(m, title=f"optimize --model {name}: {m.title}"))]
    p = res.problem
    what = "P_u" if p.problem == "energy" else "V"
    point = f"T = {p.T:g}, L = {p.L:g}, f_fw = {p.f_fw:g}, f_bw = {p.f_bw:g}, f_u = {p.f_u:g}"
    out = [
        (
            f"returned gait ({res.status}): {what} = {res.value:.6g}",
            from_optimize_gait(res.gait, p, f"optimize --problem {p.problem}: {point}"),
        )
    ]
    if res.paper_class is not None:
        pc = res.paper_class
        value = pc.P_u if p.problem == "energy" else pc.V
        out.append(
            (
                f"paper's class gait: {what} = {value:.6g}",
                from_optimize_gait(pc, p, "the paper's class (symmetric six-mode gait)"),
            )
        )
    return out


def write_optimize_outputs(ns, res, dt: float | None) -> list[Path]:
    """``optimize --plot / --animate / --trajectory``: the returned gait (and the paper's).

    The figure puts the paper's class gait beside the returned one where there is one;
    the animation and the trajectory are the returned gait's.
    """
    return write_motion_outputs(ns, lambda: optimize_motions(res), dt)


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
    the next. Both are taken from the simulator's pieces (:attr:`Motion.forces`,
    :attr:`Motion.stuck`), never recomputed from the schedule at ``t``, so a row at a force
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
    stage: StagedFiles | None = None,
) -> Path:
    """Write the trajectory table as CSV or Parquet (by suffix), atomically.

    With ``stage`` the file is only staged (moved into place by ``stage.commit()``).
    """
    cols = trajectory_columns(motion, dt)
    fmt = Path(path).suffix.lower().lstrip(".")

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

    writer = write_csv if fmt == "csv" else write_parquet
    if stage is not None:
        return stage.add(path, writer)
    return write_atomic(path, writer)


# -- output files -------------------------------------------------------------------------


def check_output(path: str, option: str, formats: Sequence[str]) -> str:
    """Check an output file before any work; return its format (the suffix, lower case).

    Raises
    ------
    ParameterError
        An unknown suffix, a missing parent folder, an existing folder or a symbolic link
        at the path, a parquet file without pyarrow, an MP4 without ffmpeg.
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
    try:
        link = p.is_symlink()
    except OSError as exc:  # ELOOP on the way, a path too long
        raise ParameterError(f"{option} {shown}: {exc.strerror or exc}") from None
    if link:
        raise ParameterError(f"{option} {text!r} is a symbolic link; not written through it")
    if p.exists() and not p.is_file():
        raise ParameterError(f"{option} {text!r} exists and is not a regular file")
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
    if fmt == "mp4":
        import shutil

        if shutil.which("ffmpeg") is None:
            raise ParameterError(
                f"{option} {text!r}: MP4 needs ffmpeg, which is not on PATH (write .html or "
                ".gif instead)"
            )
    return fmt


class StagedFiles:
    """Outputs written to temporary files beside their targets, moved in together.

    :meth:`add` writes one output to a temporary file in its target's folder (keeping the
    suffix, so writers that pick a format by suffix see the right one; a symbolic link at
    the target is refused, never written through); :meth:`commit` renames every staged file
    into place once all are written; on any error before that, :meth:`abort` removes the
    temporary files and every target is left as it was.
    """

    def __init__(self) -> None:
        self.items: list[tuple[str, Path]] = []
        mask = os.umask(0)
        os.umask(mask)
        self._mode = 0o666 & ~mask  # as an ordinary new file (mkstemp's is 0600)

    def add(self, path: str | os.PathLike[str], write: Callable[[str], object]) -> Path:
        """Stage ``path``: call ``write(tmp)`` on a temporary file beside it."""
        p = Path(path)
        if p.is_symlink():
            raise ParameterError(f"{str(p)!r} is a symbolic link; not written through it")
        fd, tmp = tempfile.mkstemp(prefix=TEMP_PREFIX, suffix="-" + temp_tail(p.name), dir=p.parent)
        os.close(fd)
        self.items.append((tmp, p))
        write(tmp)
        os.chmod(tmp, self._mode)
        return p

    def commit(self) -> list[Path]:
        """Move every staged file into place; return the targets."""
        for tmp, p in self.items:
            os.replace(tmp, p)
        done = [p for _, p in self.items]
        self.items = []
        return done

    def abort(self) -> None:
        """Remove the temporary files that are left."""
        for tmp, _ in self.items:
            try:
                os.unlink(tmp)
            except FileNotFoundError:
                pass
        self.items = []

    def __enter__(self) -> StagedFiles:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.abort()


def write_atomic(path: str | os.PathLike[str], write: Callable[[str], object]) -> Path:
    """Call ``write(tmp)`` on a temporary file beside ``path``, then move it into place.

    One :class:`StagedFiles` output: a symbolic link at ``path`` is refused, never written
    through; on any error the temporary file is removed and ``path`` is left as it was.
    """
    with StagedFiles() as st:
        st.add(path, write)
        return st.commit()[0]


# -- the command line's options (``wormsym simulate``) ---------------------------------------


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
    from wormsym.model.params import parse_number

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
    ns, motion: Callable[[], Motion | list[tuple[str, Motion]]], dt: float | None
) -> list[Path]:
    """Write what ``--plot``, ``--animate`` and ``--trajectory`` ask for; return the paths.

    ``motion`` builds the :class:`Motion`, or the figure's columns ``[(heading, Motion),
    ...]`` (only when an output is asked for); the animation and the trajectory are of the
    first. matplotlib is imported only for ``--plot`` and ``--animate``.
    """
    if ns.plot is None and ns.animate is None and ns.trajectory is None:
        return []
    built = motion()
    columns = built if isinstance(built, list) else [("", built)]
    m = columns[0][1]
    try:
        with StagedFiles() as st:  # all or nothing: every output is written before any moves
            if ns.trajectory is not None:
                write_trajectory(m, ns.trajectory, dt, stage=st)
            if ns.plot is not None or ns.animate is not None:
                from wormsym.app import drawing

                if ns.plot is not None:
                    fig = drawing.plot_motions(columns, ns.positions)
                    st.add(ns.plot, lambda tmp: drawing.save_figure(fig, tmp))
                if ns.animate is not None:
                    st.add(ns.animate, lambda tmp: drawing.animate_motion(m, tmp))
            out = st.commit()
    except OSError as exc:
        raise ParameterError(
            f"cannot write {exc.filename or 'an output file'} ({exc.strerror or exc})"
        ) from None
    return out
