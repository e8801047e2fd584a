"""Exact evaluation of the derived formulas at one parameter point.

Inputs are converted to exact rationals (a float is taken at its exact binary
value), so every result of ``wormsym evaluate --exact`` is the exact value of the derived
formula, rounded only when printed. ``wormsym evaluate --exact`` runs the exact rational
evaluators generated from the derivation into :mod:`wormsym.numeric.formulas`
(``NAME_exact``, ``wormsym.numeric.evaluate_exact``), so a fresh process evaluates in
milliseconds without deriving anything. This module is the generator's side and reads
none of its output: :func:`evaluate` and :func:`value` run the derivations once per
process (cached; about 30 s); each catalogue expression is then printed, as it is derived
(no ``cancel``, Horner form or common subexpressions, unlike the generated evaluators),
into Python arithmetic on :class:`~fractions.Fraction` and compiled once: the independent
check of the generated code (``tests/export/test_exact.py``). The generated float evaluators
are the fast path for sweeps.
"""

from __future__ import annotations

from fractions import Fraction
from functools import cache

import sympy as sp
from sympy.printing.str import StrPrinter

from wormsym.derive import gait
from wormsym.export.catalog import catalog
from wormsym.model.params import GaitParameters, evaluate_formulas
from wormsym.model.symbols import CODE_NAME, T3

#: CLI/API name -> primary symbol
SYMBOL_OF = {name: s for s, name in CODE_NAME.items()}


def to_rational(x: int | float | Fraction) -> sp.Rational:
    """An exact SymPy rational for an int, a Fraction or a (finite) float."""
    if isinstance(x, Fraction):
        return sp.Rational(x.numerator, x.denominator)
    if isinstance(x, int):
        return sp.Integer(x)
    n, d = float(x).as_integer_ratio()
    return sp.Rational(n, d)


def exact_values(p: GaitParameters) -> dict[sp.Symbol, sp.Rational]:
    """``{symbol: Rational}`` for every parameter of ``p``."""
    return {SYMBOL_OF[k]: to_rational(val) for k, val in p.as_dict().items()}


class FractionPrinter(StrPrinter):
    """Python source in exact rational arithmetic on ``Fraction`` inputs.

    Rationals become ``_F(p, q)``, ``Min``/``Max`` the built-ins, a ``Piecewise`` (the
    guard :func:`wormsym.export.catalog.band_guard`) a conditional expression that
    evaluates only the branch taken; only integer powers.
    """

    def _print_Piecewise(self, expr):  # noqa: N802
        out = None
        for val, cond in reversed(expr.args):
            v = self._print(val)
            out = v if cond is sp.true else f"({v} if {self._print(cond)} else {out})"
        if out is None or expr.args[-1][1] is not sp.true:
            raise NotImplementedError(f"a Piecewise without a final True branch: {expr}")
        return out

    def _print_Equality(self, expr):  # noqa: N802
        return f"({self._print(expr.lhs)}) == ({self._print(expr.rhs)})"

    def _print_Rational(self, expr):  # noqa: N802
        return str(expr.p) if expr.q == 1 else f"_F({expr.p}, {expr.q})"

    def _print_Integer(self, expr):  # noqa: N802
        return str(expr.p)

    def _print_Pow(self, expr):  # noqa: N802
        b, n = expr.base, expr.exp
        if not n.is_Integer:
            raise NotImplementedError(f"non-integer power {expr}")
        base = self.parenthesize(b, 1000)
        return f"{base}**{n}" if n > 0 else f"1/{base}**{-n}"

    def _print_Min(self, expr):  # noqa: N802
        return "min(" + ", ".join(self._print(a) for a in expr.args) + ")"

    def _print_Max(self, expr):  # noqa: N802
        return "max(" + ", ".join(self._print(a) for a in expr.args) + ")"


@cache
def _compiled() -> dict[str, object]:
    """``name -> function(**Fractions)`` for every formula (printed, compiled once)."""
    pr = FractionPrinter()
    names = {s: sp.Symbol("_" + CODE_NAME[s]) for s in SYMBOL_OF.values()}
    out = {}
    for name, expr in formulas().items():
        e = sp.sympify(expr).xreplace(names)
        args = ", ".join(str(names[s]) for s in SYMBOL_OF.values())
        env: dict[str, object] = {"_F": Fraction}
        exec(f"def f({args}):\n    return {pr.doprint(e)}\n", env)  # noqa: S102 (our printer)
        out[name] = env["f"]
    return out


def value(name: str, params: dict[str, Fraction | int]) -> Fraction:
    """One catalogue formula in exact arithmetic (no feasibility check).

    Parameters
    ----------
    name : str
        A catalogue name (``T1_hi``, ``P_u``, ...).
    params : dict
        ``{parameter name: exact number}``; all nine parameters (unused ones may be 0).

    Raises
    ------
    ZeroDivisionError
        Where the formula divides by zero.
    """
    fn = _compiled()[name]
    return Fraction(fn(**{"_" + k: Fraction(v) for k, v in params.items()}))  # type: ignore[operator]


def formulas() -> dict[str, sp.Expr]:
    """Every quantity that ``wormsym evaluate`` reports, as a SymPy expression.

    The catalogue :func:`wormsym.export.catalog.catalog` (names, paper labels, meanings),
    plus ``_T3`` (private: ``T3`` with the derived durations inserted).
    """
    out = {f.name: f.expr for f in catalog()}
    out["_T3"] = gait.durations()[T3]
    return out


def evaluate(
    p: GaitParameters, check: bool = True, strict: bool = False
) -> dict[str, Fraction | bool]:
    """Evaluate every derived quantity exactly at ``p``, from the derivation itself.

    The catalogue expressions as derived, printed and compiled here (the derivations run
    once per process, about 30 s): the independent check of the generated exact
    evaluators, ``wormsym.numeric.evaluate_exact``, which ``wormsym evaluate --exact``
    and ``wormsym simulate`` use (milliseconds, no SymPy). Both are exact; they agree
    wherever both are defined (``tests/export/test_exact.py``). The rules (the check,
    ``L_attainable``, ``strict``) are :func:`wormsym.model.params.evaluate_formulas`.

    Parameters
    ----------
    p : GaitParameters
        The parameter point.
    check : bool, default True
        Check the existence conditions of STEP 4 first
        (:func:`wormsym.derive.bounds.check_feasible`); an infeasible point raises
        :class:`~wormsym.model.params.ParameterError` naming the violated bound.
    strict : bool, default False
        Also raise if ``L`` is outside the attainable interval ``[E_min, E_max]``.

    Returns
    -------
    dict
        ``name -> Fraction`` for every formula of the catalogue, and ``L_attainable``
        (a bool: ``E_min <= L <= E_max``).
    """
    return evaluate_formulas(p.as_dict(), _compiled(), check, strict)
