"""Register, STEP 3: the Pontryagin solution for G on case 2."""

from __future__ import annotations

import sympy as sp

from wormsym.model.symbols import T1, G_mid, tau1, tau2
from wormsym.paper import printed
from wormsym.paper.register.core import Check, Derived, Record

SECTION = "STEP 3"

_TAU = "tests/derive/test_optimal.py::test_tau_by_direct_integration"


def _at_tau(expr: sp.Expr, d: Derived) -> sp.Expr:
    return sp.sympify(expr).subs(
        {tau1: d.optimal.tau1, tau2: d.optimal.tau2, G_mid: d.boundary.G_mid}
    )


def _switch(d: Derived, k: int) -> sp.Expr:
    """The k-th switching time (local time s = t - t2) of the derived optimal force."""
    return d.optimal.force.args[k].cond.rhs


RECORDS = (
    Record(
        "eqn_G_ham",
        "G as a composition of two dynamics; Hamiltonians H^1 = G + lambda1 F, H^2 = G - lambda2 F",
        "erratum",
        "Notation: the display writes G = F, then G = -F, for the two phases (G' = F on both). "
        "H^2 = G - lambda2 F is the Hamiltonian of min int G with G' = -F; the actual second "
        "phase is min -int G with G' = F (Hamiltonian -G + lambda F, lambda' = +1). Both lead "
        "to F = f_u then f_bw on [t2+Tmin, t3], so eqn_optimal_G is unaffected.",
        "tests/derive/test_optimal.py::test_bang_bang_beats_random_admissible",
        (
            Check(
                "lambda1' (H^1)",
                lambda d: printed.LAMBDA_RATES[0],
                lambda d: d.optimal.lambda1_rate,
            ),
            Check(
                "lambda2' (H^2 as printed vs -G + lambda F)",
                lambda d: printed.LAMBDA_RATES[1],
                lambda d: d.optimal.lambda2_rate,
                False,
            ),
        ),
    ),
    Record(
        "unlabelled:costates",
        "lambda1(t) = -t + tau1, lambda2(t) = -t + tau2 'for some constant'",
        "erratum",
        "Notation: these vanish at t = tau1 and t = tau2 (absolute time), but tau1 and tau2 are "
        "then used as durations: F_1 switches at t2 + tau1 and the f_u arc of F_2 ends at "
        "t2 + Tmin + tau2 (the tau formulas). Consistent: lambda1 = tau1 - (t - t2), "
        "lambda2 = tau2 - (t - t2 - Tmin).",
        _TAU,
        (
            Check(
                "zero of lambda1 (t1 = 0)",
                lambda d: _at_tau(printed.LAMBDA_ZEROS[0], d),
                lambda d: T1 + _switch(d, 0),
                False,
            ),
        ),
    ),
    Record(
        "unlabelled:tau1",
        "G(t2+Tmin) = f_bw tau1 + (Tmin - tau1) f_u = beta T1 + u1, tau1, F_1, and the "
        "condition 'if Tmin <= (beta T1 + u1)/f_bw'",
        "erratum",
        "The display of G(t2+Tmin), both lines of tau1 and F_1 (f_bw on [t2, t2+tau1], f_u "
        "after) agree. The condition gives one side only: tau1 <= Tmin iff Tmin <= gamma eta "
        "(printed), but tau1 >= 0 needs also Tmin >= gamma = (beta T1 + u1)/f_u. Below gamma even "
        "F = f_u on the whole of [t2, t2+Tmin] leaves v(t2+Tmin) < 0: no admissible G. STEP 4 "
        "(eqn_bound_final_Tmin) has both sides.",
        "tests/paper/test_register.py::test_tau1_condition_needs_its_lower_side",
        (
            Check(
                "G(t2+Tmin), line 2 (bang-bang)",
                lambda d: _at_tau(printed.G_MID_LINES[0], d),
                lambda d: d.boundary.G_mid,
            ),
            Check(
                "G(t2+Tmin), line 3", lambda d: printed.G_MID_LINES[1], lambda d: d.boundary.G_mid
            ),
            Check("tau1", lambda d: printed.TAU1, lambda d: d.optimal.tau1),
            Check("tau1, line 2", lambda d: printed.TAU1_LINE2, lambda d: d.optimal.tau1),
            Check(
                "F_1: end of the f_bw arc",
                lambda d: _at_tau(printed.F1_ARCS[0][2], d),
                lambda d: _switch(d, 0),
            ),
            Check(
                "Tmin upper bound for tau1 <= Tmin",
                lambda d: printed.TAU1_CONDITION_UPPER,
                lambda d: d.optimal.tau1_Tmin_range[1],
            ),
            Check(
                "Tmin lower bound for tau1 >= 0 (printed: none)",
                lambda d: printed.TAU1_CONDITION_LOWER,
                lambda d: d.optimal.tau1_Tmin_range[0],
                False,
            ),
        ),
    ),
    Record(
        "unlabelled:G_end_display",
        "G(t2+T2) = int_{t2}^{t2+Tmin} F + G(t2+Tmin) = f_u tau2 + (T2-(Tmin+tau2)) f_bw + "
        "beta T1 + u1 = 2 beta T1 + c2",
        "erratum",
        "Line 1 integrates F over the wrong interval: int_{t2}^{t2+Tmin} F is G(t2+Tmin) itself, "
        "so the line reads 2 G(t2+Tmin); it must be int_{t2+Tmin}^{t2+T2} F + G(t2+Tmin). "
        "Lines 2 and 3 agree (line 2 integrates the right interval).",
        "tests/paper/test_register.py::test_G_end_display_integrates_the_second_phase",
        (
            Check(
                "G(t2+T2), line 1",
                lambda d: _at_tau(printed.G_END_LINES[0], d),
                lambda d: d.boundary.G_end,
                False,
            ),
            Check(
                "G(t2+T2), line 2",
                lambda d: _at_tau(printed.G_END_LINES[1], d),
                lambda d: d.boundary.G_end,
            ),
            Check("G(t2+T2), line 3", lambda d: printed.G_END_LINES[2], lambda d: d.boundary.G_end),
        ),
    ),
    Record(
        "unlabelled:tau2",
        "tau2 and its condition 'if Tmin <= T2 + (alpha T2 - beta T1 - u1)/f_u'",
        "erratum",
        "The first printed line agrees (f_b read as f_bw); the second has -alpha T2 where "
        "-f_fw T2 is right (they agree only for rho = 1), and so does the printed condition: "
        "the right upper side is T2 + (f_fw T2 - beta T1 - u1)/f_u = T2 (1 + rho/eta) - gamma. "
        "The condition also lacks its lower side: tau2 >= 0 iff Tmin >= T2 (1 + rho) - gamma "
        "eta; below it even F = f_bw on [t2+Tmin, ...] stops block 1 before t2 + T2. STEP 4 "
        "(eqn_bound_final_Tmin) has both sides.",
        "tests/paper/test_register.py::test_tau2_condition_needs_its_lower_side",
        (
            Check("tau2", lambda d: printed.TAU2, lambda d: d.optimal.tau2),
            Check("tau2, line 2", lambda d: printed.TAU2_LINE2, lambda d: d.optimal.tau2, False),
            Check(
                "Tmin upper bound for tau2 <= T2 - Tmin",
                lambda d: printed.TAU2_CONDITION_UPPER,
                lambda d: d.optimal.tau2_Tmin_range[1],
                False,
            ),
            Check(
                "Tmin lower bound for tau2 >= 0 (printed: none)",
                lambda d: printed.TAU2_CONDITION_LOWER,
                lambda d: d.optimal.tau2_Tmin_range[0],
                False,
            ),
        ),
    ),
    Record(
        "unlabelled:F2",
        "F_2 = f_u on [t2+Tmin, t2+tau2], f_bw on [t2+tau2, t2+T2]",
        "erratum",
        "tau2 is the length of the f_u arc from t2 + Tmin (the tau2 formula), so the switch is "
        "at t2 + Tmin + tau2, not t2 + tau2 (the same typo as the last arc of eqn_optimal_G).",
        _TAU,
        (
            Check(
                "end of the f_u arc",
                lambda d: _at_tau(printed.F2_ARCS[0][2], d),
                lambda d: _switch(d, 1),
                False,
            ),
        ),
    ),
    Record(
        "eqn_optimal_G",
        "optimal F on case 2: f_bw, f_u, f_bw",
        "erratum",
        "Typo in the last arc: printed [t2 + tau2, t2 + T2]; it starts where the f_u arc ends, "
        "at t2 + Tmin + tau2 (tau2 is measured from t2 + Tmin).",
        _TAU,
        (
            Check(
                "start of the last f_bw arc",
                lambda d: _at_tau(printed.OPTIMAL_G_ARCS[2][1], d),
                lambda d: _switch(d, 1),
                False,
            ),
            Check(
                "end of the f_u arc",
                lambda d: _at_tau(printed.OPTIMAL_G_ARCS[1][2], d),
                lambda d: _switch(d, 1),
            ),
        ),
    ),
)
