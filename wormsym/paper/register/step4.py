"""Register, STEP 4: the existence conditions on (u1, v1, Tmin, T1, eta)."""

from __future__ import annotations

import sympy as sp

from wormsym.model.symbols import H1, I3, T1, T3, G_end, G_mid, K, eta, f_bw, f_u, gamma
from wormsym.paper import printed
from wormsym.paper.register.core import Check, Derived, Record

SECTION = "STEP 4"

_MARGIN_NAMES = {
    "H": ("H >= f_bw T1", "H <= f_u T1"),
    "G(Tmin)": ("G(Tmin) >= f_bw Tmin", "G(Tmin) <= f_u Tmin"),
    "G(T2)-G(Tmin)": ("G(T2)-G(Tmin) >= f_bw (T2-Tmin)", "G(T2)-G(Tmin) <= f_u (T2-Tmin)"),
    "I": ("I >= f_bw T3", "I <= f_u T3"),
}


def _force_bounds(d: Derived) -> tuple[Check, ...]:
    b = d.boundary
    bv = {H1: b.H_end, G_mid: b.G_mid, G_end: b.G_end, I3: b.I_end}
    out = []
    for key, (lo, val, hi) in printed.FORCE_BOUNDS.items():
        lo_name, hi_name = _MARGIN_NAMES[key]
        out.append(
            Check(
                lo_name,
                lambda d, lo=lo, val=val: sp.sympify(val - lo).subs(bv),
                lambda d, n=lo_name: d.bounds.margins[n],
            )
        )
        out.append(
            Check(
                hi_name,
                lambda d, hi=hi, val=val: sp.sympify(hi - val).subs(bv),
                lambda d, n=hi_name: d.bounds.margins[n],
            )
        )
    return tuple(out)


def _tmin(d: Derived) -> tuple[Check, ...]:
    return tuple(
        Check(
            f"Tmin {side} {i + 1}",
            lambda d, pr=pr: pr.subs(gamma, printed.GAMMA),
            lambda d, dv=dv: dv,
        )
        for side, prs, dvs in (
            ("lower", printed.TMIN_LOWER, d.bounds.Tmin_lower),
            ("upper", printed.TMIN_UPPER, d.bounds.Tmin_upper),
        )
        for i, (pr, dv) in enumerate(zip(prs, dvs, strict=True))
    )


