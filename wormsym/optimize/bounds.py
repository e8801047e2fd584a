"""Bounds valid for every admissible periodic force (numeric, SymPy-free).

The closed forms are derived in :mod:`wormsym.optimize.symbolic`; a test checks that
these functions equal them. Notation: unit masses, ``alpha = (f_fw + f_bw)/2``,
``beta = (f_bw - f_fw)/2``, ``u = (x1' + x2')/2``, ``v = (x2' - x1')/2``, ``d = x2 - x1``.

Proofs (written out in ``derivations/10-optimality.md``)
--------------------------------------------------------
Friction is monotone: the friction force ``F(w)`` of a block is ``f_fw`` for ``w > 0``,
``-f_bw`` for ``w < 0`` and lies in ``[-f_bw, f_fw]`` at rest, so ``x2' > x1'`` implies
``F2 >= F1``. With ``v' = f - (F2 - F1)/2`` and ``|f| <= f_u``:

(R) while ``v > 0``: ``v' <= f_u`` and ``v' >= -(f_u + alpha)``; symmetric for ``v < 0``.

*Largest excursion* (:func:`max_excursion`). ``d`` rises by ``L`` from its minimum to its
maximum and falls by ``L`` back; one of the two stretches, of length ``tau``, is at most
``T/2`` long. Say it is the rise, from ``t = 0`` to ``t = tau``; ``v = 0`` at both ends (extrema
of ``d``). By (R), ``v(t) <= f_u t`` (a positive stretch of ``v`` starts from 0 and rises at
rate ``<= f_u``) and ``v(t) <= (f_u + alpha)(tau - t)``, so
``L <= int 2 v_+ dt <= 2 int min(f_u t, (f_u + alpha)(tau - t)) dt = kappa tau^2`` with
``1/kappa = 1/f_u + 1/(f_u + alpha)``: ``L <= kappa T^2 / 4``.

*Speed bound* (:func:`speed_bound`). (i) On a swing with ``|v| > h`` during a time
``delta > 0``, ``d`` moves at least ``h^2/f_u + 2 h delta + h^2/(f_u + alpha)``
(rise, plateau, fall) and at most ``L``; the swing lasts at least ``delta + h/kappa``.
Hence the fraction of any period with ``|v| > h`` is at most
``phi(h) = (L - h^2/kappa) / (L + h^2/kappa)`` (and 0 for ``h^2 >= kappa L``).
(ii) Where ``u > |v|`` both blocks slide forward and ``u' = -f_fw``; where
``0 < u <= |v|`` one block slides backward or sticks and ``u' <= beta`` (stuck block:
``F >= -f_bw``). On each maximal interval where ``u > h >= 0`` the integral of ``u'``
vanishes, so ``|v| >= u > h`` on at least a fraction ``theta = f_fw / alpha`` of it.
Hence ``meas{u > h} <= T min(1, phi(h)/theta)`` and, integrating over ``h`` (layer
cake), ``V = mean(u) <= int_0^{sqrt(kappa L)} min(1, phi(h)/theta) dh``. The bound
increases with ``L``, so it also bounds the variant ``E <= L``.

*Speed bound from the period* (:func:`speed_bound_period`). The momentum ``x1' + x2'``
returns, so the friction forces integrate to zero: ``int (F1 + F2) dt = 0``. A block
sliding forward has ``F = f_fw``, any other block ``F >= -f_bw``; so the time ``S`` the two
blocks together spend not sliding forward is at least ``2 T f_fw / (f_fw + f_bw)``. A
forward stretch of block ``i`` (of length ``l``, from rest to rest) rises at rate
``<= f_u - f_fw`` and falls at rate ``<= f_u + f_fw``, so the block moves at most
``kappa' l^2 / 2`` on it, ``kappa' = (f_u^2 - f_fw^2)/(2 f_u)``; by convexity
``X <= kappa' (T - s_i)^2 / 2`` for a block that stops (``s_i`` its time not sliding
forward). One of the blocks has ``s_i >= S/2`` (a block that never stops leaves
``s_j = S`` to the other), hence ``V = X/T <= kappa' T / (2 (1 + rho)^2)``, ``rho = f_fw/f_bw``,
for every periodic gait whatever its excursion. The relay gait at full pump and relay
force reaches ``(1 - rho^2)/(1 - (f_fw/f_u)^2)`` of it.

*Energy floor* (:func:`energy_floor`, :func:`wormsym.derive.optimal.problem2`):
``P_u >= f_fw / T``, with equality iff no block slides backward.
"""

