"""The ODE route: ``scipy.integrate.solve_ivp`` with mode switching at events, N blocks.

The same physics as :mod:`wormsym.simulate.chain` (block ``i`` gets
``F_i = f_{i-1}(t) - f_i(t)``), integrated numerically as one coupled system. Each
block's friction regime (+1, -1, stuck) is fixed while integrating; terminal events
stop the integration where a moving block's velocity reaches zero or, for a general
force, where a stuck block's push leaves its static band ``[-f_bw, f_fw]``, so the
integrator never crosses a discontinuity of ``sign(x')``. Force breakpoints are never
crossed either.

A push exactly at a static threshold is a stick (the boundary of the sliding case),
as in the exact route. Between the breaks of piecewise-constant forces a stuck
block's push is constant, so it needs no event at all; for a general force the
threshold event is offset by ``THRESHOLD_REL`` (relative) when the push starts
exactly on it, since an event function that is identically zero fires at every step.

:func:`simulate_chain_ivp` wraps :func:`integrate_chain` with the inputs of
:func:`wormsym.simulate.chain.simulate_chain` and returns an :class:`IvpChainResult`,
which has the properties of :class:`~wormsym.simulate.chain.ChainResult` (the crawler
report of ``wormsym simulate --model --route ivp``).
"""

from __future__ import annotations

import bisect
import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wormsym.model.force import MAX_SEGMENTS, PiecewiseConstant, Profile, as_profile
from wormsym.model.params import Friction, ParameterError
from wormsym.simulate.chain import STATE_NAMES, Block, _as_blocks, _as_vector
from wormsym.simulate.common import (
    ChainQuantities,
    SimulationError,
    check_span,
    check_tolerance,
    sign,
    to_float,
)
from wormsym.simulate.result import Piece, SimulationResult

#: Events per force segment and block allowed before a run counts as chattering.
EVENTS_PER_SEGMENT = 8
EVENT_BASE = 10_000
SNAP = 1e-9  #: events this close (relative to the segment) to a break coincide
TINY = 1e-12  #: an interval shorter than this (relative to |t|+1) is stepped in closed form
THRESHOLD_REL = 1e-12
FLOAT_LIMIT = 1e150


@dataclass(frozen=True)
class Stretch:
    """One integration stretch of the chain, all regimes fixed.

    Attributes
    ----------
    t0, t1 : float
        Start and end.
    x0, v0, x1, v1 : tuple
        Positions and velocities of all blocks at the start and the end.
    state, edge : tuple
        Per block: ``+1, -1, 0`` (forward, backward, stuck); threshold direction of a
        stuck block pushed exactly at its static threshold (else 0).
    force : tuple
        The actuator forces just after ``t0``.
    work, work_positive : tuple
        Per actuator, ``int f_k (x_{k+1}' - x_k') dt`` and its positive part.
    dissipation : tuple
        Per block, the friction dissipation.
    rel_zeros : tuple of tuple
        Per actuator, times where ``x_{k+1}' = x_k'`` (extrema of ``d_k``).
    dense : callable
        ``dense(t) -> array`` of ``(x_0..x_{N-1}, v_0..v_{N-1})``.
    """

    t0: float
    t1: float
    x0: tuple
    v0: tuple
    x1: tuple
    v1: tuple
    state: tuple
    edge: tuple
    force: tuple
    work: tuple
    work_positive: tuple
    dissipation: tuple
    rel_zeros: tuple
    dense: object


def _rest_state(F: float, ff: float, fb: float) -> int:
    return 1 if F > ff else (-1 if F < -fb else 0)


