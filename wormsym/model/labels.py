"""Names of the conditions checked on inputs (no SymPy: shared by all layers)."""

import math
from decimal import Context, Decimal
from fractions import Fraction

#: the paper's label of each gait variable's bound
BOUND_LABEL = {
    "T1": "eqn_bound_final_T1 (with the v1 interval non-empty)",
    "u1": "eqn_bound_final_u",
    "v1": "eqn_bound_final_v (as derived; see the register)",
    "Tmin": "eqn_bound_final_Tmin",
}


def unattainable_message(L: object, E_min: object, E_max: object) -> str:
    """The error for ``E(T) = L`` out of reach (``--strict``); any real numbers."""
    return (
        f"E(T) = L cannot be met (eqn_excursion_compute_final_L): L = {show_number(L)}, "
        f"attainable interval [{show_number(E_min)}, {show_number(E_max)}] for these "
        "(T1, u1, v1, Tmin) with the optimal G"
    )


#: the quantities of the optimal G with E(T) = L (STEP 5): the values of a gait only where
#: L is attainable, ``E_min <= L <= E_max`` (eqn_excursion_compute_final_L); elsewhere the
#: formulas still evaluate, to numbers of no gait
NEED_ATTAINABLE_L: tuple[str, ...] = ("W_T", "P_u", "p_H", "p_I", "lambda_L", "P_u_over_floor")

#: how such a value is marked where L is not attainable
NO_GAIT = "no gait: L outside [E_min, E_max]"


def unattainable_warning(L: object, E_min: object, E_max: object) -> str:
    """The warning for an unattainable ``L`` (without ``--strict``); any real numbers."""
    return (
        f"L = {show_number(L)} is outside the attainable interval [E_min, E_max] = "
        f"[{show_number(E_min)}, {show_number(E_max)}] (eqn_excursion_compute_final_L): "
        f"no gait of this (T1, u1, v1, Tmin) has E(T) = L, so {', '.join(NEED_ATTAINABLE_L)} "
        "are values of no gait (--strict makes this an error)"
    )


#: a closed bound of STEP 4 (and ``E_min <= L <= E_max``) holds when violated by at most
#: this, relative to the larger magnitude of the two sides (a float input on a bound,
#: e.g. ``lo + 1.0 * (hi - lo)``, lands within rounding of it); the open bound
#: ``T1 < T1_hi`` and everything else is decided exactly. The one declared value: the
#: numeric evaluators (``wormsym.numeric.FEAS_REL``) and every export use it.
FEAS_REL = 1e-12

#: the condition of eta > 1
ETA_MESSAGE = (
    "f_u > f_bw (eta > 1) is needed: with f_u = f_bw the v1 interval of STEP 4 is empty "
    "for every T1 > 0 (it needs T1 <= T rho/(1+rho) (eta-1)/(eta+1) = 0), so no gait "
    "exists; eqn_bound_final_eta's eta >= 1 is necessary, not sufficient"
)


#: The conditions on the physical constants in the order they are checked, each
#: ``(left, relation, right, name)``; ``left relation right`` must hold, ``right`` a
#: parameter name or a number. One declared source for the numeric evaluators
#: (:mod:`wormsym.numeric`) and the exported JavaScript (the book's Explore page).
CONSTANT_RULES: tuple[tuple[str, str, str | int, str], ...] = (
    ("f_fw", ">", 0, "f_fw > 0"),
    ("f_bw", ">", 0, "f_bw > 0"),
    ("f_bw", ">=", "f_fw", "f_bw >= f_fw"),
    ("f_bw", "!=", "f_fw", "f_bw > f_fw (beta > 0)"),
    ("T", ">", 0, "T > 0"),
    ("L", ">", 0, "L > 0"),
    ("f_u", ">", "f_bw", ETA_MESSAGE),
)

#: The bounds of STEP 4 in the order they are checked, each ``(variable, parameters
#: needed, lower-bound formula or None (0), upper-bound formula, open interval)``; the
#: bound formulas are in the catalogue.
GAIT_BOUNDS: tuple[tuple[str, tuple[str, ...], str | None, str, bool], ...] = (
    ("T1", ("T", "f_bw", "f_fw", "f_u", "T1"), None, "T1_hi", True),
    ("u1", ("T", "f_bw", "f_fw", "f_u", "T1", "u1"), "u1_lo", "u1_hi", False),
    ("v1", ("f_bw", "f_fw", "f_u", "T", "T1", "u1", "v1"), "v1_lo", "v1_hi", False),
    ("Tmin", ("T", "f_bw", "f_fw", "f_u", "T1", "u1", "Tmin"), "Tmin_lo", "Tmin_hi", False),
)


def show_number(x: object, digits: int = 12) -> str:
    """The one formatter of numbers for text output and messages.

    Parameters
    ----------
    x : object
        An int, float, Fraction, SymPy Rational or numpy scalar; ``None``; anything else.
    digits : int
        Significant digits (Python's ``g`` format: ``0.1``, ``1.5e+20``).

    Returns
    -------
    str
        ``x`` to ``digits`` significant digits; a rational beyond the range of a double,
        or so small that it would round to 0, in the same form from its exact value
        (``1.5e+400``, ``2e-400``), never overflowing. ``None`` is ``"none"``; a bool, a
        string or any other object is its ``str``.
    """
    if x is None:
        return "none"
    if isinstance(x, bool | str):
        return str(x)
    try:
        f = float(x)  # type: ignore[arg-type]
    except OverflowError:
        f = math.inf
    except (TypeError, ValueError):
        return str(x)
    if math.isfinite(f) and (f != 0 or x == 0) or isinstance(x, float):
        return f"{f:.{digits}g}"
    q = Fraction(int(x.p), int(x.q)) if hasattr(x, "q") else Fraction(x)  # type: ignore[arg-type,union-attr]
    ctx = Context(prec=digits)
    return format(ctx.normalize(ctx.divide(Decimal(q.numerator), Decimal(q.denominator))), "g")
