"""The actuator force of the paper's gait design, built from the derived values.

One period of ``f(t)`` (``t1 = 0``): cases 1-3 with ``f = +F`` on ``[0, T/2)``, and
``f(t) = -f(t - T/2)`` on ``[T/2, T)`` (the symmetric design). The magnitudes come
from the derived boundary values (:mod:`wormsym.derive.boundary`):

``"constant"``
    ``F = H(t1+T1)/T1`` on case 1, ``F = I(t3+T3)/T3`` on case 3, and on case 2 the
    two constants ``G(t2+Tmin)/Tmin`` and ``(G(t2+T2) - G(t2+Tmin))/(T2 - Tmin)``
    that meet the internal-point condition ``eqn_G_internal``.
``"optimal"``
    the bang-bang ``G`` of ``eqn_optimal_G`` on case 2; when ``L`` is attainable, H and
    I each have one ``f_u`` arc (length ``sigma_H``/``sigma_I``, start ``p_H``/``p_I``,
    :func:`wormsym.derive.optimal.attainable`) placed so that ``E(T) = L``; otherwise the
    constant H and I above (and ``E(T) != L``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

from wormsym.model.crawler import MODEL_DIR
from wormsym.model.force import PiecewiseConstant
from wormsym.model.labels import unattainable_message
from wormsym.model.params import (
    GAIT_NAMES,
    Arithmetic,
    GaitParameters,
    Number,
    ParameterError,
    Route,
)

KINDS = ("constant", "optimal")


def _snap(x: Fraction, lo: Fraction, hi: Fraction, scale: Fraction) -> Fraction:
    """``x`` moved onto ``[lo, hi]`` if outside by at most ``1e-9 scale``.

    The float evaluators guarantee each value to 1e-10 relative (:data:`wormsym.numeric.TOL`);
    a difference of such values can miss an end by a few of those. Exact values of
    correct formulas are never outside.
    """
    tol = Fraction(1, 10**9) * scale
    return lo if lo - tol <= x < lo else hi if hi < x <= hi + tol else x


def half_period_arcs(
    values: dict[str, Fraction],
    params: dict,
    kind: str = "constant",
    unattainable: str = "constant",
):
    """``[(start, end, F), ...]`` on ``[0, T/2)``, exact fractions.

    Parameters
    ----------
    values : dict
        The output of :func:`wormsym.numeric.evaluate_exact` (``T2, T3, H_end, G_mid, G_end,
        I_end, tau1, tau2``; :func:`wormsym.export.exact.evaluate` gives the same values).
    params : dict
        ``T, T1, Tmin, f_bw, f_u`` (Fractions or numbers).
    kind : {"constant", "optimal"}
        The design of case 2 (see the module docstring).
    unattainable : {"constant", "nearest"}
        With ``kind="optimal"`` and ``L`` outside ``[E_min, E_max]``: constant H and I
        (default), or the H and I whose excursion is the nearest end of the interval
        (``lambda_L`` clipped to [0, 1]).

    Raises
    ------
    ParameterError
        If a piece's force leaves ``[f_bw, f_u]`` (the name says which).
    """
    if kind not in KINDS:
        raise ParameterError(f"kind must be one of {KINDS}, got {kind!r}")
    fr = {k: Fraction(params[k]) for k in ("T", "T1", "Tmin", "f_bw", "f_u")}
    T1, Tm, T2, T3 = fr["T1"], fr["Tmin"], values["T2"], values["T3"]
    t2, t3 = T1, T1 + T2
    fbw, fu = fr["f_bw"], fr["f_u"]
    if unattainable not in ("constant", "nearest"):
        raise ParameterError(f"unattainable must be 'constant' or 'nearest', got {unattainable!r}")
    for name, x in (("T1", T1), ("T3", T3)):
        if not x > 0:
            raise ParameterError(f"the force needs {name} > 0, got {name} = {float(x):.12g}")
    if kind == "constant" and not 0 < Tm < T2:
        raise ParameterError(
            f"the constant design needs 0 < Tmin < T2 (eqn_bound_final_Tmin), got Tmin = "
            f"{float(Tm):.12g}, T2 = {float(T2):.12g}"
        )
    attainable = bool(values.get("L_attainable", False))
    meet_L = kind == "optimal" and (attainable or unattainable == "nearest")
    if meet_L:
        sH, sI = values["sigma_H"], values["sigma_I"]
        if attainable:
            # exactly 0 <= sigma <= T1 (T3) here; float-evaluated values at an end miss
            # by rounding
            sH, sI = _snap(sH, 0, T1, fr["T"]), _snap(sI, 0, T3, fr["T"])
        # p_H = lambda (T1 - sigma_H), p_I = (1 - lambda)(T3 - sigma_I) with lambda_L
        # clipped to [0, 1]: exactly the p_H, p_I of the catalogue where L is in the band
        # (lambda_L in [0, 1]); the nearest end otherwise. Attainable counts L within
        # numeric.FEAS_REL of the band, where lambda_L = (L - E_min)/(E_max - E_min) can be
        # far outside [0, 1] when the band is narrow (float inputs near E_min = E_max:
        # lambda_L = 1e17, p_H = 11 > T1): clipped, the force's E is within that band of L
        lam = min(max(Fraction(values["lambda_L"]), Fraction(0)), Fraction(1))
        pH, pI = lam * (T1 - sH), (1 - lam) * (T3 - sI)
        arcs = [
            ("case 1 (H), f_bw arc", 0, pH, fbw),
            ("case 1 (H), f_u arc", pH, pH + sH, fu),
            ("case 1 (H), final f_bw arc", pH + sH, t2, fbw),
        ]
    else:
        arcs = [("case 1 (H)", 0, t2, values["H_end"] / T1)]
    if kind == "constant":
        arcs += [
            ("case 2 before Tmin (G)", t2, t2 + Tm, values["G_mid"] / Tm),
            ("case 2 after Tmin (G)", t2 + Tm, t3, (values["G_end"] - values["G_mid"]) / (T2 - Tm)),
        ]
    else:
        tau1, tau2 = values["tau1"], values["tau2"]
        arcs += [
            ("case 2 (G), f_bw arc", t2, t2 + tau1, fbw),
            ("case 2 (G), f_u arc", t2 + tau1, t2 + Tm + tau2, fu),
            ("case 2 (G), final f_bw arc", t2 + Tm + tau2, t3, fbw),
        ]
    if meet_L:
        arcs += [
            ("case 3 (I), f_bw arc", t3, t3 + pI, fbw),
            ("case 3 (I), f_u arc", t3 + pI, t3 + pI + sI, fu),
            ("case 3 (I), final f_bw arc", t3 + pI + sI, t3 + T3, fbw),
        ]
    else:
        arcs.append(("case 3 (I)", t3, t3 + T3, values["I_end"] / T3))
    for name, a, b, _ in arcs:
        if b < a:
            raise ParameterError(f"the {name} has negative length ({float(b - a):.3g})")
    for name, a, b, F in arcs:
        if b > a and not fr["f_bw"] <= F <= fr["f_u"]:
            raise ParameterError(
                f"the force of {name} is {float(F):.12g}, outside [f_bw, f_u] = "
                f"[{float(fr['f_bw']):.12g}, {float(fr['f_u']):.12g}]"
            )
    return [(a, b, F) for _, a, b, F in arcs if b > a]


def period_force(arcs, T, exact: bool = False) -> PiecewiseConstant:
    """The periodic signed force ``f`` from the half-period arcs (``f(t+T/2) = -f(t)``).

    ``exact=True`` keeps the breaks and values as Fractions (for the rational
    simulator); by default they are floats.
    """
    conv = Fraction if exact else float
    Th = Fraction(T) / 2
    if not exact:  # an arc shorter than the float spacing at its ends has no float extent
        ends = [Fraction(a) for a, _, _ in arcs[1:]] + [Th]
        arcs = [
            arc
            for arc, b in zip(arcs, ends, strict=True)
            if conv(Fraction(arc[0])) < conv(b) and conv(Fraction(arc[0]) + Th) < conv(b + Th)
        ]
    starts = [Fraction(a) for a, _, _ in arcs]
    breaks = [conv(a) for a in starts] + [conv(a + Th) for a in starts] + [conv(2 * Th)]
    values = [conv(F) for _, _, F in arcs] + [-conv(F) for _, _, F in arcs]
    return PiecewiseConstant(tuple(breaks), tuple(values), periodic=True)


#: The README's example point: the paper's constants (``T = 10, f_bw = 1, f_fw = 1/10,
#: f_u = 5``, as in :data:`wormsym.paper.reproduce.PAPER`) with ``L = 28`` attainable. The
#: built-in ``paper`` crawler model, the README's ``wormsym simulate`` line, tests
#: and benchmarks take it from here.
EXAMPLE_POINT = GaitParameters(
    T=10, f_bw=1, f_fw="1/10", f_u=5, L=28, T1="10/33", u1="15/4", v1="-655/132", Tmin="459/220"
)


@dataclass(frozen=True)
class GaitDesign:
    """The gait's force over one period, built from the derived values.

    Attributes
    ----------
    params : GaitParameters
        The point.
    kind : str
        ``"optimal"`` or ``"constant"``.
    values : dict
        The derived values with ``L_attainable``.
    arcs : list
        ``(start, end, F)`` on ``[0, T/2)``, exact fractions.
    meets_L : bool
        Whether H and I were placed so that ``E(T) = L``.
    """

    params: GaitParameters
    kind: str
    values: dict
    arcs: list
    meets_L: bool

    @property
    def force(self) -> PiecewiseConstant:
        """The periodic signed force over one period (floats)."""
        return period_force(self.arcs, self.params.T)

    @property
    def force_exact(self) -> PiecewiseConstant:
        """The same force with Fraction breaks and values."""
        return period_force(self.arcs, self.params.T, exact=True)

    @property
    def y0(self) -> tuple[float, float, float, float]:
        """``(0, 0, u1 - v1, u1 + v1)``: the state at ``t1 = 0``."""
        p = self.params
        return (0.0, 0.0, float(p.u1 - p.v1), float(p.u1 + p.v1))


@dataclass(frozen=True)
class EvaluationOptions:
    """How the pipeline evaluates the derived values: the arguments of :func:`evaluate_gait`.

    Attributes
    ----------
    arithmetic : str
        Exact rational evaluators (default) or the float ones with an error bound.
    check : bool
        Check the existence conditions of STEP 4 (``False`` needs rational arithmetic).
    strict : bool
        An unattainable ``L`` is an error.
    """

    arithmetic: Arithmetic = "rational"
    check: bool = True
    strict: bool = False


def build_gait(
    params: GaitParameters | Mapping,
    kind: str = "optimal",
    *,
    evaluation: EvaluationOptions = EvaluationOptions(),
    unattainable: str = "constant",
    values: dict | None = None,
) -> GaitDesign:
    """Evaluate the gait at ``params`` and build its force (the first two pipeline steps).

    Parameters are as in :func:`simulate_gait`.
    """
    p = _gait_parameters(params)
    if values is None:
        ev = evaluation
        values = evaluate_gait(p, ev.arithmetic, ev.check, ev.strict)
        if ev.arithmetic == "float":
            values = {k: v if k == "L_attainable" else Fraction(v) for k, v in values.items()}
    arcs = half_period_arcs(values, p.as_dict(), kind, unattainable=unattainable)
    meets_L = kind == "optimal" and (bool(values["L_attainable"]) or unattainable == "nearest")
    return GaitDesign(p, kind, values, arcs, meets_L)


@dataclass(frozen=True)
class GaitRun:
    """One pass of the pipeline: evaluate -> build the force -> simulate one period.

    Attributes
    ----------
    params : GaitParameters
        The point.
    kind : str
        ``"optimal"`` or ``"constant"``.
    values : dict
        The derived values (exact Fractions, or floats of the numeric evaluators as
        Fractions), with ``L_attainable``.
    arcs : list
        ``(start, end, F)`` on ``[0, T/2)``, exact fractions.
    force : PiecewiseConstant
        The periodic signed force over one period.
    y0 : tuple
        ``(0, d0, u1 - v1, u1 + v1)``.
    result : wormsym.simulate.SimulationResult
        One period simulated.
    meets_L : bool
        Whether H and I were placed so that ``E(T) = L``.
    """

    params: GaitParameters
    kind: str
    values: dict
    arcs: list
    force: PiecewiseConstant
    y0: tuple
    result: object
    meets_L: bool

    def summary(self) -> dict:
        """What ``wormsym simulate`` prints.

        :func:`wormsym.simulate.result.summary` over one period plus ``force, design,
        L_attainable, H_I, P_u`` (``P_u = W/(T X)``, ``None`` when ``X = 0``).
        """
        from wormsym.simulate.result import summary

        T = float(self.params.T)
        out = summary(self.result, T)  # type: ignore[arg-type]
        out["force"] = [
            {"start": float(a), "end": float(b), "F": float(F)} for a, b, F in self.arcs
        ]
        out["design"] = self.kind
        out["L_attainable"] = bool(self.values["L_attainable"])
        out["H_I"] = "meet E(T) = L" if self.meets_L else "constant"
        out["P_u"] = _power(out["W"], self.params.T, out["X"])
        return out


def _power(W: float, T: Number, X: float) -> float | None:
    """``P_u = W / (T X)`` from floats, in exact arithmetic (``T X`` may underflow).

    ``None`` when ``X = 0``; a :class:`ParameterError` when the quotient exceeds a double.
    """
    if X == 0:
        return None
    q = Fraction(W) / (Fraction(T) * Fraction(X))
    try:
        return float(q)
    except OverflowError:
        raise ParameterError(
            f"P_u = W/(T X) overflows floating point (W = {W:.6g}, T = {float(T):.6g}, X = {X:.6g})"
        ) from None


def _gait_parameters(params: GaitParameters | Mapping) -> GaitParameters:
    if isinstance(params, GaitParameters):
        return params
    return GaitParameters(**{k: params[k] for k in GAIT_NAMES})


def evaluate_gait(
    params: GaitParameters | Mapping,
    arithmetic: Arithmetic = "rational",
    check: bool = True,
    strict: bool = False,
) -> dict:
    """The derived values at ``params`` (and ``L_attainable``).

    ``arithmetic="rational"``: ``wormsym.numeric.evaluate_exact`` (exact Fractions, the
    generated evaluators; :func:`wormsym.export.exact.evaluate` is the same from the
    derivation); ``"float"``: the generated numeric evaluators
    (:func:`wormsym.numeric.evaluate_point`, always checked, from the exact inputs where
    the float path needs them), floats. ``strict``: an unattainable ``L`` is an error.
    """
    p = _gait_parameters(params)
    from wormsym import numeric

    if arithmetic == "rational":
        return numeric.evaluate_exact(p.as_dict(), check=check, strict=strict)

    if not check:
        raise ParameterError("check=False needs rational arithmetic (the float evaluators check)")
    vals = numeric.evaluate_point(**p.as_dict())
    if strict and not vals["L_attainable"]:
        raise ParameterError(
            unattainable_message(float(p.L), vals["E_min"], vals["E_max"])  # type: ignore[arg-type]
        )
    return vals


def simulate_gait(
    params: GaitParameters | Mapping,
    kind: str = "optimal",
    *,
    route: Route = "double",
    rtol: float = 1e-10,
    evaluation: EvaluationOptions = EvaluationOptions(),
    unattainable: str = "constant",
    d0: float = 0.0,
    values: dict | None = None,
) -> GaitRun:
    """THE pipeline: evaluate the gait, build its force, simulate one period.

    ``wormsym simulate``, :func:`simulate_design`, the reproduction and the tests all
    come through here.

    Parameters
    ----------
    params : GaitParameters or mapping
        ``T, f_bw, f_fw, f_u, L, T1, u1, v1, Tmin`` (numbers or strings like "9/4").
    kind : {"optimal", "constant"}
        The design (module docstring).
    route : {"double", "ivp"}
        The simulator's route (:data:`wormsym.model.params.Route`): the event-driven
        simulator in doubles (default) or ``solve_ivp``.
    rtol : float
        ``solve_ivp`` tolerance (``route="ivp"``).
    evaluation : EvaluationOptions
        The arithmetic, ``check`` and ``strict`` of :func:`evaluate_gait` (default: exact
        rational values, checked).
    unattainable : {"constant", "nearest"}
        As in :func:`half_period_arcs`.
    d0 : float
        ``d(t1)``: block 1 starts at 0, block 2 at ``d0``.
    values : dict, optional
        Values already evaluated at ``params`` (then ``evaluation`` is unused).
    """
    from wormsym.simulate import simulate

    g = build_gait(params, kind, evaluation=evaluation, unattainable=unattainable, values=values)
    p = g.params
    force = g.force
    y0 = (0.0, float(d0), float(p.u1 - p.v1), float(p.u1 + p.v1))
    result = simulate((p.f_fw, p.f_bw), force, y0, periods=1, route=route, rtol=rtol)
    return GaitRun(p, kind, g.values, g.arcs, force, y0, result, g.meets_L)


def simulate_design(
    params: GaitParameters | Mapping,
    kind: str = "optimal",
    unattainable: str = "constant",
    d0: float = 0.0,
    route: Route = "double",
):
    """:func:`simulate_gait` with the numeric evaluators; returns ``(arcs, result)``.

    Parameters
    ----------
    params : GaitParameters or mapping
        ``T, f_bw, f_fw, f_u, L, T1, u1, v1, Tmin`` (numbers or strings).
    kind, unattainable : str
        As in :func:`half_period_arcs`.
    d0 : float
        ``d(t1)``: block 1 starts at 0, block 2 at ``d0``.
    route : {"double", "ivp"}
        The simulator's route.

    Returns
    -------
    arcs : list
        ``(start, end, F)`` on the first half period.
    result : wormsym.simulate.SimulationResult
        One period from ``x1' = u1 - v1``, ``x2' = u1 + v1``.
    """
    if not isinstance(params, GaitParameters):
        params = {k: (float(v) if isinstance(v, float) else v) for k, v in params.items()}
    run = simulate_gait(
        params,
        kind,
        route=route,
        evaluation=EvaluationOptions("float"),
        unattainable=unattainable,
        d0=d0,
    )
    return run.arcs, run.result


# -- the built-in ``paper`` crawler model, generated -----------------------------------

#: the generated model file of the paper's worm (``wormsym simulate --model paper``)
PAPER_MODEL_FILE = "paper.toml"


def _toml_number(x: Fraction) -> str:
    """An exact TOML number: an integer, or a ``"p/q"`` string."""
    return str(x.numerator) if x.denominator == 1 else f'"{x.numerator}/{x.denominator}"'


def paper_model_source() -> str:
    """The text of the built-in ``paper`` model file (``wormsym/model/crawlers/paper.toml``).

    Two unit masses with the paper's friction; one actuator with one period of the
    optimal design (bang-bang G; H and I placed so that ``E(T) = L``) at
    :data:`EXAMPLE_POINT`, built by :func:`build_gait` (exact values); the blocks start
    at ``x = (0, 0)`` with ``x1' = u1 - v1``, ``x2' = u1 + v1``. The model layer reads the
    file as data (:func:`wormsym.model.crawler.paper_model`); a test fails when it is
    not this text (regenerate with :func:`write_paper_model`).
    """
    p = EXAMPLE_POINT
    f = build_gait(p, "optimal").force_exact
    segs = [
        (Fraction(b1) - Fraction(b0), Fraction(v))
        for b0, b1, v in zip(f.breaks, f.breaks[1:], f.values, strict=False)
    ]
    u1, v1 = Fraction(p.u1), Fraction(p.v1)
    n = _toml_number
    friction = [f"f_fw = {n(Fraction(p.f_fw))}", f"f_bw = {n(Fraction(p.f_bw))}"]
    block = ["[[block]]", "mass = 1", *friction]
    lines = [
        "# Generated by wormsym.design.paper_model_source(); do not edit (a test compares).",
        'name = "paper"',
        "description = \"Hyun & Verriest's two-piece worm, optimal force at the README's "
        'example point (T = 10, f_bw = 1, f_fw = 1/10, f_u = 5, L = 28)"',
        f"period = {n(Fraction(p.T))}",
        *block,
        *block,
        "[[actuator]]",
        "segments = [",
        *(f"  [{n(d)}, {n(v)}]," for d, v in segs),
        "]",
        "[initial]",
        "x = [0, 0]",
        f"v = [{n(u1 - v1)}, {n(u1 + v1)}]",
    ]
    return "\n".join(lines) + "\n"


def write_paper_model() -> Path:
    """Write :func:`paper_model_source` into the model layer's folder; return the path."""
    path = MODEL_DIR / PAPER_MODEL_FILE
    path.write_text(paper_model_source())
    return path