def integrate_chain(
    masses: Sequence[float],
    f_fw: Sequence[float],
    f_bw: Sequence[float],
    forces: Sequence[Profile],
    x0: Sequence[float],
    v0: Sequence[float],
    t0: float,
    t1: float,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    method: str = "DOP853",
) -> list[Stretch]:
    """Integrate ``N`` blocks under ``N - 1`` actuator forces with ``solve_ivp``.

    Parameters
    ----------
    masses, f_fw, f_bw : sequence of float
        Per block, rear to front.
    forces : sequence of Profile
        The ``N - 1`` signed actuator forces (see :mod:`wormsym.simulate.chain`).
    x0, v0 : sequence of float
        Initial positions and velocities.
    t0, t1 : float
        Time span.
    rtol, atol : float
        ``solve_ivp`` tolerances.
    method : str
        A ``solve_ivp`` method (default ``DOP853``).

    Returns
    -------
    list of Stretch

    Raises
    ------
    SimulationError
        More events than ``EVENT_BASE + EVENTS_PER_SEGMENT * N * segments`` (the
        motion chatters), an integrator failure, or a state leaving the float range.
    ParameterError
        More than :data:`~wormsym.model.force.MAX_SEGMENTS` force segments.
    """
    with warnings.catch_warnings(), np.errstate(over="raise", invalid="raise", divide="raise"):
        warnings.simplefilter("error", RuntimeWarning)
        try:
            return _integrate_chain(masses, f_fw, f_bw, forces, x0, v0, t0, t1, rtol, atol, method)
        except (FloatingPointError, RuntimeWarning, OverflowError) as exc:
            raise SimulationError(
                f"the motion leaves the float range on [{t0:.6g}, {t1:.6g}] ({exc}); "
                "rescale forces, masses or time"
            ) from None


