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

Links (springs and dampers, :class:`wormsym.model.crawler.Link`) add the force
``k (x_j - x_i - rest_length) + c (x_j' - x_i')`` on block ``i`` and its opposite on
block ``j``. The push on a stuck block then changes with the other blocks' motion even
under piecewise-constant forces, so its static band is watched by events as for a
general force; the dampers' dissipation ``c (x_j' - x_i')^2`` is integrated with the
state (``Stretch.damping``), and the springs' stored energy is a function of the
positions (``IvpChainResult.spring_energy_change``), so that the balance
``sum W = sum D + sum D_c + dU + dKE`` can be checked.
"""

from __future__ import annotations

import bisect
import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property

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
    damping : tuple
        Per damper (in the order of the model's dampers), ``int c (x_j' - x_i')^2 dt``.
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
    damping: tuple = ()


@dataclass(frozen=True)
class IvpOptions:
    """The ``solve_ivp`` settings of a run of the ODE route.

    Attributes
    ----------
    rtol, atol : float
        ``solve_ivp`` tolerances.
    integrator : str
        A ``solve_ivp`` method (default ``DOP853``).
    """

    rtol: float = 1e-10
    atol: float = 1e-12
    integrator: str = "DOP853"


def integrate_chain(
    blocks: Sequence[Block],
    forces: Sequence[Profile],
    x0: Sequence[float],
    v0: Sequence[float],
    t_span: tuple[float, float],
    options: IvpOptions | None = None,
    links: Sequence = (),
) -> list[Stretch]:
    """Integrate ``N`` blocks under ``N - 1`` actuator forces with ``solve_ivp``.

    Parameters
    ----------
    blocks : sequence of wormsym.model.crawler.Block
        Rear to front (mass and friction read as floats).
    forces : sequence of Profile
        The ``N - 1`` signed actuator forces (see :mod:`wormsym.simulate.chain`).
    x0, v0 : sequence of float
        Initial positions and velocities.
    t_span : (t0, t1)
        Time span.
    options : IvpOptions, optional
        Tolerances and integrator (default ``IvpOptions()``: DOP853, ``1e-10``, ``1e-12``).
    links : sequence of wormsym.model.crawler.Link, optional
        Springs and dampers between blocks (default none).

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
    t0, t1 = t_span
    chain = _Chain(
        np.asarray([b.mass for b in blocks], dtype=float),
        np.asarray([b.f_fw for b in blocks], dtype=float),
        np.asarray([b.f_bw for b in blocks], dtype=float),
        tuple(forces),
        _LinkArrays.of(links),
    )
    with warnings.catch_warnings(), np.errstate(over="raise", invalid="raise", divide="raise"):
        warnings.simplefilter("error", RuntimeWarning)
        try:
            z = np.concatenate(
                [
                    np.asarray(x0, float),
                    np.asarray(v0, float),
                    np.zeros(3 * chain.n - 2 + chain.links.n_dampers),
                ]
            )
            return _integrate(chain, _cuts(chain, t0, t1), z, options or IvpOptions())
        except (FloatingPointError, RuntimeWarning, OverflowError) as exc:
            raise SimulationError(
                f"the motion leaves the float range on [{t0:.6g}, {t1:.6g}] ({exc}); "
                "rescale forces, masses or time"
            ) from None


