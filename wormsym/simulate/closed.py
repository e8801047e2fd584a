"""The closed-form route: a chain with springs and dampers, mode by mode, in doubles.

Under piecewise-constant actuator forces, within one mode (every block's regime fixed:
sliding forward, backward or stuck) the motion is a linear ODE with constant
coefficients, ``w' = A w`` for ``w = (x, v, 1)``: a sliding block ``i`` has
``m_i x_i'' = F_i + (spring and damper forces, linear in x and v) - friction_i``, a stuck
one ``x_i' = 0, v_i' = 0``. Its solution is ``w(t) = expm(A t) w(0)`` (exponentials and
trigonometric functions; the matrix exponential by scaling and squaring of its Taylor
series, :func:`expm`, to round-off). The mode ends
at the first event, each found by a bracketed root finder (``scipy.optimize.brentq``) on
the closed form: a sliding block's velocity returning to zero, a stuck block's push
leaving its static band ``[-f_bw, f_fw]``, ``x_{k+1}' = x_k'`` (an extremum of ``d_k``,
where the sign of actuator ``k``'s power changes) and the force breaks. Brackets come
from a grid of at most a quarter of the fastest mode's half period (``1 / |A|``), so that
no velocity or push has two zeros between two grid points of the modes met here
(an event that only touches zero without a sign change is not seen; it has no effect
on the motion).

The energy terms of a mode are closed forms too: actuator ``k``'s work is
``f_k (d_k(t_1) - d_k(t_0))`` (its force is constant on the mode), block ``i``'s friction
dissipation ``f_i |x_i(t_1) - x_i(t_0)|`` (its velocity keeps its sign), a damper's
``int c (x_j' - x_i')^2 dt`` is a quadratic form of ``w(t_0)`` computed by Van Loan's
block matrix exponential, and the springs' stored energy and the kinetic energy are read
from the states. So the balance ``sum W = sum D + sum D_c + dU + dKE`` closes to
round-off, whatever the event times' own error (every term is that of the same closed
form over the same interval). This route is the base of a verified (interval) route: the
same closed forms with enclosures.

It returns an :class:`~wormsym.simulate.ivp.IvpChainResult` (the same stretches and
properties as the ODE route) and is :func:`wormsym.simulate.crawler.simulate_model`'s
``route="closed-form"``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from wormsym.model.crawler import Block
from wormsym.model.force import PiecewiseConstant, as_profile
from wormsym.model.params import ParameterError
from wormsym.simulate.common import SimulationError
from wormsym.simulate.ivp import (
    EVENT_BASE,
    EVENTS_PER_SEGMENT,
    FLOAT_LIMIT,
    IvpChainResult,
    Stretch,
    _Chain,
    _cuts,
    _LinkArrays,
    _Regime,
    _regime,
    float_chain_inputs,
)

#: grid points per ``1 / |A|`` (the fastest mode's time scale) when bracketing events
GRID_PER_SCALE = 4
#: at most this many grid points in one mode (a bound on the work, not on accuracy)
MAX_GRID = 100_000
#: where one block stops, another whose velocity is within this much (relative to the
#: mode's largest speed) of zero stops with it
ROUND_OFF_STOP = 1e-12
#: the most Taylor terms of an event function on one grid cell (``_Mode._cell_series``)
TAYLOR_CELL_TERMS = 40
#: Taylor terms of :func:`expm` after scaling to norm <= 1/2 (the remainder is below
#: 0.5^19 / 19!, about 1e-23 relative)
TAYLOR_TERMS = 18


def expm(M: np.ndarray) -> np.ndarray:
    """The matrix exponential by scaling and squaring of the Taylor series.

    ``M / 2^s`` has norm at most 1/2, its series is summed to ``TAYLOR_TERMS`` (18)
    terms, and the result is squared ``s`` times. For the small matrices of a mode this
    is NumPy alone and much faster than ``scipy.linalg.expm`` (which measured 20 ms a
    call here, on a loaded machine); both are accurate to round-off times the norm.
    """
    norm = float(np.max(np.sum(np.abs(M), axis=1), initial=0.0))
    s = max(0, math.ceil(math.log2(norm / 0.5))) if norm > 0.5 else 0
    X = M / (2.0**s)
    out = np.eye(len(M))
    term = np.eye(len(M))
    for j in range(1, TAYLOR_TERMS + 1):
        term = term @ X / j
        out = out + term
    for _ in range(s):
        out = out @ out
    return out


def simulate_chain_closed_form(
    blocks: Sequence[Block],
    forces: Sequence[PiecewiseConstant],
    links: Sequence,
    state: tuple[Sequence[float], Sequence[float]],
    t_span: tuple[float, float],
) -> IvpChainResult:
    """A chain with links (:class:`wormsym.model.crawler.Link`) mode by mode in closed form.

    Parameters
    ----------
    blocks : sequence of wormsym.model.crawler.Block
        Rear to front (frictionless blocks allowed).
    forces : sequence of PiecewiseConstant
        The ``N - 1`` actuator forces (piecewise constant: the route's modes are linear
        ODEs with constant coefficients).
    links : sequence of wormsym.model.crawler.Link
        Springs and dampers (none is fine).
    state : (x0, v0)
        Positions and velocities at ``t_span[0]``.
    t_span : (t0, t1)
        Time span.

    Returns
    -------
    IvpChainResult
        Its ``rtol`` is 0 (no integrator tolerance: round-off and the root finder's).

    Raises
    ------
    ParameterError
        A force that is not piecewise constant, or a link naming a missing block.
    SimulationError
        The motion chatters or leaves the float range.
    """
    fblocks, xs, vs, (t0, t1) = float_chain_inputs(blocks, links, state, t_span)
    n = len(fblocks)
    fs = list(forces)
    if len(fs) != n - 1:
        raise ParameterError(f"{n} blocks need N - 1 = {n - 1} actuator forces, got {len(fs)}")
    for k, f in enumerate(fs):
        if not isinstance(f, PiecewiseConstant):
            raise ParameterError(
                f"actuator {k}: the closed-form route needs a piecewise-constant force, got "
                f"{type(f).__name__} (the ivp route takes any force)"
            )
    profiles = tuple(as_profile(f) for f in fs)
    chain = _Chain(
        np.array([b.mass for b in fblocks], dtype=float),
        np.array([b.f_fw for b in fblocks], dtype=float),
        np.array([b.f_bw for b in fblocks], dtype=float),
        profiles,
        _LinkArrays.of(links),
    )
    with np.errstate(over="raise", invalid="raise"):
        try:
            stretches = _run(chain, _cuts(chain, t0, t1), np.array(xs), np.array(vs))
        except FloatingPointError as exc:
            raise SimulationError(
                f"the motion leaves the float range on [{t0:.6g}, {t1:.6g}] ({exc}); "
                "rescale forces, masses or time"
            ) from None
    return IvpChainResult(fblocks, profiles, stretches, 0.0, tuple(links))


def _run(chain: _Chain, cuts: list[float], x: np.ndarray, v: np.ndarray) -> list[Stretch]:
    n = chain.n
    max_events = EVENT_BASE + EVENTS_PER_SEGMENT * n * (len(cuts) - 1)
    out: list[Stretch] = []
    kick: dict[int, int] = {}
    after_vz: frozenset = frozenset()
    for a, b in zip(cuts, cuts[1:], strict=False):
        tc = a
        while tc < b:
            if len(out) >= max_events:
                raise SimulationError(
                    f"more than {max_events} events on [{cuts[0]:.6g}, {cuts[-1]:.6g}] "
                    f"({len(cuts) - 1} force segments, {n} blocks): the motion chatters"
                )
            z = np.concatenate([x, v])
            reg = _regime(chain, z, tc + 1e-9 * (b - tc), kick)
            mode = _Mode(chain, reg, x, v)
            mode.after_vz = after_vz
            te, stops = mode.first_event(b - tc)
            if b - tc - te <= 1e-12 * (b - tc):
                te = b - tc  # an event at the break, up to the root finder's tolerance
            s = mode.stretch(tc, te, stops)
            out.append(s)
            kick = {i: d for kind, i, d in stops if kind == "break"}
            after_vz = frozenset(i for kind, i, _ in stops if kind == "vz")
            x, v, tc = np.array(s.x1), np.array(s.v1), tc + te if te < b - tc else b
    return out


class _Mode:
    """One mode: ``w(t) = expm(A t) w0``, its events and its energy terms."""

    def __init__(self, chain: _Chain, reg: _Regime, x: np.ndarray, v: np.ndarray) -> None:
        self.expm = expm
        n = chain.n
        self.chain, self.reg, self.n = chain, reg, n
        lk = chain.links
        # the links' force on each block: Fx x + Fv v + f0
        Fx, Fv, f0 = np.zeros((n, n)), np.zeros((n, n)), np.zeros(n)
        for i, j, k, rest in zip(lk.si, lk.sj, lk.k, lk.rest, strict=True):
            for b, s in ((i, 1.0), (j, -1.0)):
                Fx[b, j] += s * k
                Fx[b, i] -= s * k
                f0[b] -= s * k * rest
        for i, j, c in zip(lk.di, lk.dj, lk.c, strict=True):
            for b, s in ((i, 1.0), (j, -1.0)):
                Fv[b, j] += s * c
                Fv[b, i] -= s * c
        const = chain.applied(reg.fv) + f0
        N = 2 * n + 1
        A = np.zeros((N, N))
        for i in range(n):
            if reg.moving[i]:
                A[i, n + i] = 1.0
                A[n + i, :n] = Fx[i] / chain.m[i]
                A[n + i, n : 2 * n] = Fv[i] / chain.m[i]
                A[n + i, 2 * n] = (const[i] - reg.fric[i]) / chain.m[i]
        self.A = A
        self.w0 = np.concatenate([x, v, [1.0]])
        # the push on each block (all but friction) as a row on w
        self.push = np.concatenate([Fx, Fv, const[:, None]], axis=1)
        self.scale = float(np.max(np.abs(A[:, : 2 * n]), initial=0.0))

    def w(self, t: float) -> np.ndarray:
        """The state ``(x, v, 1)`` at ``t`` after the mode's start."""
        return self.expm(self.A * t) @ self.w0

    def _functions(self) -> list[tuple[str, int, np.ndarray, float, int]]:
        """The event functions ``row @ w - offset``, each with the sign that ends the mode.

        ``(kind, index, row, offset, end)``: the mode ends where ``end * g`` becomes > 0
        (``stop``: a sliding block's velocity changes sign; ``break``: a stuck block's push
        leaves its band, ``end`` the direction it slides in; ``vz``: ``x_{k+1}' - x_k'``
        changes sign).
        """
        n, reg, chain = self.n, self.reg, self.chain
        out = []
        for i in range(n):
            if reg.moving[i]:
                row = np.zeros(2 * n + 1)
                row[n + i] = 1.0
                out.append(("stop", i, row, 0.0, -int(reg.state[i])))
            elif chain.links.any:  # without links a stuck block's push is constant here
                out.append(("break", i, self.push[i], float(chain.ff[i]), 1))
                out.append(("break", i, self.push[i], -float(chain.fb[i]), -1))
        for k in range(n - 1):
            row = np.zeros(2 * n + 1)
            row[n + k + 1], row[n + k] = 1.0, -1.0
            out.append(("vz", k, row, 0.0, 0))
        return out

    #: the actuators whose ``x_{k+1}' = x_k'`` ended the previous mode
    after_vz: frozenset = frozenset()

    def first_event(self, span: float) -> tuple[float, list[tuple[str, int, int]]]:
        """The first event within ``span`` after the start, and which: ``(te, stops)``.

        ``stops`` lists ``(kind, index, direction)`` of every event at ``te`` (none if
        ``te = span``, the segment's end).
        """
        from scipy.optimize import brentq

        funcs = self._functions()
        if not funcs:
            return span, []
        count = min(MAX_GRID, max(4, math.ceil(GRID_PER_SCALE * self.scale * span)))
        grid = np.linspace(0.0, span, count + 1)
        step = self.expm(self.A * (span / count))
        ws = [self.w0]
        for _ in range(count):
            ws.append(step @ ws[-1])
        W = np.array(ws)
        self.vscale = float(np.max(np.abs(W[:, self.n : 2 * self.n]), initial=0.0))
        rows = np.array([f[2] for f in funcs])
        offs = np.array([f[3] for f in funcs])
        G = W @ rows.T - offs  # (count + 1, events)
        g0 = G[0].copy()
        # at the start: a velocity at 0 counts as on its sliding side, a push on a
        # threshold as inside, a relative velocity at 0 as on the side it goes to
        for e, (kind, idx, _, _, end) in enumerate(funcs):
            if kind == "stop" and g0[e] == 0:
                g0[e] = -end * 1e-300
            elif kind == "vz" and (g0[e] == 0 or idx in self.after_vz):
                # at (or, after a vz event, within round-off of) a zero: its side is
                # where the relative velocity goes
                g0[e] = G[1, e]
        best, hits = span, []
        for e, (kind, idx, row, off, end) in enumerate(funcs):
            s0 = np.sign(g0[e])
            if kind == "break":  # the push beyond the threshold, strictly
                crossed = np.nonzero(end * G[1:, e] > 0)[0]
            else:  # a velocity (or relative velocity) changes sign
                crossed = np.nonzero(np.sign(G[1:, e]) * s0 < 0)[0]
            if not len(crossed):
                continue
            j = int(crossed[0]) + 1
            lo, hi = grid[j - 1], grid[j]
            if lo > best:
                continue
            # on the cell the state is the Taylor series of expm(A (t - lo)) at W[j - 1]:
            # the event function is a polynomial in t - lo (its coefficients row @ A^k w / k!)
            coef = self._cell_series(W[j - 1], row, hi - lo)

            def g(t, coef=coef[::-1], lo=lo, off=off):
                tau, acc = t - lo, 0.0
                for c in coef:  # Horner
                    acc = acc * tau + c
                return acc - off

            glo = g0[e] if j == 1 else g(lo)
            ghi = g(hi)
            if j == 1 and g(lo) == 0 and glo != 0:
                # from 0 (a block leaving rest, a relative velocity leaving 0): bracket
                # from the first time it is on its starting side, so that the root found
                # is the return to zero, not the start
                t = hi
                for _ in range(200):
                    t *= 0.5
                    if np.sign(g(t)) == np.sign(glo):
                        lo = t
                        break
                else:
                    glo = 0.0  # it leaves on the other side at once: an event at the start
            if glo == 0 or np.sign(glo) == np.sign(ghi):
                te = lo
            else:
                te = brentq(g, lo, hi, xtol=1e-15 * max(hi, 1e-300), rtol=4 * 2.220446049250313e-16)
            d = end if kind != "vz" else 0
            if te < best:
                best, hits = te, [(kind, idx, d)]
            elif te == best:
                hits.append((kind, idx, d))
        return best, hits

    def _cell_series(self, w: np.ndarray, row: np.ndarray, h: float) -> np.ndarray:
        """The Taylor coefficients ``c_k = row @ A^k w / k!`` of an event function.

        ``row @ expm(A tau) w = sum_k c_k tau^k`` for ``tau`` in ``[0, h]``, summed until a
        term is below 1e-18 of the state's size.
        The grid makes ``|A| h <= 1/GRID_PER_SCALE`` entrywise (:meth:`first_event`), so the
        terms fall at least like ``(2 n / GRID_PER_SCALE)^k / k!``: round-off, as the matrix
        exponential itself (a test compares the two on random modes).
        """
        size = max(float(np.max(np.abs(w))), 1e-300)
        out, v, hk, A = [float(row @ w)], w, 1.0, self.A
        for k in range(1, TAYLOR_CELL_TERMS + 1):
            v = A @ v / k
            hk *= h
            out.append(float(row @ v))
            if k >= 4 and float(np.abs(v).max()) * hk <= 1e-18 * size:
                break
        return out

    def stretch(self, tc: float, te: float, stops: list[tuple[str, int, int]]) -> Stretch:
        """The mode from ``tc`` to ``tc + te`` as a :class:`~wormsym.simulate.ivp.Stretch`."""
        n, reg, chain = self.n, self.reg, self.chain
        w1 = self.w(te)
        x0, v0 = self.w0[:n], self.w0[n : 2 * n]
        x1, v1 = w1[:n].copy(), w1[n : 2 * n].copy()
        if any(kind == "stop" for kind, _, _ in stops):
            # blocks that stop together (a symmetric motion) stop at once: a velocity
            # within round-off of zero where another block stops is zero
            for i in np.nonzero(reg.moving)[0]:
                if abs(v1[i]) <= ROUND_OFF_STOP * getattr(self, "vscale", 0.0):
                    if ("stop", int(i), -int(reg.state[i])) not in stops:
                        stops.append(("stop", int(i), -int(reg.state[i])))
        for kind, i, _ in stops:
            if kind == "stop":
                v1[i] = 0.0
        v1[~reg.moving] = 0.0
        x1[~reg.moving] = x0[~reg.moving]
        if not np.all(np.isfinite(w1)) or np.max(np.abs(w1)) > FLOAT_LIMIT:
            raise SimulationError(
                f"the motion leaves the float range near t = {tc + te:.6g}: rescale forces or time"
            )
        dd = (x1[1:] - x1[:-1]) - (x0[1:] - x0[:-1])
        work = reg.fv * dd
        diss = reg.fric_mag * reg.state * (x1 - x0)
        damping = tuple(self._damper(k, te) for k in range(chain.links.n_dampers))
        A, w0c, expm = self.A, self.w0.copy(), self.expm

        def dense(t):
            ts = np.atleast_1d(np.asarray(t, dtype=float)) - tc
            r = np.array([(expm(A * s) @ w0c)[: 2 * n] for s in ts]).T
            return r[:, 0] if np.ndim(t) == 0 else r

        vz = {i for kind, i, _ in stops if kind == "vz"}
        return Stretch(
            t0=float(tc),
            t1=float(tc + te),
            x0=tuple(float(c) for c in x0),
            v0=tuple(float(c) for c in v0),
            x1=tuple(float(c) for c in x1),
            v1=tuple(float(c) for c in v1),
            state=tuple(int(s) for s in reg.state),
            edge=reg.edge,
            force=tuple(float(c) for c in reg.fv),
            work=tuple(float(c) for c in work),
            # the stretch ends where x_{k+1}' - x_k' changes sign: the power keeps its sign
            work_positive=tuple(float(max(c, 0.0)) for c in work),
            dissipation=tuple(float(c) for c in diss),
            rel_zeros=tuple((float(tc + te),) if k in vz else () for k in range(n - 1)),
            dense=dense,
            damping=damping,
        )

    def _damper(self, k: int, te: float) -> float:
        """Damper ``k``'s ``int_0^te c (v_j - v_i)^2 dt``: Van Loan's block exponential.

        ``int_0^h w^T Q w dt = w0^T (E22^T E12) w0`` with ``E = expm([[-A^T, Q], [0, A]] h)``.
        """
        n, lk = self.n, self.chain.links
        N = 2 * n + 1
        q = np.zeros(N)
        q[n + lk.dj[k]] += 1.0
        q[n + lk.di[k]] -= 1.0
        Q = lk.c[k] * np.outer(q, q)
        M = np.zeros((2 * N, 2 * N))
        M[:N, :N] = -self.A.T
        M[:N, N:] = Q
        M[N:, N:] = self.A
        E = self.expm(M * te)
        G = E[N:, N:].T @ E[:N, N:]
        return float(max(self.w0 @ G @ self.w0, 0.0))