def _integrate_chain(
    masses: Sequence[float],
    f_fw: Sequence[float],
    f_bw: Sequence[float],
    forces: Sequence[Profile],
    x0: Sequence[float],
    v0: Sequence[float],
    t0: float,
    t1: float,
    rtol: float,
    atol: float,
    method: str,
) -> list[Stretch]:
    """:func:`integrate_chain` without its float-range guard."""
    from scipy.integrate import solve_ivp  # here: the exact route's start stays light

    n = len(masses)
    m = np.asarray(masses, dtype=float)
    ff = np.asarray(f_fw, dtype=float)
    fb = np.asarray(f_bw, dtype=float)
    piecewise = all(isinstance(f.func, PiecewiseConstant) for f in forces)
    for k, f in enumerate(forces):
        if f.period:
            count = (t1 - t0) / f.period * max(len(f.breakpoints), 1)
            if not math.isfinite(count) or count > MAX_SEGMENTS:
                raise ParameterError(
                    f"actuator {k}'s force has about {count:.3g} segments on [{t0:.6g}, "
                    f"{t1:.6g}]; at most {MAX_SEGMENTS} are simulated (shorten the span)"
                )
    cuts = sorted({t0, t1, *(b for f in forces for b in f.breaks_in(t0, t1))})
    if len(cuts) > MAX_SEGMENTS:
        raise ParameterError(
            f"{len(cuts) - 1} force segments on [{t0:.6g}, {t1:.6g}]; at most {MAX_SEGMENTS} "
            "are simulated (shorten the span)"
        )
    max_events = EVENT_BASE + EVENTS_PER_SEGMENT * n * (len(cuts) - 1)

    def fvec(t: float) -> np.ndarray:
        return np.array([f(t) for f in forces])

    if piecewise and len(cuts) > 2:
        # a break where no force changes value (e.g. a period boundary of a periodic
        # force) is no discontinuity: integrate across it (one solve_ivp call per stretch
        # instead of one per period: thousands of tiny calls made the route slow)
        mids = [fvec(0.5 * (a + b)) for a, b in zip(cuts, cuts[1:], strict=False)]
        keep = [cuts[0]]
        keep += [c for c, u, w in zip(cuts[1:-1], mids, mids[1:], strict=False) if np.any(u != w)]
        cuts = [*keep, cuts[-1]]

    def applied(fv: np.ndarray) -> np.ndarray:
        F = np.zeros(n)
        F[1:] += fv
        F[:-1] -= fv
        return F

    z = np.concatenate([np.asarray(x0, float), np.asarray(v0, float), np.zeros(3 * n - 2)])
    iw, iwp, idd = 2 * n, 3 * n - 1, 4 * n - 2
    out: list[Stretch] = []
    n_ev = 0
    for a, b in zip(cuts, cuts[1:], strict=False):
        tc = a
        while tc < b:
            n_ev += 1
            if n_ev > max_events:
                raise SimulationError(
                    f"more than {max_events} events on [{t0:.6g}, {t1:.6g}] "
                    f"({len(cuts) - 1} force segments, {n} blocks): the motion chatters"
                )
            fv_c = fvec(tc + 1e-9 * (b - tc))
            F_c = applied(fv_c)
            state = np.array(
                [
                    sign(z[n + i]) if z[n + i] != 0 else _rest_state(F_c[i], ff[i], fb[i])
                    for i in range(n)
                ]
            )
            edge = tuple(
                0 if state[i] != 0 else (1 if F_c[i] == ff[i] else (-1 if F_c[i] == -fb[i] else 0))
                for i in range(n)
            )
            fric = np.where(state > 0, ff, np.where(state < 0, -fb, 0.0))
            moving = state != 0
            fric_mag = np.where(state > 0, ff, np.where(state < 0, fb, 0.0))

            acc_c = np.where(moving, (F_c - fric) / m, 0.0)

            def rhs(
                t,
                y,
                fric=fric,
                moving=moving,
                fric_mag=fric_mag,
                fv_c=fv_c,
                acc_c=acc_c,
                state=state,
            ):
                if piecewise:  # constant between the cuts: no need to look the force up
                    fv, acc = fv_c, acc_c
                else:
                    fv = fvec(t)
                    acc = np.where(moving, (applied(fv) - fric) / m, 0.0)
                p = fv * (y[n + 1 : 2 * n] - y[n : 2 * n - 1])
                return np.concatenate(
                    # |v_i| = state_i v_i while the regime holds: a smooth integrand (|v|
                    # would kink where a block stops, inside the solver's last step)
                    [y[n : 2 * n], acc, p, np.maximum(p, 0.0), fric_mag * state * y[n : 2 * n]]
                )

            events, kinds = [], []
            for i in range(n):
                if state[i] != 0:

                    def ev(t, y, i=i):
                        return y[n + i]

                    ev.terminal, ev.direction = True, -int(state[i])
                    events.append(ev)
                    kinds.append(("stop", i))
                elif not piecewise:
                    # a stuck block under a general force: leaving [-f_bw, f_fw] ends it
                    du = THRESHOLD_REL * (abs(ff[i]) + 1) if F_c[i] == ff[i] else 0.0
                    dd = THRESHOLD_REL * (abs(fb[i]) + 1) if F_c[i] == -fb[i] else 0.0

                    def up(t, y, i=i, du=du):
                        return applied(fvec(t))[i] - ff[i] - du

                    up.terminal, up.direction = True, 1

                    def dn(t, y, i=i, dd=dd):
                        return applied(fvec(t))[i] + fb[i] + dd

                    dn.terminal, dn.direction = True, -1
                    events += [up, dn]
                    kinds += [("break", i), ("break", i)]
            n_term = len(kinds)
            for k in range(n - 1):

                def vz(t, y, k=k):
                    return y[n + k + 1] - y[n + k]

                if piecewise:
                    # x_{k+1}' - x_k' is linear here: a zero ahead only if it is approaching
                    # zero (never registered when it is 0 and stays 0). Ending the stretch
                    # there keeps the sign of the power f_k (x_{k+1}' - x_k') fixed on it.
                    dv, da = z[n + k + 1] - z[n + k], acc_c[k + 1] - acc_c[k]
                    tz = tc - dv / da if dv * da < 0 else np.inf
                    if tc + TINY * (abs(tc) + 1) < tz < b:
                        vz.terminal = True
                        events.insert(n_term, vz)
                        kinds.insert(n_term, ("vz", k))
                        n_term += 1
                else:
                    vz.terminal = False
                    events.append(vz)

            if b - tc <= TINY * (abs(b) + 1):
                # too short for solve_ivp ("required step size is less than spacing"):
                # constant force and regime, closed form
                dt = b - tc
                acc = np.where(moving, (F_c - fric) / m, 0.0)
                zn = z.copy()
                zn[:n] = z[:n] + z[n : 2 * n] * dt + 0.5 * acc * dt * dt
                zn[n : 2 * n] = z[n : 2 * n] + acc * dt
                p = fv_c * (z[n + 1 : 2 * n] - z[n : 2 * n - 1])
                zn[iw:iwp] += p * dt
                zn[iwp:idd] += np.maximum(p, 0.0) * dt
                zn[idd:] += fric_mag * state * z[n : 2 * n] * dt
                z0c = z.copy()

                def dense(t, z0c=z0c, acc=acc, tc=tc):
                    s = np.asarray(t, dtype=float) - tc
                    xs = z0c[:n, None] + z0c[n : 2 * n, None] * s + 0.5 * acc[:, None] * s * s
                    vs = z0c[n : 2 * n, None] + acc[:, None] * s
                    r = np.concatenate([xs, vs])
                    return r[:, 0] if np.ndim(t) == 0 else r

                te, y_end, stop_idx, tev_rel = b, zn, [], [() for _ in range(n - 1)]
            else:
                with warnings.catch_warnings(), np.errstate(over="raise", invalid="raise"):
                    warnings.simplefilter("error", RuntimeWarning)
                    try:
                        sol = solve_ivp(
                            rhs,
                            (tc, b),
                            z,
                            method=method,
                            rtol=rtol,
                            atol=atol,
                            events=events,
                            dense_output=True,
                        )
                    except (FloatingPointError, RuntimeWarning, OverflowError) as exc:
                        raise SimulationError(
                            f"the motion leaves the float range near t = {tc:.6g} ({exc}); "
                            "rescale forces or time"
                        ) from None
                if sol.status == -1:
                    raise SimulationError(f"solve_ivp failed near t = {tc:.6g}: {sol.message}")
                te = b
                stop_idx = []
                term = sol.t_events[: len(kinds)]
                for kk, tev in enumerate(term):
                    for tt in tev:
                        if tt >= tc:
                            if tt < te:
                                te, stop_idx = float(tt), [kk]
                            elif tt == te:
                                stop_idx.append(kk)
                            break
                if stop_idx and b - te <= SNAP * (b - a):
                    te = b  # an event at a force break, up to the event tolerance
                y_end = np.array(sol.sol(te))
                dense = sol.sol
                if piecewise:
                    hit = {kinds[kk][1] for kk in stop_idx if kinds[kk][0] == "vz"}
                    tev_rel = [(float(te),) if k in hit else () for k in range(n - 1)]
                else:
                    tev_rel = [
                        tuple(float(tt) for tt in sol.t_events[len(kinds) + k] if tc <= tt <= te)
                        for k in range(n - 1)
                    ]
            for kk in stop_idx:
                if kinds[kk][0] == "stop":
                    y_end[n + kinds[kk][1]] = 0.0
            for i in range(n):
                if state[i] == 0:
                    y_end[n + i] = 0.0
            if not np.all(np.isfinite(y_end)) or np.max(np.abs(y_end)) > FLOAT_LIMIT:
                raise SimulationError(
                    f"the motion leaves the float range near t = {te:.6g}: rescale forces or time"
                )

            def dense_xv(t, dense=dense):
                return np.asarray(dense(t))[: 2 * n]

            out.append(
                Stretch(
                    t0=float(tc),
                    t1=float(te),
                    x0=tuple(float(c) for c in z[:n]),
                    v0=tuple(float(c) for c in z[n : 2 * n]),
                    x1=tuple(float(c) for c in y_end[:n]),
                    v1=tuple(float(c) for c in y_end[n : 2 * n]),
                    state=tuple(int(s) for s in state),
                    edge=edge,
                    force=tuple(float(c) for c in fv_c),
                    work=tuple(float(c) for c in y_end[iw:iwp] - z[iw:iwp]),
                    # piecewise forces: the power keeps its sign on a stretch (see the vz
                    # events), so its positive part integrates to max(work, 0)
                    work_positive=tuple(
                        float(max(w, 0.0)) if piecewise else float(wp)
                        for w, wp in zip(
                            y_end[iw:iwp] - z[iw:iwp], y_end[iwp:idd] - z[iwp:idd], strict=True
                        )
                    ),
                    dissipation=tuple(float(c) for c in y_end[idd:] - z[idd:]),
                    rel_zeros=tuple(tev_rel),
                    dense=dense_xv,
                )
            )
            z, tc = y_end, te
    return out