@dataclass(frozen=True)
class _LinkArrays:
    """The springs (``si, sj, k, rest``) and dampers (``di, dj, c``) as float arrays."""

    si: np.ndarray
    sj: np.ndarray
    k: np.ndarray
    rest: np.ndarray
    di: np.ndarray
    dj: np.ndarray
    c: np.ndarray

    @classmethod
    def of(cls, links: Sequence) -> _LinkArrays:
        """From :class:`wormsym.model.crawler.Link` objects (any order of kinds)."""
        sp = [lk for lk in links if lk.kind == "spring"]
        dp = [lk for lk in links if lk.kind == "damper"]
        ints = lambda xs: np.asarray(xs, dtype=int)  # noqa: E731
        return cls(
            ints([lk.blocks[0] for lk in sp]),
            ints([lk.blocks[1] for lk in sp]),
            np.asarray([float(lk.stiffness) for lk in sp], dtype=float),
            np.asarray([float(lk.rest_length) for lk in sp], dtype=float),
            ints([lk.blocks[0] for lk in dp]),
            ints([lk.blocks[1] for lk in dp]),
            np.asarray([float(lk.damping) for lk in dp], dtype=float),
        )

    @property
    def any(self) -> bool:
        """Whether there is a link at all."""
        return bool(len(self.k) or len(self.c))

    @property
    def n_dampers(self) -> int:
        """The number of dampers."""
        return len(self.c)

    def force(self, x: np.ndarray, v: np.ndarray, n: int) -> np.ndarray:
        """Per block, the links' force at positions ``x`` and velocities ``v``."""
        F = np.zeros(n)
        if len(self.k):
            s = self.k * (x[self.sj] - x[self.si] - self.rest)
            np.add.at(F, self.si, s)
            np.add.at(F, self.sj, -s)
        if len(self.c):
            d = self.c * (v[self.dj] - v[self.di])
            np.add.at(F, self.di, d)
            np.add.at(F, self.dj, -d)
        return F

    def damper_power(self, v: np.ndarray) -> np.ndarray:
        """Per damper, the power it dissipates, ``c (v_j - v_i)^2``."""
        dv = v[self.dj] - v[self.di]
        return self.c * dv * dv

    def spring_energy(self, x: Sequence[float]) -> float:
        """The energy the springs store at positions ``x``."""
        if not len(self.k):
            return 0.0
        xa = np.asarray(x, dtype=float)
        e = xa[self.sj] - xa[self.si] - self.rest
        return float(np.sum(0.5 * self.k * e * e))


_NO_LINKS = _LinkArrays.of(())


