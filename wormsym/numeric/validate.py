"""The input validation and the error-bounded evaluation behind :mod:`wormsym.numeric`.

Every public evaluator of :mod:`wormsym.numeric` (the generated wrappers of
:mod:`wormsym.numeric.evaluators`, ``L_attainable``, ``evaluate_all``) goes through
:func:`call` or the helpers here: the inputs are converted and checked (``_Inputs``),
the conditions of STEP 4 are decided exactly (``violations``), and each formula's
value is held to ``TOL`` by its generated error bound, with the exact
rational fallback where the bound does not guarantee (see :mod:`wormsym.numeric`).

On large arrays the decision is tiered (``_value``): the generated ``NAME_coarse``
gives one scalar ``R`` with every entry's error at most ``R |value|``, and ``fl(R) <=
_R_MAX`` guarantees all entries at once; otherwise the coarse bound (the inputs' largest
magnitudes) per entry, then each entry's own bound, then exact arithmetic. The bounds of
STEP 4 get a filter of the same kind (``_surely_inside``) before the exact decision
(``_outside``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from numbers import Integral, Real

import numpy as np

from wormsym.model.labels import BOUND_LABEL, CONSTANT_RULES, ETA_MESSAGE, GAIT_BOUNDS
from wormsym.model.labels import FEAS_REL as _FEAS_REL
from wormsym.model.params import GAIT_NAMES, ParameterError
from wormsym.numeric import formulas as _gen

PARAMS: tuple[str, ...] = GAIT_NAMES
ARGS: dict[str, tuple[str, ...]] = dict(_gen.ARGS)
LABELS: dict[str, str] = dict(_gen.LABELS)
NAMES: tuple[str, ...] = tuple(_gen.ARGS)
#: the relative error that the float path guarantees (else it computes exactly)
TOL = 1e-10
#: a closed bound of STEP 4 (and ``E_min <= L <= E_max``) holds when violated by at most
#: this, relative to the larger magnitude of the two sides (a float input on a bound,
#: e.g. ``lo + 1.0 * (hi - lo)``, lands within rounding of it); the open bound
#: ``T1 < T1_hi`` and everything else is decided exactly
FEAS_REL = _FEAS_REL
_U = 2.0**-53
_TINY = 2.0**-1000  # a margin for comparisons that costs nothing above underflow
#: below this many entries the coarse first tier is skipped (it saves nothing there)
_COARSE_MIN = 4096
#: the generated ``NAME_coarse`` ratio ``R`` guarantees every entry when ``fl(R)`` is at
#: most this: ``R`` is a sum of products and quotients of positive scalars, fewer than
#: ``2**20`` operations, each rounding by at most ``u``, so ``fl(R) >= R (1 - 2**-33)``
#: and ``fl(R) <= TOL (1 - 2**-30)`` gives ``R < TOL``
_R_MAX = TOL * (1 - 2.0**-30)


class _Inputs:
    """Validated inputs: float arrays, their exact sources, and the non-finite entries."""

    def __init__(self, kwargs: dict, nan_ok: bool) -> None:
        self.a: dict[str, np.ndarray] = {}
        self.exact: dict[str, np.ndarray | None] = {}
        self._abs: dict[str, tuple[float, float]] = {}
        bad = []
        for k, val in kwargs.items():
            if k not in PARAMS:
                raise TypeError(f"unknown parameter {k!r}; parameters are {', '.join(PARAMS)}")
            f, ex = _convert(k, val)
            if f.size >= _COARSE_MIN:  # min and max decide finiteness (NaN and inf show)
                lo, hi = float(np.min(f)), float(np.max(f))
                if math.isfinite(lo) and math.isfinite(hi):
                    self.a[k], self.exact[k] = f, ex
                    self._abs[k] = _abs_span(lo, hi)  # for magnitude(): no second pass
                    continue
            nonfinite = ~np.isfinite(f)
            if np.any(nonfinite):
                if not nan_ok:
                    n = int(np.sum(nonfinite))
                    raise ParameterError(f"{k} must be finite ({n} non-finite value(s))")
                bad.append(nonfinite)
                f = np.where(nonfinite, 1.0, f)  # any finite stand-in: the entry is NaN
            self.a[k], self.exact[k] = f, ex
        try:
            self.shape = np.broadcast_shapes(*(v.shape for v in self.a.values()))
        except ValueError:
            shapes = ", ".join(f"{k} {v.shape}" for k, v in self.a.items() if v.shape)
            raise ParameterError(
                f"the parameter arrays must broadcast together (numpy rules); shapes: {shapes}"
            ) from None
        self.bad = np.zeros((), dtype=bool)  # broadcasts; full shape only when needed
        for m in bad:
            self.bad = self.bad | m
        self._exp: dict[str, np.ndarray] = {}
        self._range: dict[str, tuple[float, int]] = {}
        #: for a subset (:meth:`subset`): the flat indices into the parent's shape
        self.origin: tuple[np.ndarray, tuple] | None = None

    def subset(self, flat: np.ndarray) -> _Inputs:
        """The entries at the flat indices ``flat`` of the broadcast shape, as 1-D inputs.

        The second tier of the error-bounded evaluation runs on such a subset: the few entries
        that the coarse bound (:func:`_fast` with ``coarse=True``) does not decide.
        """
        idx = np.unravel_index(flat, self.shape)  # no copy of the broadcast arrays

        def pick(v: np.ndarray) -> np.ndarray:
            return np.broadcast_to(v, self.shape)[idx]

        sub = object.__new__(_Inputs)
        sub.a = {k: pick(v) for k, v in self.a.items()}
        sub.exact = {k: None if v is None else pick(v) for k, v in self.exact.items()}
        sub.shape = (len(flat),)
        sub.bad = pick(self.bad)
        sub._exp, sub._range, sub._abs = {}, {}, {}
        sub.origin = (flat, self.shape)
        return sub

    def where(self, idx: tuple) -> tuple:
        """``idx`` as an index of the caller's arrays (a subset maps back to its parent)."""
        if self.origin is None:
            return idx
        flat, shape = self.origin
        return tuple(int(i) for i in np.unravel_index(int(flat[idx[0]]), shape))

    def abs_range(self, k: str) -> tuple[float, float]:
        """``(min |x|, max |x|)`` of parameter ``k`` (:func:`_abs_range`, computed once)."""
        if k not in self._abs:
            self._abs[k] = _abs_range(self.a[k])
        return self._abs[k]

    def magnitude(self, k: str) -> tuple[float, int]:
        """``(max |x|, the largest |binary exponent| of a nonzero entry)`` of parameter ``k``."""
        if k not in self._range:
            a = self.a[k]
            least, top = self.abs_range(k)
            if least > 0 or top == 0:  # no zero entry: the least |x| is the least nonzero
                low = least if least > 0 else np.inf
            else:
                aa = np.abs(a)
                low = float(np.min(aa, where=aa > 0, initial=np.inf))
            e = max(
                abs(int(np.frexp(top)[1])) if top > 0 else 0,
                abs(int(np.frexp(low)[1])) if math.isfinite(low) else 0,
            )
            self._range[k] = (top, e)
        return self._range[k]

    def coarse(self, name: str) -> dict[str, float] | None:
        """``{k: max |x_k|}`` for the coarse bound of ``name``, or ``None``.

        ``None`` where it cannot apply: an input outside the exponent range that
        ``SAFE_EXPONENT`` guards, or too few entries for the two tiers to pay.
        """
        if int(np.prod(self.shape)) < _COARSE_MIN:
            return None
        safe = _gen.SAFE_EXPONENT[name]
        out = {}
        for k in ARGS[name]:
            top, e = self.magnitude(k)
            if e >= safe:
                return None
            out[k] = top
        return out

    def has(self, *ks: str) -> bool:
        return all(k in self.a for k in ks)

    def exponent(self, k: str) -> np.ndarray:
        """``|e|`` with ``x = m 2**e``, ``0.5 <= |m| < 1`` (0 for ``x = 0``)."""
        if k not in self._exp:
            self._exp[k] = np.abs(np.frexp(self.a[k])[1])
        return self._exp[k]

    def fraction(self, k: str, idx: tuple) -> Fraction:
        """The exact value of parameter ``k`` at the broadcast index ``idx``."""
        src = self.exact[k]
        arr = self.a[k] if src is None else src
        return Fraction(np.broadcast_to(arr, self.shape)[idx])


