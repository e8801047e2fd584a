"""Travelling-wave gaits for N-block crawlers, as model data.

Two wave gaits, both piecewise constant on ``S`` equal slots of one period ``T``:

**The block wave** (:func:`block_wave`), periodic in every excursion by construction.
The *force on block* ``i`` (not the actuator force) is one profile shifted by ``i``
slots of length ``tau = T / N``::

    p(t) = A            on [0, tau)          (the push)
    p(t) = -A / (N - 1)  on [tau, N tau)      (the hold)
    F_i(t) = p(t - i tau)                     (block i is pushed in slot i)

In every slot one block is pushed with ``A`` and the other ``N - 1`` are held back with
``A / (N - 1)`` each, so the forces on the blocks sum to zero, as internal forces must;
the actuator forces that produce them are ``f_k = -(F_0 + ... + F_k)``
(:func:`block_wave_levels`), i.e. actuator ``k`` pulls with ``(N - 1 - k) A / (N - 1)``
while the pushed block is at or behind it and pushes with ``(k + 1) A / (N - 1)``
while it is ahead. The wave runs rear to front (a caterpillar's direct wave).

Why this gait. The actuators are force-controlled, so each block's motion depends only
on the force on it (:mod:`wormsym.simulate.chain`). With identical blocks, the forces
are time shifts of one another, hence so are the motions once they are periodic: every
block advances the same distance per period, so every ``d_k = x_{k+1} - x_k`` is
periodic (which the actuator-shifted wave below is not) and all excursions ``E_k`` are
equal. A pushed block (``A > f_fw``) stops before its next push (its impulse over a
period is ``-f_fw`` times its sliding time), and a held block stays stuck when
``A / (N - 1) <= f_bw``; then no block ever slides backward and the work per distance is
``N f_fw`` for unit masses, the least any periodic gait of these blocks can spend
(each block moves ``X`` forward per period against at least ``f_fw``). The symbolic
derivation of this gait is :mod:`wormsym.derive.wave`.

**The actuator wave** (:func:`actuator_wave`), for contrast: every *actuator* runs the
same profile, actuator ``k`` shifted by ``k`` slots. The end blocks feel one actuator
and the inner blocks two, so the blocks move unequal distances and the end excursions
drift from period to period: a schedule can repeat every velocity while ``d`` drifts.

This module imports no SymPy: the level formulas are plain arithmetic, so
:func:`block_wave_levels` also builds the symbolic schedule of :mod:`wormsym.derive.wave`
when given SymPy symbols (one source of truth for the gait).
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from wormsym.model.crawler import Actuator, Block, Crawler, _number
from wormsym.model.params import ParameterError

__all__ = ["block_wave_levels", "block_wave", "actuator_wave", "PAPER_FRICTION"]

#: the paper's friction pair ``(f_fw, f_bw)`` for unit blocks
PAPER_FRICTION = (Fraction(1, 10), Fraction(1))


def block_wave_levels(n: int, push):
    """Actuator levels of the block wave: ``levels[k][s]`` on slot ``s``.

    Parameters
    ----------
    n : int
        Number of blocks ``N >= 2`` (``N - 1`` actuators, ``N`` slots).
    push : number or sympy.Expr
        ``A``, the force on the pushed block; any type with ``+ - * /`` (a Fraction for
        the model, a SymPy symbol for the derivation).

    Returns
    -------
    tuple of tuples
        ``N - 1`` rows of ``N`` levels: actuator ``k`` on slot ``s`` is
        ``-(N - 1 - k) A / (N - 1)`` for ``s <= k`` and ``(k + 1) A / (N - 1)`` for
        ``s > k``; block ``s`` then feels ``A`` and every other block ``-A / (N - 1)``.
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        raise ParameterError(f"a wave needs an integer N >= 2 blocks, got {n!r}")
    hold = push / (n - 1)
    return tuple(
        tuple(-(n - 1 - k) * hold if s <= k else (k + 1) * hold for s in range(n))
        for k in range(n - 1)
    )


