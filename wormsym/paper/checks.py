"""Independent numerical checks of the optimal control, for the book and the tests.

:func:`lp_case2` discretises case 2 into ``n`` pieces of constant force and solves the
reduced problem of STEP 3 as a linear program (``scipy.optimize.linprog``, HiGHS). It uses
only the constraints (``G(t2 + Tmin)``, ``G(t2 + T2)``, ``F in [f_bw, f_u]``), not the
bang-bang solution it is compared with.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog


@dataclass(frozen=True)
class LPResult:
    """The discretised optimum: piece edges (local time), forces, objective value."""

    edges: np.ndarray
    F: np.ndarray
    J: float
    status: int


def _weights(edges: np.ndarray, a: float, b: float) -> np.ndarray:
    """``int_a^b G ds = sum_k F_k w_k`` for ``G(s) = sum_k F_k * clip(s - e_k, 0, dt_k)``."""
    e0, e1 = edges[:-1], edges[1:]
    lo, hi = np.maximum(a, e0), np.minimum(b, e1)
    inside = np.where(hi > lo, 0.5 * ((hi - e0) ** 2 - (lo - e0) ** 2), 0.0)
    after = np.where(b > np.maximum(a, e1), (e1 - e0) * (b - np.maximum(a, e1)), 0.0)
    return inside + after


def lp_case2(
    Tmin: float, T2: float, G_mid: float, G_end: float, f_bw: float, f_u: float, n: int = 300
) -> LPResult:
    """Minimise ``int_0^Tmin G - int_Tmin^T2 G`` over ``n`` constant pieces of ``F``.

    The grid is aligned with ``Tmin``; constraints ``G(Tmin) = G_mid``,
    ``G(T2) = G_end``, ``F in [f_bw, f_u]`` (STEP 3, ``eqn_G_internal``,
    ``eqn_G_bound_final``).
    """
    n1 = max(1, min(n - 1, round(n * Tmin / T2)))
    edges = np.concatenate([np.linspace(0, Tmin, n1 + 1), np.linspace(Tmin, T2, n - n1 + 1)[1:]])
    dt = np.diff(edges)
    A = np.zeros((2, n))
    A[0, :n1], A[1, n1:] = dt[:n1], dt[n1:]
    c = _weights(edges, 0.0, Tmin) - _weights(edges, Tmin, T2)
    res = linprog(c, A_eq=A, b_eq=[G_mid, G_end - G_mid], bounds=[(f_bw, f_u)] * n, method="highs")
    return LPResult(edges, res.x, float(res.fun), int(res.status))
