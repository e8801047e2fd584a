"""The result of a simulation: pieces of motion and what is computed from them."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from wormsym.model.cases import case_of
from wormsym.model.params import Route


@dataclass(frozen=True)
class Piece:
    """Motion on ``[t0, t1]`` with a fixed friction regime.

    Attributes
    ----------
    t0, t1 : float
        Start and end.
    y0, y1 : tuple
        ``(x1, x2, x1', x2')`` at the start and the end.
    regime : tuple
        Per block ``+1`` (sliding forward), ``-1`` (backward) or ``0`` (stuck).
    sign_f : int
        Sign of the actuator force on the piece (``0`` if it is zero).
    work, work_positive, dissipation : float
        ``int f (x2' - x1') dt``, its positive part, and the friction dissipation.
    state : callable
        ``state(t) -> (x1, x2, x1', x2')`` for ``t`` in ``[t0, t1]`` (an array of t
        gives arrays).
    v_zeros : tuple
        Times in ``[t0, t1]`` where ``v = (x2' - x1')/2`` vanishes (extrema of d).
    edge : tuple
        For a stuck block whose push is exactly at a static threshold (``f_fw``
        forward, ``-f_bw`` backward) the direction of that threshold, else 0: the
        static friction then equals the kinetic one, and the motion is the boundary
        of the sliding case (e.g. case 3 with ``x1' = 0`` under ``F = f_bw``).
    force : float
        The signed actuator force on the piece (constant for a piecewise-constant force:
        a piece never spans a force break; for a general force on the ODE route, its value
        just after ``t0``); ``nan`` where the builder of the piece did not give it.
    """

    t0: float
    t1: float
    y0: tuple[float, float, float, float]
    y1: tuple[float, float, float, float]
    regime: tuple[int, int]
    sign_f: int
    work: float
    work_positive: float
    dissipation: float
    state: Callable[[np.ndarray | float], tuple]
    v_zeros: tuple[float, ...] = ()
    edge: tuple[int, int] = (0, 0)
    force: float = math.nan

    @property
    def case(self) -> int | None:
        """The paper's case number (1-8), or ``None`` while a block sticks.

        A block stuck exactly at a static threshold counts as sliding in that
        direction (see ``edge``).
        """
        signs = [r if r != 0 else e for r, e in zip(self.regime, self.edge, strict=True)]
        return case_of(self.sign_f, *signs)


@dataclass
class SimulationResult:
    """A simulated trajectory of the two-block worm.

    Attributes
    ----------
    pieces : list of Piece
        The motion, event to event.
    route : str
        ``"double"`` (the event-driven simulator in doubles) or ``"ivp"``.

    Notes
    -----
    ``u = (x1' + x2')/2``, ``v = (x2' - x1')/2``, ``d = x2 - x1`` as in the paper's
    nomenclature. ``actuator_work`` is the mechanical work ``int f (x2' - x1') dt``;
    the paper's ``W`` is half of it (``paper_work``).
    """

    pieces: list[Piece]
    route: Route
    info: dict = field(default_factory=dict)

    # -- time axis -----------------------------------------------------------------
    @property
    def t0(self) -> float:
        """Start time."""
        return self.pieces[0].t0

    @property
    def t1(self) -> float:
        """End time."""
        return self.pieces[-1].t1

    @property
    def event_times(self) -> np.ndarray:
        """Piece boundaries (segment ends, velocity zeros, break-aways)."""
        return np.array([p.t0 for p in self.pieces] + [self.t1])

    def sample(self, t: np.ndarray | float) -> dict[str, np.ndarray]:
        """States at times ``t``: ``x1, x2, x1dot, x2dot, u, v, d``."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        tol = 1e-12 * max(1.0, abs(self.t0), abs(self.t1))  # relative: large spans round
        if np.any(t < self.t0 - tol) or np.any(t > self.t1 + tol):
            raise ValueError(f"sample times must lie in [{self.t0}, {self.t1}]")
        out = np.empty((4, t.size))
        starts = np.array([p.t0 for p in self.pieces])
        idx = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(self.pieces) - 1)
        for k in sorted(set(idx.tolist())):  # np.unique imports numpy.ma (~12 ms)
            sel = idx == k
            out[:, sel] = np.asarray(self.pieces[k].state(t[sel]), dtype=float)
        x1, x2, w1, w2 = out
        return {
            "t": t,
            "x1": x1,
            "x2": x2,
            "x1dot": w1,
            "x2dot": w2,
            "u": (w1 + w2) / 2,
            "v": (w2 - w1) / 2,
            "d": x2 - x1,
        }

    @property
    def final_state(self) -> tuple[float, float, float, float]:
        """``(x1, x2, x1', x2')`` at the end."""
        return self.pieces[-1].y1

    # -- modes -----------------------------------------------------------------------
    def modes(self) -> list[dict]:
        """Consecutive pieces of the same regime merged.

        Each item has ``start, end, duration, case`` (1-8, or ``None`` while a block
        sticks off a threshold), ``regime`` (of its first piece, e.g. ``"+0"``: block 1
        forward, block 2 stuck) and ``sign_f``. Pieces of the same case merge.
        """
        out: list[dict] = []
        for p in self.pieces:
            reg = "".join("+-0"[(1, -1, 0).index(r)] for r in p.regime)
            c = p.case
            same = (
                out
                and out[-1]["sign_f"] == p.sign_f
                and (
                    (c is not None and out[-1]["case"] == c)
                    or (c is None and out[-1]["case"] is None and out[-1]["regime"] == reg)
                )
            )
            if same:
                out[-1]["end"] = p.t1
            else:
                out.append(
                    {"start": p.t0, "end": p.t1, "case": p.case, "regime": reg, "sign_f": p.sign_f}
                )
        for m in out:
            m["duration"] = m["end"] - m["start"]
        return [m for m in out if m["duration"] > 0]

    def switch_times(self) -> list[float]:
        """Times where the mode changes."""
        return [m["start"] for m in self.modes()[1:]]

    # -- integrals ---------------------------------------------------------------------
    @property
    def actuator_work(self) -> float:
        """``int f (x2' - x1') dt``: the actuator's mechanical work (signed)."""
        return float(sum(p.work for p in self.pieces))

    @property
    def actuator_work_positive(self) -> float:
        """The positive part of the actuator's power, integrated."""
        return float(sum(p.work_positive for p in self.pieces))

    @property
    def actuator_work_absolute(self) -> float:
        """``int |f (x2' - x1')| dt``: the actuator's work charged both ways.

        Per piece ``2 W_positive - W`` (``|p| = 2 max(p, 0) - p``); on the event-driven
        route each piece's positive part is exact for its linear power (one root).
        """
        return float(sum(2 * p.work_positive - p.work for p in self.pieces))

    @property
    def paper_work(self) -> float:
        """The paper's ``W = int f v dt`` (half the mechanical work)."""
        return self.actuator_work / 2

    @property
    def dissipation(self) -> float:
        """Energy dissipated by friction."""
        return float(sum(p.dissipation for p in self.pieces))

    @property
    def com_distance(self) -> float:
        """Displacement of the centre of mass, ``X = int u dt``."""
        a, b = self.pieces[0].y0, self.final_state
        return ((b[0] - a[0]) + (b[1] - a[1])) / 2

    @property
    def kinetic_energy_change(self) -> float:
        """``KE(end) - KE(start)`` with the masses of the simulation."""
        m1, m2 = self.info.get("m1", 1.0), self.info.get("m2", 1.0)
        a, b = self.pieces[0].y0, self.final_state
        return 0.5 * (m1 * (b[2] ** 2 - a[2] ** 2) + m2 * (b[3] ** 2 - a[3] ** 2))

    # -- excursion -----------------------------------------------------------------------
    def d_extrema(self, t0: float | None = None, t1: float | None = None) -> dict[str, float]:
        """Minimum and maximum of ``d`` on ``[t0, t1]`` and their times.

        The candidates are the piece boundaries and the zeros of ``v`` (exact in the
        exact route, located by events in the ODE route).
        """
        t0 = self.t0 if t0 is None else t0
        t1 = self.t1 if t1 is None else t1
        cand = [t0, t1]
        for p in self.pieces:
            cand += [p.t0, p.t1, *p.v_zeros]
        ts = np.array(sorted(c for c in set(cand) if t0 - 1e-12 <= c <= t1 + 1e-12))
        ts = np.clip(ts, self.t0, self.t1)
        d = self.sample(ts)["d"]
        i, j = int(np.argmin(d)), int(np.argmax(d))
        return {
            "t_dmin": float(ts[i]),
            "d_min": float(d[i]),
            "t_dmax": float(ts[j]),
            "d_max": float(d[j]),
        }

    def excursion(self, t0: float | None = None, t1: float | None = None) -> float:
        """``E = max d - min d`` on ``[t0, t1]`` (the paper's ``E(T)`` over a period)."""
        e = self.d_extrema(t0, t1)
        return e["d_max"] - e["d_min"]