def _abs_range(a: np.ndarray) -> tuple[float, float]:
    """``(min |a|, max |a|)`` over the entries (``(0, 0)`` if none), exact, from two reductions.

    No ``abs`` array: ``min a`` and ``max a`` give both where ``a`` has one sign, and
    ``max(-min a, max a)`` and ``0`` where it spans zero (the inputs here are finite).
    """
    a = np.asarray(a)
    if a.size == 0:
        return 0.0, 0.0
    return _abs_span(float(np.min(a)), float(np.max(a)))


def _abs_span(lo: float, hi: float) -> tuple[float, float]:
    """``(min |x|, max |x|)`` of entries whose least is ``lo`` and largest ``hi``."""
    if lo > 0:
        return lo, hi
    if hi < 0:
        return -hi, -lo
    return 0.0, max(-lo, hi)


def _kind_error(k: str, what: str) -> ParameterError:
    return ParameterError(f"{k} must be a real number, got {what}")


def _scalar_exact(k: str, x: object) -> Fraction | None:
    """``Fraction`` for an exact (int/Fraction) scalar, ``None`` for a float; else raise."""
    if x is None:
        raise ParameterError(f"{k} must be a number, got None")
    if isinstance(x, bool | np.bool_):
        raise _kind_error(k, f"a bool ({x!r})")
    if isinstance(x, Fraction):
        return x
    if isinstance(x, Integral):
        return Fraction(int(x))
    if isinstance(x, float | np.floating):
        return None
    if isinstance(x, Real):
        return Fraction(x)
    if isinstance(x, complex | np.complexfloating):
        raise _kind_error(k, f"a complex number ({x!r})")
    raise ParameterError(f"{k} must be a number or an array of numbers, got {type(x).__name__}")


