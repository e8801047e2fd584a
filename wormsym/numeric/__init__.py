"""Fast, vectorised evaluators of every derived formula (numpy only, no SymPy).

The kernels are generated from the derivations into :mod:`wormsym.numeric.formulas`
and the public functions, one per formula with its parameters in its signature, into
:mod:`wormsym.numeric.evaluators` (``wormsym export --lang python --out
wormsym/numeric``; a test fails when either file is out of date); each validates its
inputs and guarantees its value (:mod:`wormsym.numeric.validate`). This module
re-exports them::

    from wormsym import numeric
    numeric.P_u(T=10, f_bw=1, f_fw=0.1, f_u=5, L=28, T1=T1_grid, u1=..., Tmin=...)

Every function takes keyword arguments named as the CLI options (``T, f_bw, f_fw,
f_u, L, T1, u1, v1, Tmin``; :data:`wormsym.model.params.GAIT_PARAMETERS`), broadcasts numpy
arrays, and needs the parameters its formula depends on (``ARGS[name]``); further
parameters may be given and are then validated too. Inputs are real numbers: floats,
ints, :class:`fractions.Fraction` (kept exact for the fallback below) or arrays of them;
``None``, bools, complex numbers and strings are rejected.

Accuracy: error-bounded float, exact fallback
---------------------------------------------
Several formulas are ill-conditioned as polynomials: near ``f_u = f_bw`` (``eta -> 1+``)
the polynomials of ``p_H``, ``p_I``, ``lambda_L``, ``tau1``, ``tau2`` cancel (the
earlier evaluators had ``p_H`` off by up to 5000x and ``tau2`` by 2300 %), and at a
bound of STEP 4 a quantity such as ``sigma_H`` is exactly zero. The loss near ``eta =
1`` is in the data, not in the form: the feasible ``Tmin`` interval ``[gamma, gamma
eta]`` shrinks like ``eta - 1``, so e.g. ``tau1``'s numerator ``G(t2+Tmin) - f_u Tmin``
is a difference of inputs that agree to ``eta - 1`` wherever the point is feasible, and
no expression in the float inputs keeps those digits (a rewriting around the gap ``f_u -
f_bw`` was tried: it settled no more entries of ``P_u``, ``E_min``, ``tau1`` at ``eta
- 1 = 1e-7`` and few more of ``p_H``). So the evaluators *detect* the loss and compute
such entries exactly: every formula has a generated companion ``NAME_bound`` that
returns, beside the float value, a rigorous bound on its rounding error (running error
analysis generated from the expression tree: ``gamma_k M`` for each polynomial, ``M``
the polynomial on absolute values; relative errors through products and quotients; the
input's own rounding counted). Where the bound does not guarantee a relative error of
``TOL = 1e-10``, or an input lies outside the exponent range in which no intermediate
product can overflow or underflow (``SAFE_EXPONENT``), the entry is recomputed in exact
rational arithmetic (``NAME_exact``, generated from the same expression, on
:class:`~fractions.Fraction` inputs) and rounded once. So every returned value is within
``1e-10`` (relative) of the exact value of the formula at the given inputs. The price:
at moderate ``eta`` the fast path guarantees nearly every entry, but near ``eta = 1``
(``eta - 1 = 1e-7``) every entry of ``P_u`` is computed exactly, about 1 ms each
(``bench/bench_numeric.py``, section 4).

The error model (stated in full in ``wormsym.export.languages.python_source``):
IEEE double precision, round to nearest, each operation of the generated code rounded
once (relative error at most ``u = 2**-53``), no overflow or underflow within
``SAFE_EXPONENT``, the bound doubled for its second-order terms and its own rounding.
On large arrays (from 4096 entries) the guarantee is decided in tiers, each of which
only passes entries that the per-entry bound would pass too. First ``NAME_coarse``: the
value and one scalar ``R`` such that every entry's bound is at most ``R |value|`` (the
bound with the inputs' largest magnitudes, and with the exact ``min``/``max`` over the
array of each quantity it divides by or multiplies with, put in where the bound is
monotone); ``fl(R) <= TOL (1 - 2**-30)``, which covers ``R``'s own rounding, guarantees
every entry at the price of a few reductions (on the bench grid of 10^6 points ``P_u``
costs about 1.2-1.3x the hand-written formula instead of about 4x). Otherwise the bound
with the inputs' largest magnitudes at each entry, then each entry's own running bound,
then the exact recomputation.

The bounds of STEP 4 are filtered the same way: an entry of a large grid that lies,
with both bounds' errors (from their ``R``) and the band's least width counted, inside
its interval needs one comparison per bound; the rest are decided as before.

Validation, in the order of STEP 4 (:data:`wormsym.model.labels.CONSTANT_RULES`,
:data:`wormsym.model.labels.GAIT_BOUNDS`, the rules that :mod:`wormsym.model.params` and
:func:`wormsym.derive.bounds.check_feasible` apply too): finite numbers; ``f_bw > f_fw > 0``,
``T > 0``, ``L > 0``, ``f_u > f_bw``; then ``0 < T1 < T1_hi``, ``u1``, ``v1``, ``Tmin`` in
their closed intervals, each as far as its parameters are given. Each comparison is
decided exactly (by the error-bounded float value where its error bound leaves no doubt, else
in exact arithmetic), with one scale-aware allowance: a closed bound (and
``E_min <= L <= E_max`` for :func:`L_attainable`) counts as met when missed by at most
``FEAS_REL = 1e-12`` relative to the larger magnitude of the two sides, because a float
input placed on a bound (``lo + 1.0 * (hi - lo)``) lands within rounding of it. So the
float path and :func:`wormsym.derive.bounds.check_feasible` agree on every point except those
within that band outside a closed bound, which only the float path accepts; a point
exactly on a bound (rational inputs) is feasible in both.

``invalid="raise"`` (default) raises :class:`~wormsym.model.params.ParameterError` naming
every violated condition in one line (the rules of the constants only, where one fails:
the bounds of STEP 4 are formulas of valid constants); ``invalid="nan"`` returns NaN where
a condition fails (or an input entry is NaN/infinite), i.e. exactly where
:func:`violations` is true. A value that exists but does not fit in a float, or a formula
that divides by zero at the point, is a :class:`~wormsym.model.params.ParameterError`
naming the quantity in both modes (it is no violated condition, so a NaN there would be
one that :func:`violations` cannot explain).
No floating-point warning reaches the caller.

:func:`ranges` gives, at one point, the admissible interval of each free parameter
(``T1, u1, v1, Tmin, L``) with the others at their values, exactly (the bounds are rational
in the inputs): ``wormsym evaluate --ranges``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from fractions import Fraction

import numpy as np

from wormsym.model.params import evaluate_formulas
from wormsym.numeric import evaluators as _evaluators
from wormsym.numeric import formulas as _gen
from wormsym.numeric.evaluators import *  # noqa: F403 (one function per formula; __all__)
from wormsym.numeric.validate import (
    ARGS,
    FEAS_REL,
    FREE,
    LABELS,
    NAMES,
    PARAMS,
    TOL,
    ParameterRange,
    _attainable,
    _check,
    _finish,
    _Inputs,
    _mode,
    _value,
    ranges,
    violations,
)


def L_attainable(*, invalid: str = "raise", **kwargs) -> np.ndarray:
    """``E_min <= L <= E_max``: whether ``E(T) = L`` can be met (needs all parameters).

    Decided exactly (a point with ``L`` exactly ``E_max`` is attainable); ``False`` where
    a condition fails with ``invalid="nan"``.
    """
    missing = [k for k in PARAMS if k not in kwargs]
    if missing:
        raise TypeError(f"L_attainable() needs {', '.join(missing)}")
    raise_ = _mode(invalid)
    inp = _Inputs(kwargs, nan_ok=not raise_)
    inp.bad = _check(inp, raise_=raise_)
    out = _attainable(inp)
    return out[()] if out.ndim == 0 else out


def evaluate_all(*, invalid: str = "raise", **kwargs) -> dict[str, np.ndarray]:
    """Every formula (the keys of ``wormsym evaluate --json``) at the given parameters.

    The inputs are validated once; ``L_attainable`` is included.
    """
    raise_ = _mode(invalid)
    missing = [k for k in PARAMS if k not in kwargs]
    if missing:
        raise TypeError(f"evaluate_all() needs {', '.join(missing)}")
    inp = _Inputs(kwargs, nan_ok=not raise_)
    inp.bad = _check(inp, raise_=raise_)
    out = {n: _finish(_value(n, inp, raise_), inp.bad) for n in NAMES}
    att = _attainable(inp)
    out["L_attainable"] = att[()] if att.ndim == 0 else att
    return out


def evaluate_point(**kwargs) -> dict[str, float | bool]:
    """:func:`evaluate_all` at one point, as plain floats (and a bool ``L_attainable``)."""
    return {
        k: (bool(v) if k == "L_attainable" else float(v)) for k, v in evaluate_all(**kwargs).items()
    }


#: ``name -> function(**{"_" + parameter: Fraction})``: an exact evaluator per formula
ExactFunctions = Mapping[str, Callable[..., object]]


def _exact_functions() -> dict[str, Callable[..., object]]:
    """The generated ``NAME_exact`` evaluators, called with ``_``-prefixed keywords."""

    def wrap(fn: Callable[..., object], args: tuple[str, ...]) -> Callable[..., object]:
        return lambda **kw: fn(*(kw["_" + a] for a in args))

    return {name: wrap(getattr(_gen, name + "_exact"), a) for name, a in _gen.ARGS.items()}


def evaluate_exact(
    params: Mapping[str, int | float | Fraction],
    check: bool = True,
    strict: bool = False,
    functions: ExactFunctions | None = None,
) -> dict[str, Fraction | bool]:
    """Every formula at one point in exact rational arithmetic (no SymPy, milliseconds).

    Inputs are taken at their exact values (a float at its binary value), so each result
    is the exact value of the derived formula; ``wormsym evaluate --exact`` and ``wormsym
    simulate`` run here (:func:`wormsym.export.exact.evaluate` computes the same from the
    derivation, the independent check).

    Parameters
    ----------
    params : Mapping
        ``{parameter name: int, float or Fraction}`` for all nine parameters.
    check : bool, default True
        Check the existence conditions of STEP 4 first, exactly
        (:func:`wormsym.model.params.check_point`, as
        :func:`wormsym.derive.bounds.check_feasible`); an infeasible point raises
        :class:`~wormsym.model.params.ParameterError` naming the violated bound.
    strict : bool, default False
        Also raise if ``L`` is outside the attainable interval ``[E_min, E_max]``.
    functions : Mapping, optional
        ``name -> function(**{"_" + parameter: Fraction})`` for every formula; default
        the generated ``NAME_exact`` evaluators of :mod:`wormsym.numeric.formulas`.

    Returns
    -------
    dict
        ``name -> Fraction`` for every formula, and ``L_attainable`` (a bool).

    Raises
    ------
    ParameterError
        An infeasible point (with ``check``), a formula dividing by zero, or (with
        ``strict``) an unattainable ``L``.
    """
    fns = _exact_functions() if functions is None else functions
    return evaluate_formulas(params, fns, check, strict)


__all__ = [
    "ARGS",
    "LABELS",
    "NAMES",
    "PARAMS",
    "TOL",
    "FEAS_REL",
    "FREE",
    "L_attainable",
    "ParameterRange",
    "evaluate_all",
    "evaluate_exact",
    "evaluate_point",
    "ranges",
    "violations",
    *_evaluators.__all__,  # one function per formula, in the generated order
]
