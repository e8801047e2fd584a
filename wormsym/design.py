"""The actuator force of the paper's gait design, built from the derived values.

One period of ``f(t)`` (``t1 = 0``): cases 1-3 with ``f = +F`` on ``[0, T/2)``, and
``f(t) = -f(t - T/2)`` on ``[T/2, T)`` (the symmetric design). The magnitudes come
from the derived boundary values (:mod:`wormsym.boundary`):

``"constant"``
    ``F = H(t1+T1)/T1`` on case 1, ``F = I(t3+T3)/T3`` on case 3, and on case 2 the
    two constants ``G(t2+Tmin)/Tmin`` and ``(G(t2+T2) - G(t2+Tmin))/(T2 - Tmin)``
    that meet the internal-point condition ``eqn_G_internal``.
``"optimal"``
    the bang-bang ``G`` of ``eqn_optimal_G`` on case 2; when ``L`` is attainable, H and
    I each have one ``f_u`` arc (length ``sigma_H``/``sigma_I``, start ``p_H``/``p_I``,
    :func:`wormsym.excursion.attainable`) placed so that ``E(T) = L``; otherwise the
    constant H and I above (and ``E(T) != L``).
"""

from __future__ import annotations

from fractions import Fraction

from .params import ParameterError
from .simulate.force import PiecewiseConstant

KINDS = ("constant", "optimal")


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
        The output of :func:`wormsym.exact.evaluate` (``T2, T3, H_end, G_mid, G_end,
        I_end, tau1, tau2``).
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
    attainable = bool(values.get("L_attainable", False))
    meet_L = kind == "optimal" and (attainable or unattainable == "nearest")
    if meet_L:
        sH, sI = values["sigma_H"], values["sigma_I"]
        if attainable:
            pH, pI = values["p_H"], values["p_I"]
        else:  # the nearest end of [E_min, E_max]: lambda clipped to [0, 1]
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


def period_force(arcs, T) -> PiecewiseConstant:
    """The periodic signed force ``f`` from the half-period arcs (``f(t+T/2) = -f(t)``)."""
    Th = Fraction(T) / 2
    breaks = [float(a) for a, _, _ in arcs] + [float(b + Th) for b in (a for a, _, _ in arcs)]
    breaks.append(float(2 * Th))
    values = [float(F) for _, _, F in arcs] + [-float(F) for _, _, F in arcs]
    return PiecewiseConstant(tuple(breaks), tuple(values), periodic=True)


def simulate_design(
    params: dict,
    kind: str = "optimal",
    unattainable: str = "constant",
    d0: float = 0.0,
    method: str = "exact",
):
    """Evaluate the gait at ``params``, build its force and simulate one period.

    Parameters
    ----------
    params : dict
        ``T, f_bw, f_fw, f_u, L, T1, u1, v1, Tmin`` (numbers).
    kind, unattainable : str
        As in :func:`half_period_arcs`.
    d0 : float
        ``d(t1)``: block 1 starts at 0, block 2 at ``d0``.
    method : {"exact", "ivp"}
        Simulator route.

    Returns
    -------
    arcs : list
        ``(start, end, F)`` on the first half period.
    result : wormsym.simulate.SimulationResult
        One period from ``x1' = u1 - v1``, ``x2' = u1 + v1``.
    """
    from . import numeric
    from .simulate import simulate

    kw = {k: float(params[k]) for k in numeric.PARAMS}
    values: dict = {
        k: (v if k == "L_attainable" else Fraction(v))
        for k, v in numeric.evaluate_point(**kw).items()
    }
    prm = {k: Fraction(kw[k]) for k in ("T", "T1", "Tmin", "f_bw", "f_u")}
    arcs = half_period_arcs(values, prm, kind, unattainable=unattainable)
    y0 = (0.0, float(d0), kw["u1"] - kw["v1"], kw["u1"] + kw["v1"])
    result = simulate(
        (kw["f_fw"], kw["f_bw"]), period_force(arcs, prm["T"]), y0, periods=1, method=method
    )
    return arcs, result