def _to_float(k: str, q: Fraction) -> float:
    try:
        f = float(q)
    except OverflowError:
        raise ParameterError(
            f"{k} = {_big(q)} overflows floating point (|{k}| must be below 1.8e308; "
            "the exact path, evaluate --exact, takes it)"
        ) from None
    if f == 0 and q != 0:
        raise ParameterError(f"{k} = {_big(q)} underflows floating point (|{k}| below 1e-308)")
    return f


def _big(q: Fraction) -> str:
    """A short decimal form of a rational that may not fit in a float."""
    if q == 0:
        return "0"
    e = len(str(abs(q.numerator))) - len(str(q.denominator))
    m = q / Fraction(10) ** e
    while abs(m) >= 10:
        m, e = m / 10, e + 1
    while abs(m) < 1:
        m, e = m * 10, e - 1
    return f"{float(m):.6g}e{e:+d}"


def _convert(k: str, val: object) -> tuple[np.ndarray, np.ndarray | None]:
    """Float array of one parameter and its exact source (object array) if not float."""
    if isinstance(val, np.ndarray | list | tuple):
        arr = np.asarray(val, dtype=object) if not isinstance(val, np.ndarray) else val
        if arr.dtype.kind == "b":
            raise _kind_error(k, "an array of bools")
        if arr.dtype.kind == "c":
            raise _kind_error(k, "an array of complex numbers")
        if arr.dtype.kind == "f" or (
            arr.dtype.kind in "iu" and (arr.size == 0 or np.abs(arr).max() < 2**53)
        ):
            return np.asarray(arr, dtype=float), None  # exact in float
        if arr.dtype.kind in "iuO":
            flat = [_scalar_exact(k, x) for x in arr.ravel().tolist()]
            if all(q is None for q in flat):
                return np.asarray(arr, dtype=float), None
            ex = np.empty(len(flat), dtype=object)
            fl = np.empty(len(flat))
            for i, (x, q) in enumerate(zip(arr.ravel().tolist(), flat, strict=True)):
                ex[i] = Fraction(x) if q is None and np.isfinite(x) else q
                fl[i] = float(x) if q is None else _to_float(k, q)
            return fl.reshape(arr.shape), ex.reshape(arr.shape)
        raise ParameterError(f"{k} must be a number or an array of numbers")
    q = _scalar_exact(k, val)
    if q is None:
        return np.asarray(float(val)), None  # type: ignore[arg-type]
    f = _to_float(k, q)
    return np.asarray(f), (None if Fraction(f) == q else np.asarray(q, dtype=object))


def _describe(mask: np.ndarray, inp: _Inputs, keys) -> str:
    idx = np.argwhere(mask).tolist()
    first = tuple(idx[0]) if idx and mask.ndim else ()
    parts = []
    for k in keys:
        v = np.broadcast_to(inp.a[k], mask.shape)
        parts.append(f"{k} = {float(v[first]):.12g}")
    where = f" at index {first}" if mask.ndim else ""
    n = int(np.sum(mask))
    return f"{', '.join(parts)}{where} ({n} entr{'y' if n == 1 else 'ies'})"