def summary(result: SimulationResult, period: float | None = None) -> dict:
    """The quantities ``wormsym simulate`` reports, over ``[t0, t0 + period]``.

    Keys: ``E, X, V, W`` (the paper's normalisation, ``W = actuator_work / 2``),
    ``actuator_work, actuator_work_positive, actuator_work_absolute`` (the actuator's
    mechanical work per period: signed, its positive part, its absolute value),
    ``dissipation, kinetic_energy_change,
    period_error`` (``max |(d, v, u)(t0+T) - (d, v, u)(t0)|``), ``t_dmin, t_dmax,
    d_min, d_max, modes, switch_times, route``.
    """
    t0 = result.t0
    T = (result.t1 - t0) if period is None else float(period)
    s = result.sample(np.array([t0, t0 + T]))
    err = max(abs(s[k][1] - s[k][0]) for k in ("d", "v", "u"))
    ext = result.d_extrema(t0, t0 + T)
    X = result.com_distance
    return {
        "E": ext["d_max"] - ext["d_min"],
        "X": X,
        "V": X / T,
        "W": result.paper_work,
        "actuator_work": result.actuator_work,
        "actuator_work_positive": result.actuator_work_positive,
        "actuator_work_absolute": result.actuator_work_absolute,
        "dissipation": result.dissipation,
        "kinetic_energy_change": result.kinetic_energy_change,
        "period_error": float(err),
        "t_dmin": ext["t_dmin"],
        "t_dmax": ext["t_dmax"],
        "d_min": ext["d_min"],
        "d_max": ext["d_max"],
        "modes": [
            {"case": m["case"], "regime": m["regime"], "start": m["start"], "end": m["end"]}
            for m in result.modes()
        ],
        "switch_times": result.switch_times(),
        "route": result.route,
    }
