"""The catalogue of exported formulas: name, SymPy expression, paper label, meaning.

One list, used by exact evaluation (:mod:`wormsym.export.exact`), the generated numeric
evaluators (:mod:`wormsym.numeric`) and every export language
(:mod:`wormsym.export.languages`). Expressions are in the primary symbols
``T, f_bw, f_fw, f_u, L, T1, u1, v1, Tmin`` with ``t1 = 0``; ``Formula.code`` is the form
every language prints (:func:`compact`, in the parameters' code names).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from wormsym.derive import boundary, bounds, excursion, gait, optimal, performance
from wormsym.model.symbols import CODE_NAME, PARAMETERS, T1, T, Tmin

#: each primary symbol -> the real symbol of its code name (``T1``, ``f_bw``, ...)
CODE_SYMBOL = {s: sp.Symbol(CODE_NAME[s], real=True) for s in PARAMETERS}

#: the variables a sweep varies, outermost first in the Horner scheme
_SWEEP = ("Tmin", "T1", "u1", "v1", "L")


def _horner(expr: sp.Expr, gens: list[sp.Symbol]) -> sp.Expr:
    """Nested Horner form in ``gens``; innermost coefficients factored."""
    expr = sp.expand(expr)
    gens = [g for g in gens if expr.has(g)]
    if not gens:
        return sp.factor(expr)
    x, rest = gens[0], gens[1:]
    out = sp.Integer(0)
    for c in sp.Poly(expr, x).all_coeffs():
        out = out * x + _horner(c, rest)
    return out


def zero_lhs(cond: sp.Basic) -> sp.Expr:
    """``a - b`` of a condition ``Eq(a, b)`` (the only conditions the catalogue uses)."""
    if not isinstance(cond, sp.Equality):
        raise NotImplementedError(f"only Eq(...) conditions are exported, got {cond}")
    return cond.lhs - cond.rhs


def compact(expr: sp.Expr) -> sp.Expr:
    """Rewrite an expression for fast numeric code.

    ``numerator/denominator``, each in Horner form in the sweep variables
    ``Tmin, T1, u1, v1, L`` with factored constant coefficients, so that with
    common-subexpression elimination the constant parts are computed once.
    """
    expr = sp.sympify(expr)
    if isinstance(expr, sp.Min | sp.Max):
        return expr.func(*(compact(a) for a in expr.args))
    if isinstance(expr, sp.Piecewise):  # a guard (band_guard): compact each part
        return sp.Piecewise(
            *(
                (compact(e), c if c is sp.true else sp.Eq(compact(zero_lhs(c)), 0))
                for e, c in expr.args
            )
        )
    gens = [sp.Symbol(n, real=True) for n in _SWEEP]
    num, den = sp.fraction(sp.cancel(sp.together(expr)))
    return _horner(num, gens) / _horner(den, gens)


@cache  # every language prints the same compacted expression (~0.1-0.3 s each)
def _compact_code(expr: sp.Expr) -> sp.Expr:
    return compact(expr.xreplace(CODE_SYMBOL))


@dataclass(frozen=True)
class Formula:
    """One exported result.

    Attributes
    ----------
    name : str
        The key (as in ``wormsym evaluate --json``).
    expr : sympy.Expr
        The derived expression.
    label : str
        The paper's label (or ``unlabelled:...``) it belongs to.
    doc : str
        What it is.
    """

    name: str
    expr: sp.Expr
    label: str
    doc: str

    @property
    def args(self) -> tuple[sp.Symbol, ...]:
        """The parameters the formula depends on, in the CLI order."""
        free = sp.sympify(self.expr).free_symbols
        return tuple(s for s in PARAMETERS if s in free)

    @property
    def code(self) -> sp.Expr:
        """What every language prints, the compacted expression in the code names.

        It is :func:`compact` of the formula.
        """
        return _compact_code(sp.sympify(self.expr))

    @property
    def code_args(self) -> list[sp.Symbol]:
        """The code-name symbols of :attr:`args`."""
        return [CODE_SYMBOL[s] for s in self.args]

    @property
    def arg_names(self) -> list[str]:
        """The code names of :attr:`args` (``T, f_bw, ...``: the CLI options)."""
        return [CODE_NAME[s] for s in self.args]


def band_width(at: optimal.AttainableResult) -> sp.Expr:
    """The polynomial ``Q = (E_max - E_min) (f_bw + f_fw)(f_bw - f_u)``.

    ``E_max - E_min = 2 (f_u - f_bw) D`` with ``D = sigma_H (T1 - sigma_H) + sigma_I (T3 -
    sigma_I)``, so ``Q = -2 (f_bw + f_fw)(f_u - f_bw)^2 D`` (``tests/export/test_catalog.py``).
    On the feasible set each term of ``D`` is ``>= 0``, so ``Q = 0`` exactly when each
    ``f_u`` arc of H and I is empty or fills its piece: the attainable band is one value.
    """
    num, _den = sp.fraction(sp.cancel(sp.together(at.E_max - at.E_min)))
    return sp.expand(num)


def band_guard(expr: sp.Expr, at: optimal.AttainableResult) -> sp.Expr:
    """``expr`` where the band ``[E_min, E_max]`` has width, ``0`` where it is one value.

    ``lambda_L``, ``p_H`` and ``p_I`` divide by ``E_max - E_min``; where it is zero
    (``sigma_H`` in ``{0, T1}`` and ``sigma_I`` in ``{0, T3}``) the quotient is ``0/0``
    but no choice matters: ``p_H = lambda (T1 - sigma_H)`` and ``p_I = (1 - lambda)(T3 -
    sigma_I)`` with ``T1 - sigma_H = 0`` or ``sigma_H = 0`` (an empty arc, any start),
    and likewise for I, give the same force for every ``lambda``, whose excursion is
    ``E_min = E_max``. The defined choice there: ``lambda_L = 0`` and both arcs at the
    start of their piece (``p_H = p_I = 0``). This guard is in the catalogue, so the
    exact (:mod:`wormsym.export.exact`), float (:mod:`wormsym.numeric`) and exported
    evaluators all take it.
    """
    return sp.Piecewise((sp.Integer(0), sp.Eq(band_width(at), 0)), (expr, True))


@cache
def catalog() -> tuple[Formula, ...]:
    """All exported formulas, in the paper's order."""
    g, b, e = gait.derive(), boundary.derive(), excursion.derive()
    pf, op = performance.derive(), optimal.derive()
    at, p2 = optimal.attainable(), optimal.problem2()
    bx = bounds.bound_exprs()  # the bounds of STEP 4, by their names in labels.GAIT_BOUNDS
    Tmin_lo, Tmin_hi = bx["Tmin_lo"], bx["Tmin_hi"]
    p_H, p_I, lam = (band_guard(x, at) for x in (at.p_H, at.p_I, at.lam))
    rows = [
        ("T2", g.T2, "eqn_T2", "duration of case 2 (and 5)"),
        ("T3", g.T3, "eqn_T3", "duration of case 3 (and 6)"),
        ("c1", b.c1, "eqn_H_bound_final", "constant of H(t1+T1) = -f_bw T1 + c1"),
        ("c2", b.c2, "eqn_G_bound_final", "constant of G(t2+T2) = 2 beta T1 + c2"),
        ("c3", b.c3, "eqn_I_bound_final", "constant of I(t3+T3) = -f_bw T1 + c3"),
        ("H_end", b.H_end, "eqn_H_bound_final", "H(t1+T1) = int of F over case 1"),
        ("G_end", b.G_end, "eqn_G_bound_final", "G(t2+T2) = int of F over case 2"),
        ("G_mid", b.G_mid, "eqn_G_internal", "G(t2+Tmin): the internal point"),
        ("I_end", b.I_end, "eqn_I_bound_final", "I(t3+T3) = int of F over case 3"),
        ("h", e.h, "eqn_excursion_compute_final", "h(T1, u1, v1, Tmin) of E(T)"),
        ("X", pf.X, "eqn_V_final", "distance of the centre of mass in one period"),
        ("V", pf.V, "eqn_V_final", "average velocity"),
        ("W1_const", pf.W1_const, "eqn_work", "integral-free part of W1"),
        ("W2_const", pf.W2_const, "eqn_work", "W2 (it has no integral part)"),
        ("W3_const", pf.W3_const, "eqn_work", "integral-free part of W3"),
        ("W_const", pf.W_const, "eqn_work_final_L", "W_const(T1, T, u1, v1)"),
        ("tau1", op.tau1, "unlabelled:tau1", "length of the first f_bw arc of the optimal G"),
        ("tau2", op.tau2, "unlabelled:tau2", "length of the f_u arc after t2 + Tmin"),
        ("W_T", op.W_T, "eqn_work_final_L", "W_{T,T1} for the optimal G with E(T) = L"),
        ("P_u", op.P_u, "eqn_P_U", "power per unit distance, optimal G, E(T) = L"),
        ("t_dmin", T1 + Tmin, "eqn_excursion_compute", "time of minimum d (t1 = 0)"),
        ("t_dmax", T1 + Tmin + T / 2, "eqn_excursion_compute", "time of maximum d (t1 = 0)"),
        ("E_min", at.E_min, "eqn_excursion_compute_final_L", "least E(T) with admissible H, I"),
        ("E_max", at.E_max, "eqn_excursion_compute_final_L", "largest E(T) with admissible H, I"),
        ("sigma_H", at.sigma_H, "eqn_excursion_compute_final_L", "length of the f_u arc of H"),
        ("sigma_I", at.sigma_I, "eqn_excursion_compute_final_L", "length of the f_u arc of I"),
        ("p_H", p_H, "eqn_excursion_compute_final_L", "start of the f_u arc of H for E = L"),
        ("p_I", p_I, "eqn_excursion_compute_final_L", "start of the f_u arc of I for E = L"),
        (
            "lambda_L",
            lam,
            "eqn_excursion_compute_final_L",
            "position in [0, 1] of E = L between E_min (0) and E_max (1)",
        ),
        ("V_max", p2.V_max, "unlabelled:problem2_V", "largest V over all feasible gaits"),
        ("P_u_floor", p2.P_u_floor, "eqn_P_U", "friction floor of P_u (any periodic gait)"),
        ("T1_hi", bx["T1_hi"], "eqn_bound_final_T1", "upper end of the T1 interval"),
        ("u1_lo", bx["u1_lo"], "eqn_bound_final_u", "lower bound of u1"),
        ("u1_hi", bx["u1_hi"], "eqn_bound_final_u", "upper bound of u1"),
        ("v1_lo", bx["v1_lo"], "eqn_bound_final_v", "lower bound of v1"),
        ("v1_hi", bx["v1_hi"], "eqn_bound_final_v", "upper bound of v1"),
        ("Tmin_lo", Tmin_lo, "eqn_bound_final_Tmin", "lower bound of Tmin"),
        ("Tmin_hi", Tmin_hi, "eqn_bound_final_Tmin", "upper bound of Tmin"),
        (
            "Tmin_opt",
            sp.Min(sp.Max(op.Tmin_vertex, Tmin_lo), Tmin_hi),
            "unlabelled:STEP5_quadratic",
            "vertex of P_u(Tmin) clipped to the Tmin bounds",
        ),
        ("P_u_over_floor", sp.cancel(op.P_u / p2.P_u_floor), "eqn_P_U", "P_u / P_u_floor"),
    ]
    # STEP 5: the quadratics in Tmin, coefficient by coefficient
    for key, expr, label, what in (
        ("P_u", op.P_u, "unlabelled:STEP5_quadratic", "P_u"),
        ("E_min", at.E_min, "eqn_excursion_compute_final_L", "E_min"),
        ("E_max", at.E_max, "eqn_excursion_compute_final_L", "E_max"),
    ):
        coeffs = sp.Poly(sp.expand(sp.cancel(expr)), Tmin).all_coeffs()
        assert len(coeffs) == 3
        for c, power in zip(coeffs, ("a", "b", "c"), strict=True):
            rows.append(
                (
                    f"{key}_{power}",
                    sp.factor(c),
                    label,
                    f"coefficient {power} of {what} = a Tmin^2 + b Tmin + c",
                )
            )
    return tuple(Formula(n, sp.sympify(x), lab, d) for n, x, lab, d in rows)
