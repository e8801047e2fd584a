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

*Speed bound with whole swings* (:func:`speed_bound_swings`). Step (i) above spreads the
time with ``|v| > h`` over a real number of swings. The swings are whole: each lobe (a
maximal interval where ``v`` keeps its sign; ``d`` moves monotonically on it, by at most
``L``) on which ``|v|`` exceeds ``h`` holds ``|v| > h`` for a time
``delta <= X(h) = (L - h^2/kappa) / (2 h)`` and lasts at least ``delta + c(h)``,
``c(h) = h/kappa`` (its rise from 0 to ``h`` and fall back, disjoint from that time). With
``n`` such lobes, ``meas{|v| > h} <= min(n X, T - n c)``, hence
``meas{|v| > h} <= M(h) = max over integers n >= 0 of min(n X(h), T - n c(h))``. The real
maximum over ``n`` is ``T phi(h)``, so ``M <= T phi`` and this bound is never above
:func:`speed_bound`. Step (ii) gives ``V <= (1/T) int_0^{sqrt(kappa L)} min(T, M(h)/theta) dh``.
For each ``n``, ``min(n X, T - n c)`` does not increase with ``h`` (``X`` falls, ``c`` rises),
so the integrand does not increase either: its left Riemann sum is an upper bound, and the
function returns that sum (with ``n_grid`` cells; the right sum, a lower estimate of the
integral, is within ``T sqrt(kappa L) / n_grid`` of it). It increases with ``L``, so it also
bounds ``E <= L``.

*Impulse identity* (:func:`impulse_mean`). Let ``rho = u' + f_fw`` (``>= 0``: every friction
force is ``<= f_fw``; ``rho = 0`` while both blocks slide forward, ``rho <= alpha`` while
``u > 0``). Over a period, ``int rho dt = f_fw T`` (momentum) and, from ``(u^2)' = 2 u u'``,
``int u rho dt = f_fw int u dt``: the speed is the impulse-weighted mean of ``u``,
``V = int u rho dt / (f_fw T)`` (more generally ``int g(u) rho = f_fw int g(u)`` for every
``g``). The impulse is delivered only where a block does not slide forward, and there
``|v| >= u``: a fast gait must take its impulse at high ``u``, with ``|v|`` as high.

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
    "speed_bound_swings",
    "impulse_mean",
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


def speed_bound_swings(
    T: float, L: float, f_bw: float, f_fw: float, f_u: float, n_grid: int = 1 << 15
) -> float:
    """Upper bound on ``V`` for every periodic gait with ``E(T) <= L``, its swings whole.

    The layer-cake bound with an integer number of swings per period (module docstring):
    ``(1/T) int_0^{sqrt(kappa L)} min(T, M(h)/theta) dh`` with
    ``M(h) = max_n min(n X(h), T - n h/kappa)``, ``X(h) = (L - h^2/kappa)/(2 h)``, returned as
    the left Riemann sum of its non-increasing integrand on ``n_grid`` cells (an upper bound).

    Parameters
    ----------
    T, L : float
        Period and excursion bound.
    f_bw, f_fw, f_u : float
        Friction coefficients and the actuator bound.
    n_grid : int
        Cells of the Riemann sum; the sum exceeds the integral by at most
        ``T sqrt(kappa L) / n_grid / T``.

    Returns
    -------
    float
        Never above :func:`speed_bound` (the real-``n`` relaxation).
    """
    import numpy as np

    k = kappa(f_bw, f_fw, f_u)
    theta = f_fw / ((f_fw + f_bw) / 2)
    hm = math.sqrt(k * L)
    h = np.arange(n_grid) * (hm / n_grid)  # left ends of the cells
    hs = np.where(h > 0, h, 1.0)
    X = (L - h * h / k) / (2 * hs)  # (h = 0 is set apart below)
    c = h / k
    n_star = 2 * T * h / (L + h * h / k)  # the real maximiser T / (X + c)
    best = np.zeros_like(h)
    for n in (np.floor(n_star), np.floor(n_star) + 1):
        n = np.maximum(n, 1.0)
        best = np.maximum(best, np.minimum(n * X, T - n * c))
    best = np.where(h == 0, T, best)  # M(0) = T (a lobe of any length)
    integrand = np.minimum(T, np.maximum(best, 0.0) / theta)
    value = float(integrand.sum() * (hm / n_grid) / T)
    return min(value, speed_bound(L, f_bw, f_fw, f_u))


def speed_bound_all(T: float, L: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """The proved speed bound: the least of the three speed bounds.

    :func:`speed_bound`, :func:`speed_bound_swings` and :func:`speed_bound_period`.
    """
    return min(
        speed_bound(L, f_bw, f_fw, f_u),
        speed_bound_swings(T, L, f_bw, f_fw, f_u),
        speed_bound_period(T, f_bw, f_fw, f_u),
    )


def impulse_mean(t0, t1, u0, u1, f_fw: float) -> tuple[float, float]:
    """``(int rho dt, int u rho dt / (f_fw T))`` of a motion whose ``u`` is linear on pieces.

    ``rho = u' + f_fw`` (module docstring, *impulse identity*): on a periodic motion the
    first is ``f_fw T`` and the second is the mean speed ``V``.

    Parameters
    ----------
    t0, t1 : array_like
        Start and end of each piece (``u`` linear on each: piecewise-constant forces).
    u0, u1 : array_like
        ``u = (x1' + x2')/2`` at the start and the end of each piece.
    f_fw : float
        Forward friction.

    Returns
    -------
    tuple of float
    """
    import numpy as np

    t0, t1, u0, u1 = (np.asarray(a, dtype=float) for a in (t0, t1, u0, u1))
    dt = t1 - t0
    keep = dt > 0
    rho = (u1[keep] - u0[keep]) / dt[keep] + f_fw
    total = float(np.sum(rho * dt[keep]))
    T = float(np.sum(dt))
    weighted = float(np.sum(rho * (u0[keep] + u1[keep]) / 2 * dt[keep]))
    return total, weighted / (f_fw * T)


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
