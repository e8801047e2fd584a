"""A simulated motion as plain arrays, for pictures and tables.

:class:`Motion` is what ``wormsym simulate --plot / --animate / --trajectory`` draw and
write: the simulated span of either route of ``simulate`` -- the two-block designs
(:class:`wormsym.design.GaitRun`) and the N-block models
(:class:`wormsym.simulate.crawler.CrawlerRun`, every simulated period) -- as event times,
a state sampler, the actuator forces, each block's stick intervals and each
excursion's extremes over the reported period; ``wormsym optimize --plot / --animate /
--trajectory`` draw the returned gait the same way (:func:`optimize_motions`: three exactly
simulated periods, the paper's class gait beside it). Everything comes from the simulator's
own pieces of motion; nothing is recomputed. No matplotlib here (see
:mod:`wormsym.display.drawing`); the options, checks and writers of the files are in
:mod:`wormsym.app.outputs`.
"""

from __future__ import annotations

import bisect
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from wormsym.optimize.verdict import GaitAnswer
from wormsym.simulate.crawler import CrawlerRun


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
    if run.route in ("ivp", "closed-form", "verified"):  # stretches with a dense output
        times = {float(s.t0) for r in history for s in r.stretches}
        sampler = _stretch_sampler(history)
    else:
        times = {float(t) for r in history for tr in r.tracks for t in tr.t0}
        sampler = _track_sampler([[r.tracks[i] for r in history] for i in range(n)])
    times.add(float(history[-1].t_end))
    events = np.array(sorted(times))
    if run.route in ("ivp", "closed-form", "verified"):  # one stretch: every regime and force fixed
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
        f"L = {float(p.L):g}, f_fw = {float(p.f_fw):g}, f_bw = {float(p.f_bw):g}, "
        f"f_u = {float(p.f_u):g}",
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


def optimize_motions(res: GaitAnswer) -> list[tuple[str, Motion]]:
    """The motions ``optimize --plot`` draws, headed: the returned gait, then the paper's.

    ``res`` is any :class:`~wormsym.optimize.verdict.GaitAnswer` (two blocks: the returned
    gait, and the best gait of the paper's class where there is one; ``--model``: its
    exact re-simulation, every period).
    """
    out = []
    for s in res.shown(OPTIMIZE_PERIODS):
        if isinstance(s.run, CrawlerRun):
            m = from_crawler_run(s.run)
            out.append((s.head, replace(m, title=f"{s.title}: {m.title}")))
        else:
            out.append((s.head, from_simulation(s.run, s.period, s.title)))
    return out