@dataclass
class IvpChainResult(ChainQuantities):
    """The ODE route's motion of an N-block chain on ``[t_start, t_end]`` (floats).

    The counterpart of :class:`wormsym.simulate.chain.ChainResult` with the same
    property names and meanings (what :class:`wormsym.simulate.crawler.CrawlerRun` reports),
    computed from the stretches of :func:`integrate_chain` instead of closed-form tracks.

    Attributes
    ----------
    blocks : tuple of wormsym.model.crawler.Block
        Rear to front, with float mass and friction.
    forces : tuple of wormsym.model.force.PiecewiseConstant
        The ``N - 1`` actuator forces.
    stretches : list of wormsym.simulate.ivp.Stretch
        In time order, tiling ``[t_start, t_end]`` (each: all regimes fixed).
    rtol : float
        The ``solve_ivp`` relative tolerance of the run.

    Notes
    -----
    Array layouts: ``initial_state`` / ``final_state`` are ``(x, v)``, two lists of
    ``N`` floats (block 0, the rear, first); ``block_displacement`` and
    ``dissipation`` are lists of ``N`` (per block); ``actuator_work``,
    ``actuator_work_positive``, ``excursion_min`` / ``excursion_max`` /
    ``excursion`` are lists of ``N - 1`` (per actuator ``k``, joining blocks ``k``
    and ``k + 1``; ``d_k = x_{k+1} - x_k``). Work, positive work and dissipation
    are the integrals ``solve_ivp`` carried as extra state components, summed over
    the stretches.
    """

    blocks: tuple[Block, ...]
    forces: tuple[Profile, ...]
    stretches: list[Stretch]
    rtol: float = 1e-10

    @property
    def t_start(self) -> float:
        """Start of the span."""
        return self.stretches[0].t0

    @property
    def t_end(self) -> float:
        """End of the span."""
        return self.stretches[-1].t1

    @property
    def exact(self) -> bool:
        """Always ``False``: the ODE route is in floats."""
        return False

    # -- states ----------------------------------------------------------------------
    def state_at(self, t: float) -> tuple[list[float], list[float]]:
        """``(x, v)`` at ``t`` from the dense output of the stretch containing it."""
        ends = [s.t1 for s in self.stretches]
        j = min(bisect.bisect_left(ends, t), len(ends) - 1)
        s = self.stretches[j]
        if t == s.t1:
            return list(s.x1), list(s.v1)
        r = np.asarray(s.dense(t), dtype=float)
        return [float(c) for c in r[: self.n]], [float(c) for c in r[self.n :]]

    @property
    def initial_state(self) -> tuple[list[float], list[float]]:
        """``(x, v)`` at ``t_start``."""
        s = self.stretches[0]
        return list(s.x0), list(s.v0)

    @property
    def final_state(self) -> tuple[list[float], list[float]]:
        """``(x, v)`` at ``t_end``."""
        s = self.stretches[-1]
        return list(s.x1), list(s.v1)

    # -- integrals -------------------------------------------------------------------
    def _summed(self, attr: str) -> list[float]:
        return [float(c) for c in np.sum([getattr(s, attr) for s in self.stretches], axis=0)]

    @property
    def actuator_work(self) -> list[float]:
        """Per actuator ``int f_k (x_{k+1}' - x_k') dt`` (signed)."""
        return self._summed("work")

    @property
    def actuator_work_positive(self) -> list[float]:
        """Per actuator, the positive part of its power ``f_k (x_{k+1}' - x_k')``, integrated."""
        return self._summed("work_positive")

    @property
    def dissipation(self) -> list[float]:
        """Per block, the energy friction dissipates (``f_fw`` or ``f_bw`` times the path)."""
        return self._summed("dissipation")

    # -- excursions --------------------------------------------------------------------
    def excursion_extrema(self, k: int) -> dict:
        """Minimum and maximum of ``d_k`` on the span and where they occur.

        The candidates are the stretch ends (every event of every block) and the zeros
        of ``d_k' = x_{k+1}' - x_k'`` found by the integrator (``rel_zeros``), evaluated
        with the dense output. Returns ``{"d_min", "t_min", "d_max", "t_max"}`` (floats).
        """
        cache = self.__dict__.setdefault("_extrema", {})
        if k in cache:
            return cache[k]
        s0 = self.stretches[0]
        ts, ds = [s0.t0], [s0.x0[k + 1] - s0.x0[k]]
        for s in self.stretches:
            for tz in s.rel_zeros[k]:
                if s.t0 < tz < s.t1:
                    x = np.asarray(s.dense(tz), dtype=float)
                    ts.append(float(tz))
                    ds.append(float(x[k + 1] - x[k]))
            ts.append(s.t1)
            ds.append(s.x1[k + 1] - s.x1[k])
        i, j = int(np.argmin(ds)), int(np.argmax(ds))
        cache[k] = {"d_min": ds[i], "t_min": ts[i], "d_max": ds[j], "t_max": ts[j]}
        return cache[k]

    # -- modes -------------------------------------------------------------------------
    def modes(self, i: int) -> list[dict]:
        """Block ``i``'s modes: ``[{start, end, state}, ...]``, equal states merged.

        Consecutive stretches with the same regime of block ``i`` are one mode; the
        names are ``wormsym.simulate.chain.STATE_NAMES`` (a block stuck at a
        static threshold is ``"stuck"``). Zero-length stretches are dropped.
        """
        out: list[dict] = []
        for s in self.stretches:
            if s.t1 == s.t0:
                continue
            name = STATE_NAMES[s.state[i]]
            if out and out[-1]["state"] == name:
                out[-1]["end"] = s.t1
            else:
                out.append({"start": s.t0, "end": s.t1, "state": name})
        return out


