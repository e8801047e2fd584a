"""Fast, vectorised evaluators of every derived formula (numpy only, no SymPy).

The functions are generated from the derivations into :mod:`wormsym.numeric.formulas`
(``wormsym export --lang python --out wormsym/numeric``; a test fails when that file
is out of date). This module wraps each with input validation::

    from wormsym import numeric
    numeric.P_u(T=10, f_bw=1, f_fw=0.1, f_u=5, L=28, T1=T1_grid, u1=..., Tmin=...)

Every function takes keyword arguments named as the CLI options (``T, f_bw, f_fw,
f_u, L, T1, u1, v1, Tmin``), broadcasts numpy arrays, and needs the parameters its
formula depends on (``ARGS[name]``); further parameters may be given and are then
validated too. Validation, in the order of STEP 4: finite numbers; ``f_bw > f_fw > 0``,
``f_u > f_bw``, ``T > 0``, ``L > 0``; then ``0 < T1 < T1_hi``, ``u1`` in its interval,
``v1`` in its interval, ``Tmin`` in its interval, each as far as its parameters are
given (closed bounds get a relative slack of ``1e-12`` for round-off).

``invalid="raise"`` (default) raises :class:`~wormsym.params.ParameterError` naming the
first violated condition; ``invalid="nan"`` returns NaN where a condition fails.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..labels import BOUND_LABEL, CONSTANT_RULES, ETA_MESSAGE, GAIT_BOUNDS
from ..params import ParameterError
from . import formulas as _gen

PARAMS = ("T", "f_bw", "f_fw", "f_u", "L", "T1", "u1", "v1", "Tmin")
ARGS: dict[str, tuple[str, ...]] = dict(_gen.ARGS)
LABELS: dict[str, str] = dict(_gen.LABELS)
NAMES: tuple[str, ...] = tuple(_gen.ARGS)
SLACK = 1e-12


def _arrays(kwargs: dict) -> dict[str, np.ndarray]:
    out = {}
    for k, val in kwargs.items():
        if k not in PARAMS:
            raise TypeError(f"unknown parameter {k!r}; parameters are {', '.join(PARAMS)}")
        try:
            a = np.asarray(val, dtype=float)
        except (TypeError, ValueError):
            raise ParameterError(f"{k} must be a number or an array of numbers") from None
        if not np.all(np.isfinite(a)):
            n = int(np.sum(~np.isfinite(a)))
            raise ParameterError(f"{k} must be finite ({n} non-finite value(s))")
        out[k] = a
    return out


def _describe(mask: np.ndarray, values: dict[str, np.ndarray], keys) -> str:
    idx = np.argwhere(np.broadcast_to(mask, np.broadcast_shapes(mask.shape))).tolist()
    first = tuple(idx[0]) if idx and mask.ndim else ()
    parts = []
    for k in keys:
        v = np.broadcast_to(values[k], mask.shape)
        parts.append(f"{k} = {float(v[first]):.12g}")
    where = f" at index {first}" if mask.ndim else ""
    n = int(np.sum(mask))
    return f"{', '.join(parts)}{where} ({n} entr{'y' if n == 1 else 'ies'})"


def violations(**kwargs) -> np.ndarray | bool:
    """``True`` where the given parameters violate a condition (see the module doc)."""
    return _check(_arrays(kwargs), raise_=False)


def _check(a: dict[str, np.ndarray], raise_: bool) -> np.ndarray:
    """Where the conditions fail (``raise_=False``), or raise at the first failure."""
    shape = np.broadcast_shapes(*(v.shape for v in a.values())) if a else ()
    bad: np.ndarray = np.zeros((), dtype=bool)

    def flag(mask, message_fn):
        nonlocal bad
        if raise_:  # the first violated condition raises; nothing to accumulate
            if np.any(mask):
                raise ParameterError(message_fn(np.broadcast_to(mask, shape)))
            return
        bad = bad | mask

    def has(*ks):
        return all(k in a for k in ks)

    ops = {">": np.greater, ">=": np.greater_equal, "!=": np.not_equal}
    for left, rel, right, name in CONSTANT_RULES:
        ks = (left,) if not isinstance(right, str) else (left, right)
        if not has(*ks):
            continue
        mask = ~ops[rel](a[left], a[right] if isinstance(right, str) else right)
        if name == ETA_MESSAGE:
            flag(mask, lambda m, ks=ks: f"{ETA_MESSAGE}: {_describe(m, a, ks)}")
        else:
            flag(mask, lambda m, ks=ks, name=name: f"{name} is violated: {_describe(m, a, ks)}")
    # gait variables, in the order of STEP 4
    order = GAIT_BOUNDS
    for var, needs, lo_name, hi_name, open_ in order:
        if not has(*needs):
            continue
        with np.errstate(all="ignore"):
            hi = _raw(hi_name, a)
            lo = np.zeros_like(hi) if lo_name is None else _raw(lo_name, a)
        x = a[var]
        tol = SLACK * (np.abs(lo) + np.abs(hi) + 1.0)
        mask = (x <= lo) | (x >= hi) if open_ else (x < lo - tol) | (x > hi + tol)

        def msg(m, var=var, lo=lo, hi=hi, open_=open_):
            first = tuple(np.argwhere(m)[0]) if m.ndim else ()
            lo_f = float(np.broadcast_to(lo, m.shape)[first])
            hi_f = float(np.broadcast_to(hi, m.shape)[first])
            br = "()" if open_ else "[]"
            iv = (
                f"the interval is empty ([{lo_f:.12g}, {hi_f:.12g}])"
                if lo_f > hi_f
                else f"feasible interval {br[0]}{lo_f:.12g}, {hi_f:.12g}{br[1]}"
            )
            return f"{BOUND_LABEL[var]} is violated: {_describe(m, a, (var,))}; {iv}"

        flag(mask, msg)
    return bad


def _raw(name: str, a: dict[str, np.ndarray]) -> np.ndarray:
    fn = getattr(_gen, name)
    return np.asarray(fn(*(a[k] for k in ARGS[name])), dtype=float)


def _make(name: str) -> Callable[..., np.ndarray]:
    needs = ARGS[name]

    def evaluator(*, invalid: str = "raise", **kwargs) -> np.ndarray:
        missing = [k for k in needs if k not in kwargs]
        if missing:
            raise TypeError(
                f"{name}() needs {', '.join(missing)} (it depends on {', '.join(needs)})"
            )
        if invalid not in ("raise", "nan"):
            raise ValueError(f"invalid must be 'raise' or 'nan', got {invalid!r}")
        a = _arrays(kwargs)
        bad = _check(a, raise_=invalid == "raise")
        with np.errstate(divide="ignore", invalid="ignore"):
            out = _raw(name, a)
        if invalid == "nan" and np.any(bad):
            out = np.where(
                np.broadcast_to(bad, np.broadcast_shapes(out.shape, bad.shape)), np.nan, out
            )
        return out[()] if out.ndim == 0 else out

    evaluator.__name__ = name
    evaluator.__qualname__ = name
    evaluator.__doc__ = (
        f"{_gen.DOCS[name]} (paper: ``{LABELS[name]}``).\n\n"
        f"Parameters\n----------\n{', '.join(needs)} : float or array_like\n"
        "    Broadcast together. Further parameters are validated if given.\n"
        "invalid : {'raise', 'nan'}\n    What to do where a condition fails.\n\n"
        "Returns\n-------\nnumpy.ndarray or float\n"
    )
    return evaluator


for _name in NAMES:
    globals()[_name] = _make(_name)


def _attainable(E_lo, E_hi, L) -> np.ndarray:
    L = np.asarray(L, dtype=float)
    return (E_lo <= L) & (L <= E_hi)


def L_attainable(*, invalid: str = "raise", **kwargs) -> np.ndarray:
    """``E_min <= L <= E_max``: whether ``E(T) = L`` can be met (needs all parameters)."""
    lo = globals()["E_min"](invalid=invalid, **kwargs)
    hi = globals()["E_max"](invalid=invalid, **kwargs)
    return _attainable(lo, hi, kwargs["L"])


def evaluate_all(*, invalid: str = "raise", **kwargs) -> dict[str, np.ndarray]:
    """Every formula (the keys of ``wormsym evaluate --json``) at the given parameters.

    The inputs are validated once; ``L_attainable`` is included.
    """
    if invalid not in ("raise", "nan"):
        raise ValueError(f"invalid must be 'raise' or 'nan', got {invalid!r}")
    missing = [k for k in PARAMS if k not in kwargs]
    if missing:
        raise TypeError(f"evaluate_all() needs {', '.join(missing)}")
    a = _arrays(kwargs)
    bad = _check(a, raise_=invalid == "raise")
    out = {}
    with np.errstate(divide="ignore", invalid="ignore"):
        for n in NAMES:
            val = _raw(n, a)
            if invalid == "nan" and np.any(bad):
                val = np.where(
                    np.broadcast_to(bad, np.broadcast_shapes(val.shape, bad.shape)), np.nan, val
                )
            out[n] = val[()] if val.ndim == 0 else val
    out["L_attainable"] = _attainable(out["E_min"], out["E_max"], a["L"])
    return out


def evaluate_point(**kwargs) -> dict[str, float | bool]:
    """:func:`evaluate_all` at one point, as plain floats (and a bool ``L_attainable``)."""
    return {
        k: (bool(v) if k == "L_attainable" else float(v)) for k, v in evaluate_all(**kwargs).items()
    }


__all__ = [
    "ARGS",
    "LABELS",
    "NAMES",
    "PARAMS",
    "L_attainable",
    "evaluate_all",
    "evaluate_point",
    "violations",
    *NAMES,
]
