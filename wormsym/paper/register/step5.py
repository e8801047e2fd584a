"""Register, STEP 5, the solution to the second problem and the Discussion."""

from __future__ import annotations

import sympy as sp

from wormsym.derive.calculus import fraction_polys
from wormsym.model.symbols import JH, JI, T1, Tmin
from wormsym.paper import printed
from wormsym.paper.register.core import Check, Record

SECTION = "STEP 5 and problem 2"


def _degree_in_Tmin(expr: sp.Expr) -> int:
    """The degree in ``Tmin`` of a rational expression whose reduced denominator is free of it."""
    num, den = fraction_polys(expr)
    x = num.ring(Tmin)
    assert den.degree(x) == 0, den.as_expr()
    return num.degree(x)


RECORDS = (
    Record(
        "unlabelled:STEP5_quadratic",
        "STEP 5: P_u is a quadratic in Tmin",
        "agrees",
        "Derived: P_u = a Tmin^2 + b Tmin + c with a > 0 (f_u > f_bw), vertex "
        "Tmin = T(f_bw - f_fw)/(4 f_bw). The best Tmin is the vertex clipped to the part of "
        "the Tmin interval (eqn_bound_final_Tmin) where E(T) = L is attainable "
        "(wormsym.paper.second_problem.best_Tmin).",
        "tests/derive/test_optimal.py::test_P_u_is_convex_quadratic_in_Tmin",
        (
            Check(
                "degree of P_u in Tmin",
                lambda d: 2,
                lambda d: _degree_in_Tmin(d.optimal.P_u),
            ),
        ),
    ),
    Record(
        "unlabelled:STEP5_attainability",
        "STEP 5: 'by choosing F and I that satisfies eqn_excursion_compute_final_L, the first "
        "optimization problem is solved'",
        "erratum",
        "'F and I' is a typo for 'H and I'. The step states no condition, but admissible H and "
        "I meet E(T) = L only for L in [E_min, E_max] (wormsym.derive.optimal.attainable, in "
        "closed "
        "form); the paper's own simulation (L = 32.261, u_ratio = 0.2, v_ratio = 0.5) is "
        "outside it. Outside it the formula P_u (W_{T,T1} under E(T) = L, over T X) is the "
        "value of no gait: it falls below the friction floor f_fw/T of every periodic gait, "
        "even below 0 (T = 10, f_bw = 1, f_fw = 1/10, f_u = 5, L = 20, T1 = 1/3, u1 = 5, "
        "v1 = -6, Tmin = 2: W_T < 0, P_u = -0.0087; "
        "test_unattainable_L_work_is_no_gaits_work in tests/paper/test_register.py). Inside it "
        "P_u is the simulated P_u (tests/test_design.py).",
        "tests/derive/test_optimal.py::test_attainable_interval_brackets_random_H",
    ),
    Record(
        "unlabelled:problem2_V",
        "Problem 2: V is maximal at T1 = T rho/(1+rho)",
        "erratum",
        "dV/dT1 = beta > 0 holds at fixed u1, but T1 = T rho/(1+rho) is infeasible (T3 = 0, "
        "and the v1 interval is empty above T rho/(1+rho)(eta-1)/(eta+1)). u1 is bounded by "
        "eqn_bound_final_u, and V at the upper bound of u1 is T beta f_u/(4 alpha) for every "
        "T1: the maximum of V is reached along that edge for every feasible T1, not at a "
        "particular T1.",
        "tests/derive/test_optimal.py::test_problem2_V_claim",
        (
            Check(
                "claimed maximiser T1 vs the largest feasible T1",
                lambda d: printed.T1_BOUNDS[1],
                lambda d: d.bounds.T1_upper[1],
                False,
            ),
            Check("d V_max / d T1", lambda d: 0, lambda d: sp.diff(d.problem2.V_max, T1)),
        ),
    ),
    Record(
        "unlabelled:discussion_H_I",
        "Discussion: all admissible H, I meeting eqn_excursion_compute_final_L give the same power",
        "agrees",
        "W_{T,T1} under E(T) = L contains no integral of H or I.",
        "tests/test_design.py::test_complete_optimal_force_simulated",
        (
            Check(
                "d W_T_L / d J_H + d W_T_L / d J_I",
                lambda d: 0,
                lambda d: sp.diff(d.performance.W_T_L, JH) + sp.diff(d.performance.W_T_L, JI),
            ),
        ),
    ),
    Record(
        "unlabelled:discussion_singular",
        "Discussion: {t : lambda_i(t) = 0} contains two points, so no singular arc",
        "agrees",
        "The co-states are linear with rates -1 and +1 (never zero), so each vanishes at most "
        "once: one switch per phase.",
        "tests/paper/test_checks.py::test_lp_reproduces_bang_bang",
        (
            Check("|lambda1'|", lambda d: 1, lambda d: sp.Abs(d.optimal.lambda1_rate)),
            Check("|lambda2'|", lambda d: 1, lambda d: sp.Abs(d.optimal.lambda2_rate)),
        ),
    ),
)