def _blocks(n: int, mass, f_fw, f_bw) -> tuple[Block, ...]:
    m, ff, fb = _number("mass", mass), _number("f_fw", f_fw), _number("f_bw", f_bw)
    if not m > 0:
        raise ParameterError(f"mass must be > 0, got {m}")
    if not 0 < ff <= fb:
        raise ParameterError(f"the friction must satisfy 0 < f_fw <= f_bw, got {ff}, {fb}")
    return tuple(Block(m, ff, fb) for _ in range(n))


def block_wave(
    n: int,
    push: object = Fraction(7, 10),
    slot: object = 1,
    mass: object = 1,
    f_fw: object = PAPER_FRICTION[0],
    f_bw: object = PAPER_FRICTION[1],
) -> Crawler:
    """The block wave (module docstring) as a crawler model: ``N`` identical blocks.

    Parameters
    ----------
    n : int
        ``N >= 2``.
    push : number, default 7/10
        ``A > 0``.
    slot : number, default 1
        ``tau > 0``; the period is ``T = N tau``.
    mass, f_fw, f_bw : number
        Every block's mass and friction pair (default: the paper's unit blocks).
        Numbers are exact (ints, Fractions, ``"p/q"`` strings, decimal floats).

    Returns
    -------
    Crawler
        Named ``block-wave-N``; blocks at rest at ``x_i = i``.
    """
    blocks = _blocks(n, mass, f_fw, f_bw)
    A, tau = _number("push", push), _number("slot", slot)
    if not A > 0:
        raise ParameterError(f"push must be > 0, got {A}")
    if not tau > 0:
        raise ParameterError(f"slot must be > 0, got {tau}")
    levels = block_wave_levels(n, A)
    acts = tuple(Actuator(tuple((tau, lv) for lv in row)) for row in levels)
    return Crawler(
        name=f"block-wave-{n}",
        period=n * tau,
        blocks=blocks,
        actuators=acts,
        x0=tuple(Fraction(i) for i in range(n)),
        v0=(Fraction(0),) * n,
        description=f"{n} identical blocks, the block wave: one block pushed with {A} per "
        f"slot of {tau}, the others held (periodic in every excursion)",
    )


def actuator_wave(
    n: int,
    profile: Sequence[object] = (Fraction(3, 2), 0, Fraction(-3, 2), 0),
    slot: object = 1,
    mass: object = 1,
    f_fw: object = PAPER_FRICTION[0],
    f_bw: object = PAPER_FRICTION[1],
) -> Crawler:
    """The actuator wave (module docstring): actuator ``k`` runs ``profile`` shifted by ``k``.

    Parameters
    ----------
    n : int
        ``N >= 2``.
    profile : sequence of numbers
        One force per slot; the period is ``len(profile) * slot``. Actuator ``k`` has
        ``profile[(s - k) mod S]`` on slot ``s``.
    slot : number, default 1
        The slot length.
    mass, f_fw, f_bw : number
        Every block's mass and friction pair.

    Returns
    -------
    Crawler
        Named ``actuator-wave-N``; blocks at rest at ``x_i = i``.
    """
    blocks = _blocks(n, mass, f_fw, f_bw)
    tau = _number("slot", slot)
    if not tau > 0:
        raise ParameterError(f"slot must be > 0, got {tau}")
    prof = [_number(f"profile[{j}]", v) for j, v in enumerate(profile)]
    if not prof:
        raise ParameterError("profile must have at least one slot")
    S = len(prof)
    acts = tuple(Actuator(tuple((tau, prof[(s - k) % S]) for s in range(S))) for k in range(n - 1))
    return Crawler(
        name=f"actuator-wave-{n}",
        period=S * tau,
        blocks=blocks,
        actuators=acts,
        x0=tuple(Fraction(i) for i in range(n)),
        v0=(Fraction(0),) * n,
        description=f"{n} identical blocks, every actuator running one profile shifted by a "
        "slot (the end excursions drift)",
    )