RECORDS = (
    Record(
        "unlabelled:force_bounds",
        "f_bw T1 <= H(t1+T1) <= f_u T1, f_bw Tmin <= G(t2+Tmin) <= f_u Tmin, "
        "f_bw (T2-Tmin) <= G(t2+T2) - G(t2+Tmin) <= f_u (T2-Tmin), f_bw T3 <= I(t3+T3) <= f_u T3",
        "agrees",
        "The eight bounds of the display before eqn_bound_final_u, with the boundary values of "
        "STEP 1. They are necessary and (a constant F reaches any value in range) sufficient; "
        "the text calls them necessary.",
        "tests/derive/test_bounds.py::test_bounds_by_sampling",
        more_checks=_force_bounds,
    ),
    Record(
        "eqn_bound_final_u",
        "beta(T(eta+rho)/(2(1+rho)) - T1) >= u1 >= beta(T/2 - T1)",
        "agrees",
        "",
        "tests/derive/test_bounds.py::test_bounds_by_sampling",
        (
            Check("u1 lower", lambda d: printed.U1_BOUNDS[0], lambda d: d.bounds.u1_lower[0]),
            Check("u1 upper", lambda d: printed.U1_BOUNDS[1], lambda d: d.bounds.u1_upper[0]),
        ),
    ),
    Record(
        "eqn_bound_final_v",
        "-K f_bw T1 - u1 <= v1 <= -2 f_bw T1 - u1, K = min{1+eta, (eta-1)T3/T1 - 1}",
        "erratum",
        "The upper bound and the 1+eta branch of K agree; the second branch of K has a "
        "spurious -1: I(t3+T3) <= f_u T3 gives v1 >= -(eta-1) f_bw T3 - u1, i.e. "
        "K = min{1+eta, (eta-1)T3/T1}. The printed bound wrongly excludes feasible gaits: "
        "it is stricter once (eta-1)T3/T1 - 1 < 1+eta, and its interval is empty for "
        "T1 > T rho/(1+rho) (eta-1)/(eta+2) (K < 2), while the derived one is empty only "
        "for T1 > T rho/(1+rho) (eta-1)/(eta+1). At the Simulations section's constants "
        "(eta = 5) these are T1r = 4/7 and 2/3 of figure 3's axis; in between, e.g. at "
        "T1r = 3/5, exact simulation gives a periodic six-mode gait with an admissible "
        "force, so figure 3 hatches from T1r = 2/3 on only.",
        "tests/derive/test_bounds.py::test_v1_bound_printed_excludes_feasible_gait; "
        "tests/derive/test_bounds.py::test_printed_K_empties_the_v1_interval_of_feasible_gaits; "
        "tests/app/test_reproduce.py::test_figure3_hatching_agrees_with_evaluate",
        (
            Check("v1 upper", lambda d: printed.V1_BOUNDS[1], lambda d: d.bounds.v1_upper[0]),
            Check(
                "v1 lower, K = 1 + eta",
                lambda d: printed.V1_BOUNDS[0].subs(K, 1 + eta),
                lambda d: d.bounds.v1_lower[0],
            ),
            Check(
                "v1 lower, K = (eta-1)T3/T1 - 1",
                lambda d: printed.V1_BOUNDS[0].subs(K, (eta - 1) * T3 / T1 - 1),
                lambda d: d.bounds.v1_lower[1],
                False,
            ),
        ),
    ),
    Record(
        "eqn_bound_final_Tmin",
        "max{gamma, T2(1+rho) - gamma eta} <= Tmin <= min{gamma eta, T2(1+rho/eta) - gamma}",
        "agrees",
        "gamma = (beta T1 + u1)/f_u as printed. These are the two sides of tau1 and of tau2 in "
        "[0, ...], of which STEP 3's text states only the upper ones.",
        "tests/derive/test_bounds.py::test_bounds_by_sampling",
        more_checks=_tmin,
    ),
    Record(
        "eqn_bound_final_T1",
        "0 < T1 < T rho/(1+rho)",
        "erratum",
        "Necessary (T3 > 0) but not sufficient, contrary to the text after it: the v1 "
        "interval is empty unless also T1 <= T rho/(1+rho) (eta-1)/(eta+1) (with the "
        "printed K, itself an erratum (eqn_bound_final_v): (eta-1)/(eta+2)). Figure 3 "
        "keeps the printed interval as its T1r axis and hatches from (eta-1)/(eta+1) on.",
        "tests/derive/test_bounds.py::test_T1_printed_interval_not_sufficient; "
        "tests/paper/test_reproduce.py::test_figure3_feasible_part_by_simulation",
        (
            Check(
                "T1 upper (T3 > 0)", lambda d: printed.T1_BOUNDS[1], lambda d: d.bounds.T1_upper[0]
            ),
            Check(
                "T1 upper (v1 interval not empty)",
                lambda d: printed.T1_BOUNDS[1],
                lambda d: d.bounds.T1_upper[1],
                False,
            ),
        ),
    ),
    Record(
        "eqn_bound_final_eta",
        "1 <= eta (and 'eta = f_u/f_bw >= 1' after it)",
        "erratum",
        "eta = 1 admits no gait: then F = f_bw is the only admissible force, H(t1+T1) = f_bw T1 "
        "and I(t3+T3) = f_bw T3, while STEP 1 needs I(t3+T3) - H(t1+T1) = c3 - c1 = "
        "T f_fw/(1+rho) = f_bw (T1 + T3), i.e. T1 = 0; accordingly the derived T1 interval "
        "(0, T rho/(1+rho) (eta-1)/(eta+1)) is empty at eta = 1. The condition is eta > 1 "
        "(tau1 and tau2 also divide by f_u - f_bw).",
        "tests/paper/test_register.py::test_eta_1_admits_no_gait",
        (
            Check("eta lower", lambda d: printed.ETA_LOWER, lambda d: sp.Integer(1)),
            Check(
                "largest T1 at eta = 1 (printed: T rho/(1+rho))",
                lambda d: printed.T1_BOUNDS[1],
                lambda d: d.bounds.T1_upper[1].subs(f_u, f_bw),
                False,
            ),
            Check(
                "I(t3+T3) - H(t1+T1) (STEP 1) vs f_bw (T3 - T1) (F = f_bw)",
                lambda d: d.boundary.I_end - d.boundary.H_end,
                lambda d: f_bw * (T3 - T1),
                False,
            ),
        ),
    ),
)
