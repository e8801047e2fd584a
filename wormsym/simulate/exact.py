"""Exact event-driven simulation of the two-block worm: the ``N = 2`` chain.

The physics and the event logic are those of :mod:`wormsym.simulate.chain` (one code
path for any number of blocks); this module only runs the chain with two blocks
and re-expresses its tracks as the worm's :class:`~wormsym.simulate.result.Piece`
list (both blocks on one time axis, the paper's cases, ``v``-zeros for ``d``'s
extrema).
"""

from __future__ import annotations

import numpy as np

from wormsym.model.force import PiecewiseConstant
from wormsym.model.params import Friction, ParameterError
from wormsym.simulate.chain import Block, ChainResult, _positive_part_integral, simulate_chain
from wormsym.simulate.common import sign, to_float
from wormsym.simulate.result import Piece, SimulationResult


def _poly_state(tc: float, y: tuple[float, ...], acc: tuple[float, float]):
    x1, x2, w1, w2 = y
    a1, a2 = acc

    def state(t):
        s = np.asarray(t, dtype=float) - tc
        return (
            x1 + w1 * s + 0.5 * a1 * s * s,
            x2 + w2 * s + 0.5 * a2 * s * s,
            w1 + a1 * s,
            w2 + a2 * s,
        )

    return state


def worm_pieces(res: ChainResult) -> list[Piece]:
    """The two tracks of an ``N = 2`` chain as pieces on one time axis (floats)."""
    if res.n != 2:
        raise ParameterError(f"worm_pieces needs a two-block chain, got N = {res.n}")
    A, B = res.tracks
    fr = res.blocks
    pieces: list[Piece] = []
    for ta, tb, i, j in res._pair_pieces(0):
        x1a, w1a = A.at(ta, i)
        x2a, w2a = B.at(ta, j)
        x1b, w1b = A.at(tb, i)
        x2b, w2b = B.at(tb, j)
        y0 = tuple(float(c) for c in (x1a, x2a, w1a, w2a))
        y1 = tuple(float(c) for c in (x1b, x2b, w1b, w2b))
        f = B.fl[j]  # = A.fr[i]: the actuator force on this common piece
        regime = (A.state[i], B.state[j])
        acc = (float(A.a[i]), float(B.a[j]))
        dx1, dx2 = x1b - x1a, x2b - x2a
        diss = 0.0
        for s, dx, blk in ((regime[0], dx1, fr[0]), (regime[1], dx2, fr[1])):
            diss += float(blk.f_fw * dx if s > 0 else (-blk.f_bw * dx if s < 0 else 0))
        vz: tuple[float, ...] = ()
        da = B.a[j] - A.a[i]
        if da != 0:
            tz = ta + (w1a - w2a) / da
            if ta <= tz <= tb:
                vz = (float(tz),)
        elif w2a == w1a:
            vz = (float(ta),)
        pieces.append(
            Piece(
                t0=float(ta),
                t1=float(tb),
                y0=y0,  # type: ignore[arg-type]
                y1=y1,  # type: ignore[arg-type]
                regime=regime,
                sign_f=sign(f),
                work=float(f * (dx2 - dx1)),
                work_positive=float(
                    _positive_part_integral(f * (w2a - w1a), f * (w2b - w1b), tb - ta)
                ),
                dissipation=diss,
                state=_poly_state(float(ta), y0, acc),
                v_zeros=vz,
                edge=(A.edge[i], B.edge[j]),
                force=float(f),
            )
        )
    return pieces


def simulate_exact(
    fr: Friction,
    force: PiecewiseConstant,
    y0: tuple[float, float, float, float],
    t0: float,
    t1: float,
) -> SimulationResult:
    """Integrate the two-block equations exactly on ``[t0, t1]`` (floats).

    Parameters
    ----------
    fr : Friction
        Friction coefficients and masses.
    force : PiecewiseConstant
        The signed actuator force (``eqn_dyn``: ``-f`` on block 1, ``+f`` on block 2).
    y0 : tuple
        ``(x1, x2, x1', x2')`` at ``t0``.
    t0, t1 : float
        Time span.

    Notes
    -----
    This is :func:`wormsym.simulate.chain.simulate_chain` with ``N = 2``, both blocks
    having friction ``(f_fw, f_bw)`` and masses ``(m1, m2)``, run in floats (the
    ``double`` route).
    """
    if not isinstance(force, PiecewiseConstant):
        raise ParameterError(
            "the event-driven route needs a PiecewiseConstant force; use route='ivp' for others"
        )
    ff, fb = to_float("f_fw", fr.f_fw), to_float("f_bw", fr.f_bw)
    blocks = [Block(to_float(n, m), ff, fb) for n, m in (("m1", fr.m1), ("m2", fr.m2))]
    res = simulate_chain(
        blocks, [force.as_float()], y0[:2], y0[2:], (float(t0), float(t1)), exact=False
    )
    return SimulationResult(worm_pieces(res), "double", {"m1": fr.m1, "m2": fr.m2, "chain": res})