@dataclass(frozen=True)
class _Chain:
    """The chain as float arrays (per block, rear to front) and its actuator forces.

    The integrated state ``z`` is ``(x, v, work, work_positive, dissipation, damping)``:
    ``N`` positions, ``N`` velocities, ``N - 1`` works and positive works, ``N``
    dissipations, one damper dissipation per damper.
    """

    m: np.ndarray
    ff: np.ndarray
    fb: np.ndarray
    forces: tuple[Profile, ...]
    links: _LinkArrays = _NO_LINKS

    @property
    def n(self) -> int:
        """The number of blocks."""
        return len(self.m)

    @cached_property
    def piecewise(self) -> bool:
        """Whether every force is piecewise constant (no threshold events needed)."""
        return all(isinstance(f.func, PiecewiseConstant) for f in self.forces)

    @cached_property
    def static(self) -> bool:
        """Whether a stuck block's push stays constant between force breaks.

        Piecewise-constant forces and no links: no threshold events, and the relative
        velocities are linear on a stretch.
        """
        return self.piecewise and not self.links.any

    def push(self, fv: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Per block, every force but friction: actuators ``fv`` and links at state ``y``."""
        F = self.applied(fv)
        if self.links.any:
            n = self.n
            F = F + self.links.force(y[:n], y[n : 2 * n], n)
        return F

    def fvec(self, t: float) -> np.ndarray:
        """The actuator forces at ``t``."""
        return np.array([f(t) for f in self.forces])

    def applied(self, fv: np.ndarray) -> np.ndarray:
        """Per block, ``F_i = f_{i-1} - f_i`` from the actuator forces ``fv``."""
        F = np.zeros(self.n)
        F[1:] += fv
        F[:-1] -= fv
        return F


def _cuts(chain: _Chain, t0: float, t1: float) -> list[float]:
    """The force breaks on ``[t0, t1]`` (ends included), checked against ``MAX_SEGMENTS``.

    For piecewise-constant forces, a break where no force changes value (e.g. a period
    boundary of a periodic force) is no discontinuity and is dropped: one ``solve_ivp``
    call per stretch instead of one per period (thousands of tiny calls made the route
    slow).
    """
    for k, f in enumerate(chain.forces):
        if f.period:
            count = (t1 - t0) / f.period * max(len(f.breakpoints), 1)
            if not math.isfinite(count) or count > MAX_SEGMENTS:
                raise ParameterError(
                    f"actuator {k}'s force has about {count:.3g} segments on [{t0:.6g}, "
                    f"{t1:.6g}]; at most {MAX_SEGMENTS} are simulated (shorten the span)"
                )
    cuts = sorted({t0, t1, *(b for f in chain.forces for b in f.breaks_in(t0, t1))})
    if len(cuts) > MAX_SEGMENTS:
        raise ParameterError(
            f"{len(cuts) - 1} force segments on [{t0:.6g}, {t1:.6g}]; at most {MAX_SEGMENTS} "
            "are simulated (shorten the span)"
        )
    if chain.piecewise and len(cuts) > 2:
        mids = [chain.fvec(0.5 * (a + b)) for a, b in zip(cuts, cuts[1:], strict=False)]
        keep = [cuts[0]]
        keep += [c for c, u, w in zip(cuts[1:-1], mids, mids[1:], strict=False) if np.any(u != w)]
        cuts = [*keep, cuts[-1]]
    return cuts


def _integrate(chain: _Chain, cuts: list[float], z: np.ndarray, opts: IvpOptions) -> list[Stretch]:
    """The stretches from state ``z`` at ``cuts[0]`` to ``cuts[-1]``, segment by segment."""
    n = chain.n
    max_events = EVENT_BASE + EVENTS_PER_SEGMENT * n * (len(cuts) - 1)
    out: list[Stretch] = []
    kick: dict[int, int] = {}
    for a, b in zip(cuts, cuts[1:], strict=False):
        tc = a
        while tc < b:
            if len(out) >= max_events:
                raise SimulationError(
                    f"more than {max_events} events on [{cuts[0]:.6g}, {cuts[-1]:.6g}] "
                    f"({len(cuts) - 1} force segments, {n} blocks): the motion chatters"
                )
            reg = _regime(chain, z, tc + 1e-9 * (b - tc), kick)
            if b - tc <= TINY * (abs(b) + 1):
                step = _closed_form_step(chain, reg, z, tc, b)
            else:
                step = _solve_step(chain, reg, z, tc, (a, b), opts)
            out.append(_stretch(chain, reg, z, tc, step))
            z, tc = step.y_end, step.te
            # a stuck block whose push left its band at the stretch's end slides from
            # there on, in that direction: with links the push is a function of the
            # state, and at the event it lies on the threshold up to round-off (a
            # stick decided from it again would end the next stretch at once)
            kick = {
                step.kinds[kk][1]: 1 if step.kinds[kk][0] == "up" else -1
                for kk in step.stop
                if step.kinds[kk][0] in ("up", "down") and chain.links.any
            }
    return out


@dataclass(frozen=True)
class _Regime:
    """The regimes of the blocks at the start of a stretch, with what follows from them.

    Attributes
    ----------
    state, edge : numpy.ndarray, tuple
        As :attr:`Stretch.state` and :attr:`Stretch.edge`.
    fv, F : numpy.ndarray
        The actuator forces just after the start and the push on each block.
    fric, fric_mag, acc : numpy.ndarray
        Per block, the signed friction force, its magnitude (0 if stuck) and the
        acceleration under ``fv``.
    """

    state: np.ndarray
    edge: tuple[int, ...]
    fv: np.ndarray
    F: np.ndarray
    fric: np.ndarray
    fric_mag: np.ndarray
    acc: np.ndarray

    @property
    def moving(self) -> np.ndarray:
        """Per block, whether it slides."""
        return self.state != 0


def _rest_state(F: float, ff: float, fb: float) -> int:
    return 1 if F > ff else (-1 if F < -fb else 0)


def _regime(chain: _Chain, z: np.ndarray, t: float, kick: dict[int, int] | None = None) -> _Regime:
    """The regimes from state ``z`` under the forces at ``t`` (just after the start).

    ``kick``: blocks at rest whose push just left the static band (a threshold event),
    with the direction they slide in.
    """
    n, ff, fb = chain.n, chain.ff, chain.fb
    fv = chain.fvec(t)
    F = chain.push(fv, z)
    kick = kick or {}
    state = np.array(
        [
            sign(z[n + i]) if z[n + i] != 0 else kick.get(i) or _rest_state(F[i], ff[i], fb[i])
            for i in range(n)
        ]
    )
    edge = tuple(
        0 if state[i] != 0 else (1 if F[i] == ff[i] else (-1 if F[i] == -fb[i] else 0))
        for i in range(n)
    )
    fric = np.where(state > 0, ff, np.where(state < 0, -fb, 0.0))
    fric_mag = np.where(state > 0, ff, np.where(state < 0, fb, 0.0))
    acc = np.where(state != 0, (F - fric) / chain.m, 0.0)
    return _Regime(state, edge, fv, F, fric, fric_mag, acc)


@dataclass(frozen=True)
class _Step:
    """How a stretch ends: its end time and state, the events there, its dense output.

    ``stop`` are the indices of the terminal events at ``te`` (see :func:`_events`),
    ``rel_zeros`` as :attr:`Stretch.rel_zeros`, ``dense(t)`` the full state.
    """

    te: float
    y_end: np.ndarray
    stop: list[int]
    kinds: list[tuple[str, int]]
    rel_zeros: list[tuple[float, ...]]
    dense: Callable


def _closed_form_step(chain: _Chain, reg: _Regime, z: np.ndarray, tc: float, b: float) -> _Step:
    """A stretch too short for ``solve_ivp``: constant force and regime, in closed form.

    ``solve_ivp`` fails there ("required step size is less than spacing").
    """
    n, acc, dt = chain.n, reg.acc, b - tc
    zn = z.copy()
    zn[:n] = z[:n] + z[n : 2 * n] * dt + 0.5 * acc * dt * dt
    zn[n : 2 * n] = z[n : 2 * n] + acc * dt
    p = reg.fv * (z[n + 1 : 2 * n] - z[n : 2 * n - 1])
    zn[2 * n : 3 * n - 1] += p * dt
    zn[3 * n - 1 : 4 * n - 2] += np.maximum(p, 0.0) * dt
    zn[4 * n - 2 : 5 * n - 2] += reg.fric_mag * reg.state * z[n : 2 * n] * dt
    zn[5 * n - 2 :] += chain.links.damper_power(z[n : 2 * n]) * dt
    z0c = z.copy()

    def dense(t):
        s = np.asarray(t, dtype=float) - tc
        xs = z0c[:n, None] + z0c[n : 2 * n, None] * s + 0.5 * acc[:, None] * s * s
        vs = z0c[n : 2 * n, None] + acc[:, None] * s
        r = np.concatenate([xs, vs])
        return r[:, 0] if np.ndim(t) == 0 else r

    return _Step(b, zn, [], [], [() for _ in range(n - 1)], dense)


def _rhs(chain: _Chain, reg: _Regime) -> Callable:
    """The right-hand side of ``z' = rhs(t, z)`` while the regimes ``reg`` hold."""
    n, m, piecewise, static = chain.n, chain.m, chain.piecewise, chain.static
    fric, moving, fric_mag, state = reg.fric, reg.moving, reg.fric_mag, reg.state
    fv_c, acc_c = reg.fv, reg.acc
    links = chain.links

    def rhs(t, y):
        fv = fv_c if piecewise else chain.fvec(t)
        if static:  # constant between the cuts: no need to look the force up
            acc = acc_c
        else:
            acc = np.where(moving, (chain.push(fv, y) - fric) / m, 0.0)
        p = fv * (y[n + 1 : 2 * n] - y[n : 2 * n - 1])
        return np.concatenate(
            # |v_i| = state_i v_i while the regime holds: a smooth integrand (|v|
            # would kink where a block stops, inside the solver's last step)
            [
                y[n : 2 * n],
                acc,
                p,
                np.maximum(p, 0.0),
                fric_mag * state * y[n : 2 * n],
                links.damper_power(y[n : 2 * n]),
            ]
        )

    return rhs


def _events(
    chain: _Chain, reg: _Regime, z: np.ndarray, tc: float, b: float
) -> tuple[list[Callable], list[tuple[str, int]]]:
    """The ``solve_ivp`` events of a stretch from ``tc`` and their kinds.

    The terminal ones come first, one kind each: ``("stop", i)`` (a sliding block's
    velocity reaches 0), ``("up", i)`` and ``("down", i)`` (a stuck block's push leaves its
    static band above or below; general forces and links only), ``("vz", k)``
    (``x_{k+1}' = x_k'`` ahead, piecewise forces).
    For general forces the zeros of ``x_{k+1}' - x_k'`` follow, non-terminal.
    """
    n, ff, fb, piecewise = chain.n, chain.ff, chain.fb, chain.static
    events: list[Callable] = []
    kinds: list[tuple[str, int]] = []
    for i in range(n):
        if reg.state[i] != 0:
            # a block that starts from rest starts its event function off zero on the
            # side it slides to (1e-300 vanishes against any velocity it gains): an
            # event function that is 0 at the start may fire there at once
            nudge = 1e-300 * float(reg.state[i]) if z[n + i] == 0 else 0.0

            def ev(t, y, i=i, nudge=nudge):
                return y[n + i] + nudge

            ev.terminal, ev.direction = True, -int(reg.state[i])
            events.append(ev)
            kinds.append(("stop", i))
        elif not piecewise:
            # a stuck block under a general force: leaving [-f_bw, f_fw] ends it
            du = THRESHOLD_REL * (abs(ff[i]) + 1) if reg.F[i] == ff[i] else 0.0
            dd = THRESHOLD_REL * (abs(fb[i]) + 1) if reg.F[i] == -fb[i] else 0.0

            def up(t, y, i=i, du=du):
                return chain.push(chain.fvec(t), y)[i] - ff[i] - du

            up.terminal, up.direction = True, 1

            def dn(t, y, i=i, dd=dd):
                return chain.push(chain.fvec(t), y)[i] + fb[i] + dd

            dn.terminal, dn.direction = True, -1
            events += [up, dn]
            kinds += [("up", i), ("down", i)]
    for k in range(n - 1):

        def vz(t, y, k=k):
            return y[n + k + 1] - y[n + k]

        if piecewise:
            # x_{k+1}' - x_k' is linear here: a zero ahead only if it is approaching
            # zero (never registered when it is 0 and stays 0). Ending the stretch
            # there keeps the sign of the power f_k (x_{k+1}' - x_k') fixed on it.
            dv, da = z[n + k + 1] - z[n + k], reg.acc[k + 1] - reg.acc[k]
            tz = tc - dv / da if dv * da < 0 else np.inf
            if tc + TINY * (abs(tc) + 1) < tz < b:
                vz.terminal = True
                events.insert(len(kinds), vz)
                kinds.append(("vz", k))
        else:
            vz.terminal = False
            events.append(vz)
    return events, kinds


def _solve_step(
    chain: _Chain,
    reg: _Regime,
    z: np.ndarray,
    tc: float,
    segment: tuple[float, float],
    opts: IvpOptions,
) -> _Step:
    """Integrate from ``tc`` to the first terminal event or the segment's end."""
    from scipy.integrate import solve_ivp  # here: the exact route's start stays light

    n, (a, b) = chain.n, segment
    events, kinds = _events(chain, reg, z, tc, b)
    with warnings.catch_warnings(), np.errstate(over="raise", invalid="raise"):
        warnings.simplefilter("error", RuntimeWarning)
        try:
            sol = solve_ivp(
                _rhs(chain, reg),
                (tc, b),
                z,
                method=opts.integrator,
                rtol=opts.rtol,
                atol=opts.atol,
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
    te, stop = b, []
    for kk, tev in enumerate(sol.t_events[: len(kinds)]):
        for tt in tev:
            if tt >= tc:
                if tt < te:
                    te, stop = float(tt), [kk]
                elif tt == te:
                    stop.append(kk)
                break
    if stop and b - te <= SNAP * (b - a):
        te = b  # an event at a force break, up to the event tolerance
    if chain.static:
        hit = {kinds[kk][1] for kk in stop if kinds[kk][0] == "vz"}
        rel_zeros = [(float(te),) if k in hit else () for k in range(n - 1)]
    else:
        rel_zeros = [
            tuple(float(tt) for tt in sol.t_events[len(kinds) + k] if tc <= tt <= te)
            for k in range(n - 1)
        ]
    return _Step(te, np.array(sol.sol(te)), stop, kinds, rel_zeros, sol.sol)


def _stretch(chain: _Chain, reg: _Regime, z: np.ndarray, tc: float, step: _Step) -> Stretch:
    """The stretch from state ``z`` at ``tc`` to ``step``: stopped blocks at rest, checked.

    Sets ``step.y_end``'s velocity to 0 for every block stopped by an event or stuck.
    """
    n, y_end = chain.n, step.y_end
    for kk in step.stop:
        if step.kinds[kk][0] == "stop":
            y_end[n + step.kinds[kk][1]] = 0.0
    for i in range(n):
        if reg.state[i] == 0:
            y_end[n + i] = 0.0
    if not np.all(np.isfinite(y_end)) or np.max(np.abs(y_end)) > FLOAT_LIMIT:
        raise SimulationError(
            f"the motion leaves the float range near t = {step.te:.6g}: rescale forces or time"
        )
    iw, iwp, idd, idc = 2 * n, 3 * n - 1, 4 * n - 2, 5 * n - 2
    work = y_end[iw:iwp] - z[iw:iwp]

    def dense_xv(t, dense=step.dense):
        return np.asarray(dense(t))[: 2 * n]

    return Stretch(
        t0=float(tc),
        t1=float(step.te),
        x0=tuple(float(c) for c in z[:n]),
        v0=tuple(float(c) for c in z[n : 2 * n]),
        x1=tuple(float(c) for c in y_end[:n]),
        v1=tuple(float(c) for c in y_end[n : 2 * n]),
        state=tuple(int(s) for s in reg.state),
        edge=reg.edge,
        force=tuple(float(c) for c in reg.fv),
        work=tuple(float(c) for c in work),
        # piecewise forces: the power keeps its sign on a stretch (see the vz
        # events), so its positive part integrates to max(work, 0)
        work_positive=tuple(
            float(max(w, 0.0)) if chain.static else float(wp)
            for w, wp in zip(work, y_end[iwp:idd] - z[iwp:idd], strict=True)
        ),
        dissipation=tuple(float(c) for c in y_end[idd:idc] - z[idd:idc]),
        rel_zeros=tuple(step.rel_zeros),
        dense=dense_xv,
        damping=tuple(float(c) for c in y_end[idc:] - z[idc:]),
    )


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
    links : tuple of wormsym.model.crawler.Link
        The springs and dampers (default none).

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
    links: tuple = ()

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
    def actuator_work_absolute(self) -> list[float]:
        """Per actuator ``int |f_k (x_{k+1}' - x_k')| dt``: ``2 W_positive - W``.

        ``|p| = 2 max(p, 0) - p``, so the two integrals ``solve_ivp`` carries give it.
        """
        return [
            2 * p - w for p, w in zip(self.actuator_work_positive, self.actuator_work, strict=True)
        ]

    @property
    def dissipation(self) -> list[float]:
        """Per block, the energy friction dissipates (``f_fw`` or ``f_bw`` times the path)."""
        return self._summed("dissipation")

    @property
    def damper_dissipation(self) -> list[float]:
        """Per damper (the model's dampers in order), ``int c (x_j' - x_i')^2 dt``."""
        if not any(lk.kind == "damper" for lk in self.links):
            return []
        return self._summed("damping")

    @property
    def spring_energy_change(self) -> float:
        """The springs' stored energy at ``t_end`` minus that at ``t_start`` (0 without)."""
        arrays = _LinkArrays.of(self.links)
        (xa, _), (xb, _) = self.initial_state, self.final_state
        return arrays.spring_energy(xb) - arrays.spring_energy(xa)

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
    integrator: str = "DOP853",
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
    integrator : str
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
    opts = IvpOptions(rtol, atol, integrator)
    stretches = integrate_chain(fblocks, profiles, xs, vs, (t0, t1), opts)
    return IvpChainResult(fblocks, profiles, stretches, rtol)


def float_chain_inputs(
    blocks: Sequence[Block | Sequence[float]],
    links: Sequence,
    state: tuple[Sequence[float], Sequence[float]],
    t_span: tuple[float, float],
) -> tuple[tuple[Block, ...], list[float], list[float], tuple[float, float]]:
    """The checked float inputs of a chain with links (the ``ivp`` and ``closed-form`` routes).

    Returns
    -------
    blocks, x0, v0, (t0, t1)
        The blocks in floats, the start state and the span, each checked (finite, one
        value a block, ``t1 > t0``).

    Raises
    ------
    ParameterError
        A bad value (the message names it), or a link naming a missing block.
    """
    blks = _as_blocks(blocks)
    n = len(blks)
    for k, lk in enumerate(links):
        if not all(0 <= b < n for b in lk.blocks):
            raise ParameterError(f"link {k} joins blocks {lk.blocks}; the blocks are 0 to {n - 1}")
    x0, v0 = state
    xs = [to_float(f"x0[{i}]", x) for i, x in enumerate(_as_vector("x0", x0, n))]
    vs = [to_float(f"v0[{i}]", v) for i, v in enumerate(_as_vector("v0", v0, n))]
    fblocks = tuple(
        Block(to_float("mass", b.mass), to_float("f_fw", b.f_fw), to_float("f_bw", b.f_bw))
        for b in blks
    )
    return fblocks, xs, vs, check_span(*t_span)


def simulate_linked_chain(
    blocks: Sequence[Block],
    forces: Sequence[PiecewiseConstant | Profile],
    links: Sequence,
    state: tuple[Sequence[float], Sequence[float]],
    t_span: tuple[float, float],
    options: IvpOptions | None = None,
) -> IvpChainResult:
    """A chain with springs and dampers (:class:`wormsym.model.crawler.Link`) on the ODE route.

    :func:`simulate_chain_ivp` with links: the crawler runner's ``ivp`` route for models
    with ``[[link]]`` tables.

    Parameters
    ----------
    blocks : sequence of wormsym.model.crawler.Block
        Rear to front (frictionless blocks allowed).
    forces : sequence of PiecewiseConstant or Profile
        The ``N - 1`` actuator forces.
    links : sequence of wormsym.model.crawler.Link
        Springs and dampers; their block indices must exist.
    state : (x0, v0)
        Positions and velocities at ``t_span[0]``.
    t_span : (t0, t1)
        Time span, ``t1 > t0``.
    options : IvpOptions, optional
        Tolerances and integrator.

    Returns
    -------
    IvpChainResult
        With ``links``, ``damper_dissipation`` and ``spring_energy_change``.
    """
    fblocks, xs, vs, (t0, t1) = float_chain_inputs(blocks, links, state, t_span)
    n = len(fblocks)
    opts = options or IvpOptions()
    profiles = tuple(as_profile(f) for f in forces)
    if len(profiles) != n - 1:
        raise ParameterError(
            f"{n} blocks need N - 1 = {n - 1} actuator forces, got {len(profiles)}"
        )
    stretches = integrate_chain(fblocks, profiles, xs, vs, (t0, t1), opts, tuple(links))
    return IvpChainResult(fblocks, profiles, stretches, opts.rtol, tuple(links))


def simulate_ivp(
    fr: Friction,
    force: Profile,
    y0: tuple[float, float, float, float],
    t0: float,
    t1: float,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    integrator: str = "DOP853",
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
    integrator : str
        A ``solve_ivp`` method (default ``DOP853``).
    """
    m1, m2 = to_float("m1", fr.m1), to_float("m2", fr.m2)
    ff, fb = to_float("f_fw", fr.f_fw), to_float("f_bw", fr.f_bw)
    blocks = [Block(m1, ff, fb), Block(m2, ff, fb)]
    opts = IvpOptions(rtol, atol, integrator)
    stretches = integrate_chain(blocks, [force], y0[:2], y0[2:], (t0, t1), opts)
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
