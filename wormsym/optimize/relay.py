"""The relay gait: a periodic gait in which no block ever slides backward.

One period, ``t = 0`` the start of a stroke of block 2 (block 1 at rest, ``x2' = s``):

1. *pump*, duration ``p``: ``f = c`` with ``f_fw <= c <= f_bw``; block 1 sticks (its push
   ``-c`` is within the static band), block 2 speeds up from ``s`` to
   ``S = s + (c - f_fw) p``;
2. *relay*, duration ``q = S / (F + f_fw)``: ``f = -F`` with ``f_fw < F <= f_u``; block 2
   slows to rest while block 1 speeds up from rest to ``(F - f_fw) q = s``; both slide
   forward;
3. and 4. the same with the blocks exchanged (``f -> -f``).

Periodicity (``s`` returns) and ``p + q = T/2`` fix ``S = (T/2)(F + f_fw)(c - f_fw)/(c + f_fw)``.
No block slides backward, so ``P_u`` equals the floor ``f_fw/T`` exactly
(:func:`wormsym.derive.optimal.problem2`). The closed forms below are derived with SymPy in
:mod:`wormsym.optimize.symbolic` (a test checks these numeric forms against them and
against the exact simulator).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["RelayGait", "relay"]


@dataclass(frozen=True)
class RelayGait:
    """A relay gait and its closed-form performance.

    Attributes
    ----------
    c, F : float
        Pump force and relay force magnitude.
    p, q : float
        Pump and relay durations (``p + q = T/2``).
    s, S : float
        Speed of the moving block at the start and the end of its pump.
    E, X, V, P_u : float
        Excursion, distance per period, speed, ``P_u`` (``= f_fw / T``).
    segments : list
        ``[[duration, force], ...]`` over one period from ``t = 0``.
    state0 : tuple
        ``(x1', x2')`` at ``t = 0``.
    """

    c: float
    F: float
    p: float
    q: float
    s: float
    S: float
    E: float
    X: float
    V: float
    P_u: float
    segments: list
    state0: tuple[float, float]


def relay(T: float, f_bw: float, f_fw: float, F: float, c: float) -> RelayGait:
    """The relay gait with pump force ``c`` and relay force ``F`` (module docstring).

    Parameters
    ----------
    T, f_bw, f_fw : float
        Period and friction.
    F : float
        Relay force magnitude, ``f_fw < F`` (and ``F <= f_u``, checked by the caller).
    c : float
        Pump force, ``f_fw < c <= f_bw``.
    """
    S = (T / 2) * (F + f_fw) * (c - f_fw) / (c + f_fw)
    q = S / (F + f_fw)
    p = T / 2 - q
    s = (F - f_fw) * q
    # d gains: the rest of the other block's relay after the velocity crossing, the pump,
    # and this relay up to its crossing (t* = S / (2F))
    E = F * q * q - S * q + S * S / (2 * F) + s * p + (c - f_fw) * p * p / 2
    X = s * p + (c - f_fw) * p * p / 2 + (S + s) * q / 2
    segments = [[p, c], [q, -F], [p, -c], [q, F]]
    return RelayGait(c, F, p, q, s, S, E, X, X / T, f_fw / T, segments, (0.0, s))
