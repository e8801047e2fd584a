"""The paper's worked example (Fig. 2), solved from the derived gait conditions.

The paper plots a periodic orbit for ``|f| = 5`` constant, ``(v, u, d)(t1) = (-3, 1,
10)`` and ``rho = 0.5`` without giving ``f_bw`` or ``T``. With a constant force, each
of ``H, G, I`` is ``F`` times its interval, so the three boundary conditions of
STEP 1 are three equations; :func:`figure2_conditions` solves them.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from wormsym.derive import boundary, gait
from wormsym.model.symbols import T1, T2, T3, T, f_bw, f_fw, u1, v1


@dataclass(frozen=True)
class Fig2Result:
    """What the constant-force conditions say about the paper's example.

    Attributes
    ----------
    residual : sympy.Expr
        With ``u1 = 1, v1 = -3, F = 5, f_fw = f_bw/2``: the third condition after
        solving the first two for ``T1, T``, as a function of ``f_bw``. An orbit
        exists iff it vanishes for some ``f_bw > 0``.
    positive_roots : list
        Its roots with ``f_bw > 0`` (none: only the frictionless ``f_bw = 0``).
    family : dict
        ``{T1, T, v1}`` as functions of ``f_bw`` with ``u1 = 1``: the orbits that do
        exist (``v1 -> -3`` as ``f_bw -> 0``).
    """

    residual: sp.Expr
    positive_roots: list
    family: dict


@cache
def figure2_conditions(F: int = 5, u_1: int = 1, v_1: int = -3, rho: str = "1/2") -> Fig2Result:
    """Solve the constant-force gait conditions for the paper's Fig. 2 example."""
    b = boundary.derive()
    dur = gait.durations()
    x = sp.Symbol("f_bw", positive=True)
    base = {f_fw: sp.Rational(rho) * x, f_bw: x}
    eqs = [
        sp.Eq(b.H_end, F * T1),
        sp.Eq(b.G_end, F * dur[T2]),
        sp.Eq(b.I_end, F * dur[T3]),
    ]
    fixed = [e.subs(base).subs({u1: u_1, v1: v_1}) for e in eqs]
    s12 = sp.solve(fixed[:2], [T1, T], dict=True)[0]
    res = sp.factor(sp.together((fixed[2].lhs - fixed[2].rhs).subs(s12)))
    num = sp.numer(sp.together(res))
    roots = [r for r in sp.solve(num, x) if r.is_positive]
    fam = sp.solve([e.subs(base).subs(u1, u_1) for e in eqs], [T1, T, v1], dict=True)[0]
    family = {str(k): sp.factor(vv) for k, vv in fam.items()}
    return Fig2Result(residual=res, positive_roots=roots, family=family)