from __future__ import annotations

import math

__all__ = [
    "kappa",
    "max_excursion",
    "speed_bound",
    "speed_bound_period",
    "speed_bound_all",
    "energy_floor",
    "v_max",
    "velocity_bound",
]


def kappa(f_bw: float, f_fw: float, f_u: float) -> float:
    """``kappa = 1 / (1/f_u + 1/(f_u + alpha))``: peak ``|v|`` per unit swing time.

    Parameters
    ----------
    f_bw, f_fw, f_u : float
        Friction coefficients and the actuator bound.

    Returns
    -------
    float
    """
    alpha = (f_fw + f_bw) / 2
    return 1.0 / (1.0 / f_u + 1.0 / (f_u + alpha))


def max_excursion(T: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """``kappa T^2 / 4``: no periodic gait with ``|f| <= f_u`` reaches a larger ``E(T)``."""
    return kappa(f_bw, f_fw, f_u) * T * T / 4


def v_max(L: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """``sqrt(kappa L)``: ``|v|`` never exceeds it on a periodic gait with ``E <= L``."""
    return math.sqrt(kappa(f_bw, f_fw, f_u) * L)


def speed_bound(L: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """Upper bound on ``V`` for every periodic gait with ``E(T) <= L`` (module docstring).

    Closed form (:func:`wormsym.optimize.symbolic.speed_bound`): with
    ``s1 = sqrt((1 - theta)/(1 + theta))``, ``theta = f_fw/alpha``,
    ``V <= sqrt(kappa L) (s1 + (pi/2 - 2 atan(s1) - 1 + s1) / theta)``.
    Independent of ``T``.
    """
    alpha = (f_fw + f_bw) / 2
    theta = f_fw / alpha
    s1 = math.sqrt((1 - theta) / (1 + theta))
    return v_max(L, f_bw, f_fw, f_u) * (s1 + (math.pi / 2 - 2 * math.atan(s1) - 1 + s1) / theta)


def speed_bound_period(T: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """``kappa' T / (2 (1 + rho)^2)`` with ``kappa' = (f_u^2 - f_fw^2)/(2 f_u)``.

    ``V`` of every periodic gait is at most this, whatever its excursion (module docstring).
    """
    rho = f_fw / f_bw
    return (f_u * f_u - f_fw * f_fw) / (2 * f_u) * T / (2 * (1 + rho) ** 2)


def speed_bound_all(T: float, L: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """The proved speed bound: ``min(speed_bound(L), speed_bound_period(T))``."""
    return min(speed_bound(L, f_bw, f_fw, f_u), speed_bound_period(T, f_bw, f_fw, f_u))


def energy_floor(T: float, f_fw: float) -> float:
    """``f_fw / T``: ``P_u`` of every periodic gait is at least this (``eqn_P_U``)."""
    return f_fw / T


def velocity_bound(T: float, L: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """``2 sqrt(kappa L) + f_bw T``: no block of a periodic gait with ``E <= L`` is faster.

    Proof: some block is not sliding forward at some time ``t*`` (else ``u' = -f_fw`` all
    period and ``u`` does not return); there ``u <= |v| <= sqrt(kappa L)`` (:func:`v_max`),
    and ``u' <= f_bw`` (every friction force is ``>= -f_bw``), so
    ``u <= sqrt(kappa L) + f_bw T`` all period. Likewise some block is not sliding backward
    at some time (else ``u' = f_bw`` all period), so ``u >= -sqrt(kappa L) - f_fw T``. Hence
    ``|x_i'| = |u +- v| <= 2 sqrt(kappa L) + f_bw T``.
    """
    return 2 * v_max(L, f_bw, f_fw, f_u) + f_bw * T