def _fast(
    name: str, inp: _Inputs, coarse: dict[str, float] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The float value and its absolute error bound (``inf`` where not guaranteed).

    With ``coarse`` (:meth:`_Inputs.coarse`: every input within the exponent range, and
    its largest magnitude) the bound is computed from those magnitudes instead of each
    entry's: valid (the bound grows with each ``|x|``), coarser, and a few array
    operations instead of the full error expression.
    """
    args = [inp.a[k] for k in ARGS[name]]
    with np.errstate(all="ignore"):
        v, e = getattr(_gen, name + "_bound")(*args, A=coarse)
        v, e = np.asarray(v, dtype=float), np.asarray(e, dtype=float)
        if coarse is not None:  # every input is in the exponent range (checked); the
            v, e = np.broadcast_arrays(v, e)  # views; e may be the smaller (scalar A)
            return v, e  # callers treat a non-finite v or e as not within its bound
        safe = _gen.SAFE_EXPONENT[name]
        ok = np.ones((), dtype=bool)
        for k in ARGS[name]:
            ok = ok & (inp.exponent(k) < safe)
        e = np.where(ok & np.isfinite(v) & np.isfinite(e), e, np.inf)
    return v, e


def _exact_at(name: str, inp: _Inputs, idx: tuple) -> Fraction | None:
    """The formula in exact arithmetic at one entry (``None``: it divides by zero)."""
    try:
        return Fraction(getattr(_gen, name + "_exact")(*(inp.fraction(k, idx) for k in ARGS[name])))
    except ZeroDivisionError:
        return None


def _entries(mask: np.ndarray, shape: tuple) -> list[tuple]:
    """The indices (in the broadcast shape) where ``mask`` is true."""
    if not np.any(mask):
        return []
    mask = np.broadcast_to(mask, shape)
    return [tuple(i) for i in np.argwhere(mask)] if mask.ndim else [()]


def _value(name: str, inp: _Inputs, raise_: bool) -> np.ndarray:
    """The error-bounded value of a formula, exact where the float bound does not guarantee.

    On large arrays, first the generated ``NAME_coarse``: one scalar ``R`` with every
    entry's bound (with the inputs' largest magnitudes) at most ``R |value|``, from exact
    reductions; ``fl(R) <= _R_MAX`` guarantees every entry with no error array at all.
    Where it does not (cancellation somewhere, a value crossing zero), two tiers: the
    coarse bound (:func:`_fast` with the inputs' largest magnitudes) per entry guarantees
    most entries at the cost of a few array operations; the others get the entry's own
    running error bound, and exact arithmetic where that does not guarantee.
    """
    coarse = inp.coarse(name)
    if coarse is None:
        return _value_entries(name, inp, raise_)
    some_bad = bool(np.any(inp.bad))
    whole = getattr(_gen, name + "_coarse", None)
    if whole is not None:  # tier 0: one scalar R with e_i <= R |v_i| for every entry
        with np.errstate(all="ignore"):
            v, R = whole(*(inp.a[k] for k in ARGS[name]), A=coarse)
        if R <= _R_MAX:  # False for NaN; R = inf where a value is not finite
            out = _own(np.asarray(v, dtype=float), inp)
            if some_bad:
                out[np.broadcast_to(inp.bad, inp.shape)] = np.nan
            return out
    v, e = _fast(name, inp, coarse)
    with np.errstate(all="ignore"):
        redo = ~(np.isfinite(v) & (e <= TOL * np.abs(v)))  # also where e is NaN or inf
    if some_bad:
        redo &= ~inp.bad
    out = _own(v, inp)
    if some_bad:
        out[np.broadcast_to(inp.bad, inp.shape)] = np.nan
    if np.any(redo):
        flat = np.flatnonzero(np.broadcast_to(redo, inp.shape))
        out.ravel()[flat] = _value_entries(name, inp.subset(flat), raise_)
    return out


def _own(v: np.ndarray, inp: _Inputs) -> np.ndarray:
    """``v`` in the full shape as an array the caller may write: ``v`` itself if it is one.

    ``v`` is the kernel's own full-shape array where the inputs span the shape: no copy
    (but never an input's array, which a formula equal to one parameter would return).
    """
    own = v.shape == inp.shape and v.flags.writeable and v.dtype == float
    own = own and not any(np.may_share_memory(v, a) for a in inp.a.values())  # not an input
    return v if own else np.array(np.broadcast_to(v, inp.shape), dtype=float)


def _value_entries(name: str, inp: _Inputs, raise_: bool) -> np.ndarray:
    """:func:`_value` with each entry's own error bound (the second tier)."""
    v, e = _fast(name, inp)
    with np.errstate(all="ignore"):
        redo = ~(np.isfinite(v) & (e <= TOL * np.abs(v))) & ~inp.bad
    out = np.array(np.broadcast_to(v, inp.shape), dtype=float)
    out[np.broadcast_to(inp.bad, inp.shape)] = np.nan
    for idx in _entries(redo, inp.shape):
        q = _exact_at(name, inp, idx)
        at = inp.where(idx)
        where = f" at index {at}" if at else ""
        # raised with invalid="nan" too: NaN marks exactly what violations() flags (a
        # violated condition or a non-finite input), and neither of these is one
        if q is None:
            raise ParameterError(
                f"{name} is undefined{where}: its formula divides by zero at these parameters"
            )
        try:
            out[idx] = float(q)
        except OverflowError:
            raise ParameterError(
                f"{name} = {_big(q)}{where} overflows floating point; "
                "the exact path (evaluate --exact) gives it"
            ) from None
    return out


def _sign_inputs(inp: _Inputs, left: str, right: str | int) -> np.ndarray:
    """Exact sign of ``left - right`` (``right`` a parameter or a number)."""
    x = inp.a[left]
    y = inp.a[right] if isinstance(right, str) else float(right)
    s = (x > y).astype(np.int8) - (x < y).astype(np.int8)
    exact = inp.exact[left] is not None or (isinstance(right, str) and inp.exact[right] is not None)
    if exact:  # rounding is monotone: only equal floats can hide an exact difference
        todo = _entries((s == 0) & ~inp.bad, inp.shape)
        if todo:
            s = np.array(np.broadcast_to(s, inp.shape))
        for idx in todo:
            r = inp.fraction(right, idx) if isinstance(right, str) else Fraction(right)
            d = inp.fraction(left, idx) - r
            s[idx] = (d > 0) - (d < 0)
    return s


def _sign_vs(inp: _Inputs, x: np.ndarray, xkey: str, name: str, band: bool = True) -> np.ndarray:
    """Sign of ``x - formula``, decided exactly; ``0`` within the band.

    The band is :data:`~wormsym.model.labels.FEAS_REL`.

    With ``band``, ``|x - bound| <= FEAS_REL max(|x|, |bound|)`` counts as on the bound
    (``0``); without it only exact equality does. The float value decides where its error
    bound leaves no doubt, exact arithmetic elsewhere.

    Two tiers, as :func:`_value`: one margin for all entries from the largest magnitudes
    (``|x|``, ``|bound|`` and the coarse error bound) decides the entries far from the
    bound or well inside the band in a few array operations; the rest are decided by
    :func:`_sign_entries` (each entry's own margin, then exact arithmetic).
    """
    coarse = inp.coarse(name)
    if coarse is None or np.ndim(x) == 0:
        return _sign_entries(inp, x, xkey, name, band)
    v, e = _fast(name, inp, coarse)
    with np.errstate(all="ignore"):
        top_x = inp.magnitude(xkey)[0]
        known = np.isfinite(e) & np.isfinite(v)  # the others: decided per entry
        av = np.abs(v)
        top_v = float(np.max(av, where=known, initial=0.0))
        top_e = float(np.max(e, where=known, initial=0.0))
        m = 8 * _U * (top_x + top_v) + 2 * top_e + _TINY  # >= every entry's margin
        d = np.subtract(x, v)
        ad = np.abs(d)
        # far from the bound (beyond the band): the sign of d; all else (within about
        # FEAS_REL of the bound: the endpoints of a sweep, rare otherwise) per entry
        far = np.greater(ad, FEAS_REL * max(top_x, top_v) + m if band else m)
        undecided = ~far
        if not known.all():
            undecided |= ~known
            far &= known
        if np.any(inp.bad):
            undecided &= ~inp.bad
        s = far.view(np.int8)  # a fresh bool array: 0/1, then -1 where d < 0
        np.negative(s, out=s, where=np.signbit(d))
    if not math.isfinite(m):  # no usable margin: every entry on its own
        return _sign_entries(inp, x, xkey, name, band)
    if np.any(undecided):
        flat = np.flatnonzero(np.broadcast_to(undecided, inp.shape))
        sub = inp.subset(flat)
        s = np.array(np.broadcast_to(s, inp.shape))
        s.ravel()[flat] = _sign_entries(sub, sub.a[xkey], xkey, name, band)
    return s


def _sign_entries(
    inp: _Inputs, x: np.ndarray, xkey: str, name: str, band: bool = True
) -> np.ndarray:
    """:func:`_sign_vs` with each entry's own margin (the second tier)."""
    v, e = _fast(name, inp)
    rel = FEAS_REL if band else 0.0
    with np.errstate(all="ignore"):  # in place where possible: full grids are large
        d = np.subtract(x, v)
        av = np.abs(v)
        ax = np.abs(x)
        m = np.add(ax, av)
        m *= 8 * _U
        m += 2 * e + _TINY
        ad = np.abs(d)
        if band:
            B = np.maximum(ax, av)
            B *= rel
            far = np.greater(ad, B + m)
            undecided = ~(far | np.less(ad, B - m))
        else:
            far = np.greater(ad, m)
            undecided = ~far
        s = np.array(far, dtype=np.int8)
        np.negative(s, out=s, where=np.asarray(d < 0))
        undecided = undecided & ~inp.bad
    todo = _entries(undecided, inp.shape)
    if todo:
        s = np.array(np.broadcast_to(s, inp.shape))
        rel_q = Fraction(rel)
        for idx in todo:
            q = _exact_at(name, inp, idx)
            if q is None:
                s[idx] = 0
                continue
            xe = inp.fraction(xkey, idx)
            dq, Bq = xe - q, rel_q * max(abs(xe), abs(q))
            s[idx] = 1 if dq > Bq else -1 if dq < -Bq else 0
    return s


def joined(messages: list[str]) -> str:
    """One line naming every violated condition: the message itself if there is one."""
    if len(messages) == 1:
        return messages[0]
    return f"{len(messages)} conditions are violated: " + "; ".join(messages)


def _check(inp: _Inputs, raise_: bool) -> np.ndarray:
    """Where the conditions fail (``raise_=False``), or raise naming every violated one.

    With ``raise_`` the error is one line listing each violated condition (:func:`joined`;
    an array's condition at its first failing entry). The bounds of STEP 4 presuppose the
    physical constants: where a rule of ``CONSTANT_RULES`` fails, only those rules are named.
    """
    bad = inp.bad.copy()
    messages: list[str] = []

    def flag(mask, message_fn):
        nonlocal bad
        mask = mask & ~inp.bad
        if raise_:  # every violated condition is named, in one error at the end
            if np.any(mask):
                messages.append(message_fn(np.broadcast_to(mask, inp.shape)))
            return
        bad = bad | mask

    ok = {">": lambda s: s > 0, ">=": lambda s: s >= 0, "!=": lambda s: s != 0}
    for left, rel, right, name in CONSTANT_RULES:
        ks = (left,) if not isinstance(right, str) else (left, right)
        if not inp.has(*ks):
            continue
        mask = ~ok[rel](_sign_inputs(inp, left, right))
        if name == ETA_MESSAGE:
            flag(mask, lambda m, ks=ks: f"{ETA_MESSAGE}: {_describe(m, inp, ks)}")
        else:
            flag(mask, lambda m, ks=ks, name=name: f"{name} is violated: {_describe(m, inp, ks)}")
    if messages:  # the bounds of STEP 4 are formulas of valid constants only
        raise ParameterError(joined(messages))
    for var, _needs, lo_name, hi_name, open_ in GAIT_BOUNDS:
        # each end is checked as far as its own formula's parameters are given (u1_hi needs
        # f_u, u1_lo does not: X(T, f_bw, f_fw, T1, u1) still checks u1 >= u1_lo)
        has_hi = inp.has(var, *ARGS[hi_name])
        has_lo = inp.has(var) if lo_name is None else inp.has(var, *ARGS[lo_name])
        if not (has_hi or has_lo):
            continue
        x = inp.a[var]
        closed = has_hi and has_lo and lo_name is not None and not open_
        inside = _surely_inside(inp, x, var, lo_name, hi_name) if closed else None
        if inside is None:
            mask = _outside(inp, var, lo_name, hi_name, open_, has_lo, has_hi)
        elif inside.all():  # the common case: every entry well within its interval
            continue
        else:  # the rest (on a bound, beyond it or too close to tell) as before
            flat = np.flatnonzero(~inside)
            mask = np.zeros(inp.shape, dtype=bool)
            mask.ravel()[flat] = _outside(
                inp.subset(flat), var, lo_name, hi_name, open_, has_lo, has_hi
            )

        def msg(m, var=var, lo_name=lo_name, hi_name=hi_name, open_=open_, hh=has_hi, hl=has_lo):
            first = tuple(np.argwhere(m)[0]) if m.ndim else ()
            with np.errstate(all="ignore"):
                hi_f = (
                    float(np.broadcast_to(_fast(hi_name, inp)[0], m.shape)[first])
                    if hh
                    else math.inf
                )
                lo_f = (
                    0.0
                    if lo_name is None
                    else float(np.broadcast_to(_fast(lo_name, inp)[0], m.shape)[first])
                    if hl
                    else -math.inf
                )
            br = "()" if open_ else "[]"
            iv = (
                f"the interval is empty ([{lo_f:.12g}, {hi_f:.12g}])"
                if lo_f > hi_f
                else f"feasible interval {br[0]}{lo_f:.12g}, {hi_f:.12g}{br[1]}"
            )
            return f"{BOUND_LABEL[var]} is violated: {_describe(m, inp, (var,))}; {iv}"

        flag(mask, msg)
    if messages:
        raise ParameterError(joined(messages))
    return bad


def _outside(
    inp: _Inputs, var: str, lo_name: str | None, hi_name: str, open_: bool, has_lo, has_hi
) -> np.ndarray:
    """Where ``var`` is outside its interval of STEP 4, decided exactly (:func:`_sign_vs`)."""
    x = inp.a[var]
    s_hi = _sign_vs(inp, x, var, hi_name, band=not open_) if has_hi else np.int8(-1)
    if not has_lo:
        s_lo = np.int8(1)
    elif lo_name is None:
        s_lo = _sign_inputs(inp, var, 0)
    else:
        s_lo = _sign_vs(inp, x, var, lo_name, band=not open_)
    return (s_lo <= 0) | (s_hi >= 0) if open_ else (s_lo < 0) | (s_hi > 0)


def _surely_inside(
    inp: _Inputs, x: np.ndarray, var: str, lo_name: str, hi_name: str
) -> np.ndarray | None:
    """Entries of ``x`` certainly within ``[lo - band, hi + band]`` (closed bounds), or ``None``.

    A filter in front of :func:`_outside` for large grids (``x`` spanning the broadcast
    shape, which is what makes the check cost): a ``True`` entry satisfies both bounds
    (with :data:`~wormsym.model.labels.FEAS_REL`'s band); a ``False`` one is decided by
    :func:`_outside`. Each
    bound ``b`` comes from its generated ``NAME_coarse`` with the ratio ``R``: every
    entry's ``|fl(b) - b| <= R |fl(b)| <= R max |fl(b)| = E``. With ``beta = FEAS_REL min
    |x|`` (the least band of any entry), ``x - fl(b) >= E - beta`` gives ``x - b >=
    -beta``: not below the lower bound's band (and the mirror image for the upper bound).
    The test is one comparison per entry against ``fl(fl(b) + c)`` with ``c`` enlarged by
    ``8 u (max |fl(b)| + |c|)``, which covers the rounding of that sum and of ``c``'s
    own few scalar operations.
    """
    if np.shape(x) != inp.shape or np.size(x) < _COARSE_MIN:
        return None  # a small x: the check costs little as it is
    beta = FEAS_REL * inp.abs_range(var)[0]
    tests = []
    for name, side in ((lo_name, 1.0), (hi_name, -1.0)):
        whole = getattr(_gen, name + "_coarse", None)
        coarse = inp.coarse(name)
        if whole is None or coarse is None:
            return None
        with np.errstate(all="ignore"):
            v, R = whole(*(inp.a[k] for k in ARGS[name]), A=coarse)
            top_v = _abs_range(v)[1]
            E = float(R) * top_v * (1 + 2.0**-30)  # R's own rounding (see _R_MAX)
            c = E - beta
            c += 8 * _U * (top_v + abs(c)) + _TINY
        if not math.isfinite(c):
            return None
        tests.append((v, side * c))
    (v_lo, c_lo), (v_hi, c_hi) = tests
    with np.errstate(all="ignore"):
        ok = np.greater_equal(x, v_lo + c_lo)  # x - b_lo >= -beta
        ok &= np.less_equal(x, v_hi + c_hi)  # b_hi - x >= -beta (c_hi = -c)
    return ok


def violations(**kwargs) -> np.ndarray | bool:
    """``True`` where the given parameters violate a condition (see the module doc)."""
    inp = _Inputs(kwargs, nan_ok=True)
    out = np.array(np.broadcast_to(_check(inp, raise_=False), inp.shape))
    return out[()] if out.ndim == 0 else out


def _finish(val: np.ndarray, bad: np.ndarray) -> np.ndarray:
    """NaN where ``bad``; ``val`` (a fresh array, :func:`_value`) itself where nothing is."""
    out = np.where(bad, np.nan, val) if np.any(bad) else val
    return out[()] if out.ndim == 0 else out


def _mode(invalid: str) -> bool:
    if invalid not in ("raise", "nan"):
        raise ValueError(f"invalid must be 'raise' or 'nan', got {invalid!r}")
    return invalid == "raise"


#: the default of a formula's parameters in :mod:`wormsym.numeric.evaluators`: not given
NEEDED = type("Needed", (), {"__repr__": lambda self: "NEEDED", "__slots__": ()})()


def call(name: str, invalid: str, kwargs: dict) -> np.ndarray:
    """Formula ``name`` at the parameters ``kwargs``, validated and error-bounded.

    The body of every generated evaluator (:mod:`wormsym.numeric.evaluators`): entries
    equal to :data:`NEEDED` are parameters not given; each one the formula depends on
    must be given.
    """
    needs = ARGS[name]
    given = {k: v for k, v in kwargs.items() if v is not NEEDED}
    missing = [k for k in needs if k not in given]
    if missing:
        raise TypeError(f"{name}() needs {', '.join(missing)} (it depends on {', '.join(needs)})")
    raise_ = _mode(invalid)
    inp = _Inputs(given, nan_ok=not raise_)
    inp.bad = _check(inp, raise_=raise_)
    return _finish(_value(name, inp, raise_), inp.bad)


def _attainable(inp: _Inputs) -> np.ndarray:
    """``E_min <= L <= E_max``, decided exactly."""
    L = inp.a["L"]
    out = (_sign_vs(inp, L, "L", "E_min") >= 0) & (_sign_vs(inp, L, "L", "E_max") <= 0)
    return np.broadcast_to(out & ~inp.bad, inp.shape)


# -- the admissible interval of each free parameter ----------------------------------------

#: the free parameters of :func:`ranges`, in the order of STEP 4 (each one's bounds are
#: formulas of the constants and of the parameters before it; ``L``'s of all four)
FREE: tuple[str, ...] = ("T1", "u1", "v1", "Tmin", "L")
#: the paper's label of ``L``'s interval, ``E_min <= L <= E_max``
L_LABEL = "eqn_excursion_compute_final_L"


@dataclass(frozen=True)
class ParameterRange:
    """The admissible interval of one free parameter, the others fixed at their values.

    ``lo`` and ``hi`` are exact (the generated ``NAME_exact`` evaluators on the exact
    inputs: every bound of STEP 4 and ``E_min``, ``E_max`` is rational in them).
    ``given`` are the free parameters the bounds depend on, ``assumes`` those of them that
    are outside their own interval (the bounds are then those of an infeasible point);
    ``inside`` says whether ``value`` is admissible (a closed bound with the band of
    :data:`~wormsym.model.labels.FEAS_REL` when ``band``).
    """

    name: str
    value: Fraction
    lo: Fraction
    hi: Fraction
    lo_open: bool
    hi_open: bool
    lo_name: str | None
    hi_name: str
    label: str
    given: tuple[str, ...]
    inside: bool
    side: str  # "" inside, "lo" below the lower bound, "hi" above the upper one
    assumes: tuple[str, ...] = ()

    @property
    def empty(self) -> bool:
        """Whether no value is admissible (``lo > hi``, or ``lo = hi`` with an open end)."""
        return self.lo > self.hi or (self.lo == self.hi and (self.lo_open or self.hi_open))

    def violation(self) -> str:
        """The violated condition in one clause (the text of :func:`ranges`' users)."""
        if self.empty:
            where = f"the interval is empty ([{_show(self.lo)}, {_show(self.hi)}])"
        else:
            where = f"feasible interval {self.interval()}"
        why = (
            f" (its bounds assume {', '.join(self.assumes)}, outside their own intervals)"
            if self.assumes
            else ""
        )
        label = BOUND_LABEL.get(self.name, L_LABEL)
        return f"{label} is violated: {self.name} = {_show(self.value)}; {where}{why}"

    def interval(self) -> str:
        """``(lo, hi]`` and the like, 12 significant digits."""
        return (
            f"{'(' if self.lo_open else '['}{_show(self.lo)}, "
            f"{_show(self.hi)}{')' if self.hi_open else ']'}"
        )


def _show(q: Fraction) -> str:
    """``q`` to 12 significant digits (also beyond the range of a double)."""
    try:
        return f"{float(q):.12g}"
    except OverflowError:
        return _big(q)


def constant_violations(params: dict[str, Fraction]) -> list[str]:
    """Every violated rule of ``CONSTANT_RULES`` at one exact point (its message)."""
    ops = {">": lambda a, b: a > b, ">=": lambda a, b: a >= b, "!=": lambda a, b: a != b}
    out = []
    for left, rel, right, name in CONSTANT_RULES:
        b = params[right] if isinstance(right, str) else right
        if not ops[rel](params[left], b):
            ks = (left, right) if isinstance(right, str) else (left,)
            shown = ", ".join(f"{k} = {_show(params[k])}" for k in ks)
            out.append(
                f"{ETA_MESSAGE}: {shown}" if name == ETA_MESSAGE else f"{name} is violated: {shown}"
            )
    return out


def _admits(x: Fraction, b: Fraction, above: bool, open_: bool, rel: Fraction) -> bool:
    """``x > b`` / ``x >= b`` (``above``) or ``x < b`` / ``x <= b``, exactly.

    A closed bound counts as met when missed by at most ``rel max(|x|, |b|)`` (the band of
    :data:`~wormsym.model.labels.FEAS_REL` that the float path allows; ``rel = 0``: exactly).
    """
    d = x - b if above else b - x
    if open_:
        return d > 0
    return d >= -rel * max(abs(x), abs(b))


def ranges(params: dict[str, object], band: bool = True) -> dict[str, ParameterRange]:
    """The admissible interval of ``T1, u1, v1, Tmin`` and ``L``, each given the others.

    Each interval is that parameter's condition of STEP 4 (``eqn_bound_final_T1``,
    ``eqn_bound_final_u``, ``eqn_bound_final_v``, ``eqn_bound_final_Tmin``; for ``L``
    ``E_min <= L <= E_max``, eqn_excursion_compute_final_L, with ``L > 0``) with every
    other parameter at its given value. The bounds chain: ``u1``'s depend on ``T1``,
    ``v1``'s and ``Tmin``'s on ``T1`` and ``u1``, ``L``'s on all four, so moving one
    parameter moves the intervals after it (``given``). Exact: the bounds are rational in
    the inputs, computed by the generated Fraction evaluators at the inputs' exact values.

    Parameters
    ----------
    params : dict
        All nine parameters (numbers: int, float, Fraction); the physical constants must
        satisfy ``CONSTANT_RULES`` (the bounds are formulas of valid constants only).
    band : bool, default True
        Decide ``inside`` as the float evaluators do (a closed bound missed by at most
        :data:`~wormsym.model.labels.FEAS_REL`, relative, is met); ``False``: exactly, as
        ``--exact``.

    Returns
    -------
    dict
        ``name -> ParameterRange`` in the order of ``FREE``.

    Raises
    ------
    ParameterError
        Naming every violated rule of the constants, or a parameter that is missing.
    """
    missing = [k for k in PARAMS if k not in params]
    if missing:
        raise ParameterError(f"ranges need every parameter; missing: {', '.join(missing)}")
    ex = {k: Fraction(params[k]) for k in PARAMS}  # type: ignore[arg-type]
    bad = constant_violations(ex)
    if bad:
        raise ParameterError(joined(bad))
    rel = Fraction(FEAS_REL) if band else Fraction(0)

    def at(name: str) -> Fraction:
        return Fraction(getattr(_gen, name + "_exact")(*(ex[k] for k in ARGS[name])))

    out: dict[str, ParameterRange] = {}
    rows = [
        (var, (lo_name, hi_name, open_, open_ or lo_name is None))
        for var, _needs, lo_name, hi_name, open_ in GAIT_BOUNDS
    ]
    rows.append(("L", ("E_min", "E_max", False, False)))
    for var, (lo_name, hi_name, hi_open, lo_open) in rows:
        lo = Fraction(0) if lo_name is None else at(lo_name)
        hi = at(hi_name)
        if var == "L" and lo <= 0:  # L > 0 (a constant's rule) is the tighter lower end
            lo, lo_open, lo_name = Fraction(0), True, None
        x = ex[var]
        ok_lo = _admits(x, lo, True, lo_open, rel)
        ok_hi = _admits(x, hi, False, hi_open, rel)
        needs = ARGS[hi_name] + (() if lo_name is None else ARGS[lo_name])
        given = tuple(k for k in FREE if k != var and k in needs)
        assumes = tuple(k for k in given if not out[k].inside)
        out[var] = ParameterRange(
            name=var,
            value=x,
            lo=lo,
            hi=hi,
            lo_open=lo_open,
            hi_open=hi_open,
            lo_name=lo_name,
            hi_name=hi_name,
            label=BOUND_LABEL.get(var, L_LABEL),
            given=given,
            inside=ok_lo and ok_hi,
            side="" if ok_lo and ok_hi else "lo" if not ok_lo else "hi",
            assumes=assumes,
        )
    return out