def simulate_chain_ivp(
    blocks: Sequence[Block | Sequence[float]],
    forces: Sequence[PiecewiseConstant | Profile],
    x0: Sequence[float],
    v0: Sequence[float],
    t_span: tuple[float, float],
    rtol: float = 1e-10,
    atol: float = 1e-12,
    method: str = "DOP853",
) -> IvpChainResult:
    """:func:`wormsym.simulate.chain.simulate_chain`'s chain, by :func:`integrate_chain`.

    Parameters
    ----------
    blocks : sequence of wormsym.model.crawler.Block or (mass, f_fw, f_bw)
        Rear to front, ``N >= 2`` (converted to floats).
    forces : sequence of PiecewiseConstant or Profile
        The ``N - 1`` signed actuator forces (any force the ODE route takes).
    x0, v0 : sequence of float
        Positions and velocities of the ``N`` blocks at ``t_span[0]``.
    t_span : (t0, t1)
        Time span, ``t1 > t0``.
    rtol, atol : float
        ``solve_ivp`` tolerances (positive).
    method : str
        A ``solve_ivp`` method (default ``DOP853``).

    Returns
    -------
    IvpChainResult

    Raises
    ------
    ParameterError
        Bad input (the message names it).
    SimulationError
        The integration cannot finish (see :func:`integrate_chain`).
    """
    blks = _as_blocks(blocks)
    n = len(blks)
    fs = [forces] if isinstance(forces, PiecewiseConstant | Profile) else list(forces)
    if len(fs) != n - 1:
        raise ParameterError(f"{n} blocks need N - 1 = {n - 1} actuator forces, got {len(fs)}")
    profiles = tuple(as_profile(f) for f in fs)
    xs = [to_float(f"x0[{i}]", x) for i, x in enumerate(_as_vector("x0", x0, n))]
    vs = [to_float(f"v0[{i}]", v) for i, v in enumerate(_as_vector("v0", v0, n))]
    try:
        ta, tb = t_span
    except (TypeError, ValueError):
        raise ParameterError(f"t_span must be a pair (t0, t1), got {t_span!r}") from None
    t0, t1 = check_span(ta, tb)
    rtol, atol = check_tolerance("rtol", rtol), check_tolerance("atol", atol)
    fblocks = tuple(
        Block(to_float("mass", b.mass), to_float("f_fw", b.f_fw), to_float("f_bw", b.f_bw))
        for b in blks
    )
    stretches = integrate_chain(
        [b.mass for b in fblocks],
        [b.f_fw for b in fblocks],
        [b.f_bw for b in fblocks],
        profiles,
        xs,
        vs,
        t0,
        t1,
        rtol=rtol,
        atol=atol,
        method=method,
    )
    return IvpChainResult(fblocks, profiles, stretches, rtol)


def simulate_ivp(
    fr: Friction,
    force: Profile,
    y0: tuple[float, float, float, float],
    t0: float,
    t1: float,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    method: str = "DOP853",
) -> SimulationResult:
    """Integrate the two-block equations with ``solve_ivp`` on ``[t0, t1]``.

    The ``N = 2`` case of :func:`integrate_chain` (one actuator, ``-f`` on block 1 and
    ``+f`` on block 2, ``eqn_dyn``), re-expressed as the worm's pieces.

    Parameters
    ----------
    fr : Friction
        Friction coefficients and masses.
    force : Profile
        The signed actuator force with its breakpoints.
    y0 : tuple
        ``(x1, x2, x1', x2')`` at ``t0``.
    t0, t1 : float
        Time span.
    rtol, atol : float
        Tolerances passed to ``solve_ivp``.
    method : str
        A ``solve_ivp`` method (default ``DOP853``).
    """
    masses = (to_float("m1", fr.m1), to_float("m2", fr.m2))
    ffw, fbw = (to_float("f_fw", fr.f_fw),) * 2, (to_float("f_bw", fr.f_bw),) * 2
    stretches = integrate_chain(
        masses, ffw, fbw, [force], y0[:2], y0[2:], t0, t1, rtol=rtol, atol=atol, method=method
    )
    pieces = []
    for s in stretches:

        def state(t, dense=s.dense):
            r = dense(t)
            return (r[0], r[1], r[2], r[3])

        pieces.append(
            Piece(
                t0=s.t0,
                t1=s.t1,
                y0=(s.x0[0], s.x0[1], s.v0[0], s.v0[1]),
                y1=(s.x1[0], s.x1[1], s.v1[0], s.v1[1]),
                regime=(s.state[0], s.state[1]),
                sign_f=sign(s.force[0]),
                work=s.work[0],
                work_positive=s.work_positive[0],
                dissipation=float(sum(s.dissipation)),
                state=state,
                v_zeros=s.rel_zeros[0],
                edge=(s.edge[0], s.edge[1]),
                force=float(s.force[0]),
            )
        )
    return SimulationResult(pieces, "ivp", {"m1": fr.m1, "m2": fr.m2, "rtol": rtol})
