"""The equation register: every label of the paper, printed form vs derived form.

Each :class:`Entry` records the paper's printed formula (from
:mod:`wormsym.printed`), the derived one, and a status:

``agrees``
    the printed form equals the derived form (a symbolic identity, checked by
    ``cancel`` in the primary symbols);
``erratum``
    the printed form differs; ``note`` says what differs and ``evidence`` names
    the independent check (a test) that settles which one is right;
``definition``
    the display defines a quantity or states the model (nothing to derive);
``not a formula``
    a figure or a table label.

Printed formulas that use ``T2, T3`` as symbols are compared with the derived
durations inserted (the paper's later formulas use the correct ``T2``; its printed
``eqn_T2`` is a separate erratum). Entries without a label in the source are
registered under ``unlabelled:...`` keys.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import sympy as sp

from . import boundary, bounds, excursion, gait, model, optimal, performance, printed
from .symbols import (
    H1,
    I3,
    JH,
    JI,
    T1,
    T2,
    T3,
    F,
    G_end,
    K,
    Tmin,
    eta,
    gamma,
    t,
    to_primary,
)

STATUSES = ("agrees", "erratum", "definition", "not a formula")


@dataclass(frozen=True)
class Comparison:
    """One printed-vs-derived pair; ``equal`` is computed, never typed in."""

    what: str
    printed: sp.Expr
    derived: sp.Expr
    expect_equal: bool = True  #: the register's claim; a test checks it against ``equal``

    @property
    def difference(self) -> sp.Expr:
        """``printed - derived`` in the primary symbols, cancelled."""
        return sp.cancel(sp.together(as_primary(self.printed) - as_primary(self.derived)))

    @property
    def equal(self) -> bool:
        """Whether the two agree identically."""
        return self.difference == 0


@dataclass(frozen=True)
class Entry:
    """One register entry (see the module docstring for the statuses)."""

    label: str
    title: str
    status: str
    note: str = ""
    evidence: str = ""
    comparisons: tuple[Comparison, ...] = field(default_factory=tuple)


def as_primary(expr: sp.Expr) -> sp.Expr:
    """A printed formula in the primary symbols, with the derived ``T2, T3`` inserted."""
    dur = gait.durations()
    return sp.sympify(to_primary(sp.sympify(expr))).subs({T2: dur[T2], T3: dur[T3]})


def _cmp(what: str, printed_expr: sp.Expr, derived_expr: sp.Expr, agree: bool = True) -> Comparison:
    return Comparison(what, sp.sympify(printed_expr), sp.sympify(derived_expr), agree)


#: every label of the paper's source, in order (the test suite checks this list against
#: the source itself, ``../shared/paper/*.txt`` or ``$WORMSYM_PAPER``)
PAPER_LABELS = (
    "fig_model eqn_dyn eqn_friction table_example tbl_cases eqn_cases_v eqn_cases_u "
    "eqn_cases_d fig_first_case fig_second_case fig_sim eqn_actuator eqn_T2 eqn_T3 eqn_X_P "
    "eqn_V_T eqn_P_U eqn_H eqn_G eqn_I eqn_H_bound eqn_G_bound eqn_I_bound eqn_H_bound_final "
    "eqn_G_bound_final eqn_I_bound_final eqn_excursion_compute eqn_excursion_compute_final "
    "eqn_excursion_compute_final_L eqn_G_internal eqn_V_final eqn_work eqn_work_final_L "
    "eqn_G_ham eqn_optimal_G eqn_bound_final_u eqn_bound_final_v eqn_bound_final_Tmin "
    "eqn_bound_final_T1 eqn_bound_final_eta fig_sim_P_U fig_opt_f fig_sim_x"
).split()


def find_paper() -> Path | None:
    """The paper's LaTeX source: ``$WORMSYM_PAPER``, else ``../shared/paper/*.txt``."""
    env = os.environ.get("WORMSYM_PAPER")
    if env:
        return Path(env)
    here = Path(__file__).resolve().parent.parent
    for cand in sorted((here.parent / "shared" / "paper").glob("*.txt")):
        return cand
    return None


def paper_labels(source: str) -> list[str]:
    """All label names of a LaTeX source, in order."""
    return re.findall(r"\\label\{([^}]*)\}", source)


@cache
def entries() -> tuple[Entry, ...]:
    """Build the register (runs the derivations once)."""
    g = gait.derive()
    b = boundary.derive()
    e = excursion.derive()
    pf = performance.derive()
    op = optimal.derive()
    bd = bounds.derive()
    p2 = optimal.problem2()
    m = model.modes()
    Fs = sp.Symbol("F", positive=True)
    sig = printed.sigma
    # eqn_cases_v: printed rates d v/dt (integral to t_i + T_i is constant in t)
    cv_printed = {c: sp.diff(ex, t) for c, ex in printed.CASES_V.items()}

    def upper_limit_t(ex: sp.Expr) -> sp.Expr:
        return ex.replace(
            lambda a: isinstance(a, sp.Integral),
            lambda a: sp.Integral(a.function, (sig, printed.ti, t)),
        )

    cv_intended = {
        c: sp.diff(upper_limit_t(ex), t).subs(F(t), Fs) for c, ex in printed.CASES_V.items()
    }
    x1dot_t3 = b.x1dot_t3.subs(H1, b.H_end)
    v_t4 = b.v_t4.subs({H1: b.H_end, G_end: b.G_end})
    h_derived_t1_0 = e.h
    Wsub = {H1: b.H_end, G_end: b.G_end, I3: b.I_end}
    out = [
        Entry("fig_model", "Fig. 1: the two-piece worm", "not a formula"),
        Entry(
            "eqn_dyn",
            "Newton's equations for the two blocks",
            "definition",
            "The model: -f + f_1 = m_1 x1'', f + f_2 = m_2 x2'' (m_i = 1); wormsym.model.newton.",
        ),
        Entry(
            "eqn_friction",
            "Asymmetric Coulomb friction law",
            "definition",
            "f_i = -f_fw (x_i' > 0), f_bw (x_i' < 0), f_0 at rest; wormsym.model.friction. "
            "At rest the friction is static (any value in [-f_fw, f_bw] that holds the block), "
            "which the simulator implements.",
        ),
        Entry(
            "table_example",
            "Caption label of TABLE I (same table as tbl_cases)",
            "not a formula",
        ),
        Entry(
            "tbl_cases",
            "TABLE I: the eight modes",
            "definition",
            "The case numbering of the sign combinations. Derived: u', v' of every case "
            "(wormsym.model.modes); cases 7 and 8 have both velocities negative, so u < 0, "
            "contradicting a forward gait (wormsym.model.impossible_cases).",
            "tests/test_model.py::test_cases_7_8_impossible",
        ),
        Entry(
            "eqn_cases_v",
            "v(t) in cases 1-6",
            "erratum",
            "Typo: the integral of |f| is printed from t_i to t_i + T_i, a constant; it must run "
            "from t_i to t (otherwise v' = +-alpha, not F +- alpha). With upper limit t every "
            "case agrees with Newton's equations.",
            "tests/test_model.py::test_modes_by_direct_newton",
            tuple(
                _cmp(f"dv/dt case {c} (as printed)", cv_printed[c], m[c].vdot.subs(Fs, F(t)), False)
                for c in range(1, 7)
            )
            + tuple(
                _cmp(f"dv/dt case {c} (upper limit t)", cv_intended[c], m[c].vdot)
                for c in range(1, 7)
            ),
        ),
        Entry(
            "eqn_cases_u",
            "u(t) in cases 1-6",
            "agrees",
            "",
            "tests/test_model.py::test_modes_by_direct_newton",
            tuple(_cmp(f"du/dt case {c}", printed.CASES_UDOT[c], m[c].udot) for c in range(1, 7)),
        ),
        Entry(
            "eqn_cases_d",
            "d(t) = 2 int v + d_i",
            "erratum",
            "Typo as in eqn_cases_v: the integral must run from t_i to t, not to t_i + T_i "
            "(d' = 2v follows from d = x2 - x1 and v = (x2' - x1')/2).",
            "tests/test_model.py::test_closed_forms_constant_F",
        ),
        Entry("fig_first_case", "Fig. 2(a): (v, u) plane", "not a formula"),
        Entry("fig_second_case", "Fig. 2(b): (d, v) plane", "not a formula"),
        Entry(
            "fig_sim",
            "Fig. 2: a periodic orbit, |f| = 5, (v, u, d)(t1) = (-3, 1, 10), rho = 0.5",
            "not a formula",
        ),
        Entry(
            "eqn_actuator",
            "|f| = F on a period, f(t + T) = f(t)",
            "definition",
        ),
        Entry(
            "eqn_T2",
            "T2 = (T/2)(1+rho)/(1-rho)",
            "erratum",
            "The fraction is inverted: T2 = (T/2)(1-rho)/(1+rho). The printed value exceeds T/2 "
            "for 0 < rho < 1, so T1 + T2 + T3 = T/2 would force T1 + T3 < 0; the paper's own c2 "
            "and its claim T2 = (1-rho)/(2 rho) (T1 + T3) use the derived value.",
            "tests/test_gait.py::test_T2_printed_is_infeasible",
            (_cmp("T2", printed.T2_PRINTED, g.T2, False),),
        ),
        Entry(
            "eqn_T3",
            "T3 = (T/2)(2 rho/(1+rho)) - T1",
            "agrees",
            "",
            "tests/test_gait.py::test_T3_from_sequence",
            (_cmp("T3", printed.T3_PRINTED, g.T3),),
        ),
        Entry(
            "eqn_X_P",
            "X = int u, P = (1/T) int F v",
            "definition",
            "P uses F v, i.e. half the actuator's mechanical power 2 f v; see "
            "wormsym.performance (work convention).",
        ),
        Entry("eqn_V_T", "V = X / T", "definition"),
        Entry("eqn_P_U", "P_u = P / X", "definition"),
        Entry("eqn_H", "H(t) = int_{t1}^t F", "definition"),
        Entry("eqn_G", "G(t) = int_{t2}^t F", "definition"),
        Entry("eqn_I", "I(t) = int_{t3}^t F", "definition"),
        Entry(
            "eqn_H_bound",
            "x2'(t2) = H(t1+T1) + f_bw T1 + (u1+v1) = 0",
            "agrees",
            "",
            "tests/test_boundary.py::test_boundary_by_direct_integration",
            (_cmp("x2'(t2)", printed.H_BOUND, b.x2dot_t2),),
        ),
        Entry(
            "eqn_G_bound",
            "x1'(t3) = -G(t2+T2) - f_fw T2 + (2u1 + 2 beta T1) = 0",
            "agrees",
            "",
            "tests/test_boundary.py::test_boundary_by_direct_integration",
            (_cmp("x1'(t3)", printed.G_BOUND, x1dot_t3),),
        ),
        Entry(
            "eqn_I_bound",
            "v(t4) = ... = -v1",
            "erratum",
            "Typos in the intermediate lines: the left side is printed as vdot(t4) for v(t4), and "
            "the second line has -f_bw T1 where +f_bw T1 is right (beta T1 - alpha T3 - f_fw T2 "
            "= f_bw T1 - T f_fw/(1+rho)). The final eqn_I_bound_final is unaffected.",
            "tests/test_boundary.py::test_boundary_by_direct_integration",
            (
                _cmp("v(t4), line 1", printed.I_BOUND_LINE1, v_t4),
                _cmp("v(t4), line 2", printed.I_BOUND_LINE2, v_t4, False),
            ),
        ),
        Entry(
            "eqn_H_bound_final",
            "H(t1+T1) = -f_bw T1 + c1, c1 = -(u1+v1)",
            "agrees",
            "",
            "tests/test_boundary.py::test_boundary_by_direct_integration",
            (_cmp("H(t1+T1)", printed.H_END, b.H_end), _cmp("c1", printed.c1, b.c1)),
        ),
        Entry(
            "eqn_G_bound_final",
            "G(t2+T2) = 2 beta T1 + c2",
            "agrees",
            "",
            "tests/test_boundary.py::test_boundary_by_direct_integration",
            (_cmp("G(t2+T2)", printed.G_END, b.G_end), _cmp("c2", printed.c2, b.c2)),
        ),
        Entry(
            "eqn_I_bound_final",
            "I(t3+T3) = -f_bw T1 + c3",
            "agrees",
            "",
            "tests/test_boundary.py::test_boundary_by_direct_integration",
            (_cmp("I(t3+T3)", printed.I_END, b.I_end), _cmp("c3", printed.c3, b.c3)),
        ),
        Entry(
            "eqn_excursion_compute",
            "E(T) = 2 int_{t2+Tmin}^{t5+Tmax} v = 2(-int_{t1}^{t2+Tmin} v + int_{t2+Tmin}^{t4} v)",
            "agrees",
            "d is minimal at t2+Tmin and maximal at t5+Tmax, Tmax = Tmin, by the signs of v "
            "(v < 0 in case 1, v' = F > 0 in case 2, v > 0 in case 3) and v(t + T/2) = -v(t).",
            "tests/test_excursion.py::test_excursion_by_direct_integration",
        ),
        Entry(
            "eqn_excursion_compute_final",
            "E(T) = 2h + 2(int I - int H) - 2(int_a G - int_b G)",
            "erratum",
            "The structure (coefficients of the integrals of H, G, I) agrees, but the printed "
            "integrand of case 2 has the constant -alpha T1 - u1; it is v(t2) = -(beta T1 + u1), "
            "since x2'(t2) = u(t2) + v(t2) = 0 and u(t2) = u1 + beta T1 (with -alpha T1 - u1, "
            "x2'(t2) = -f_fw T1). h computed from the printed integrands therefore differs from "
            "the derived h by (alpha - beta) T1 (2 Tmin - T2) = f_fw T1 (2 Tmin - T2). "
            "The paper never prints h.",
            "tests/test_excursion.py::test_h_printed_integrand_fails",
            (
                _cmp("E(T) structure", printed.E_STRUCTURE.subs(printed.h_sym, e.h), e.E),
                _cmp(
                    "h (from the printed integrands, t1 = 0)",
                    printed.H_FUNCTION,
                    h_derived_t1_0,
                    False,
                ),
            ),
        ),
        Entry(
            "eqn_excursion_compute_final_L",
            "int I - int H = L/2 - h + int_a G - int_b G",
            "agrees",
            "With h as derived.",
            "tests/test_excursion.py::test_excursion_by_direct_integration",
            (_cmp("J_I - J_H", printed.D_IH.subs(printed.h_sym, e.h), e.D_IH),),
        ),
        Entry(
            "eqn_G_internal",
            "G(t2+Tmin) = beta T1 + u1",
            "agrees",
            "The sentence before it writes int_{t2}^{t2+T} F for int_{t2}^{t2+Tmin} F (typo).",
            "tests/test_boundary.py::test_boundary_by_direct_integration",
            (_cmp("G(t2+Tmin)", printed.G_MID, b.G_mid),),
        ),
        Entry(
            "eqn_V_final",
            "V = u1 + beta T1 - T f_fw beta / (4 alpha)",
            "agrees",
            "",
            "tests/test_performance.py::test_X_by_direct_integration",
            (_cmp("V", printed.V, pf.V), _cmp("X", printed.X, pf.X)),
        ),
        Entry(
            "eqn_work",
            "W_{T/2} = int F v = W1 + W2 + W3",
            "definition",
            "The paper's work is half the actuator's mechanical work; it equals half the "
            "energy friction dissipates per period (checked symbolically).",
            "tests/test_performance.py::test_energy_balance",
        ),
        Entry(
            "unlabelled:W1_W2_W3",
            "W1, W2, W3 by integration by parts (display after eqn_work)",
            "agrees",
            "The substitution limits are printed as H(0)..H(t1+T1), G(0)..G(t1+T1), "
            "I(0)..I(t1+T1) (typos for the case's own start and end); the results agree.",
            "tests/test_performance.py::test_work_by_direct_integration",
            (
                _cmp("W1", printed.W1, pf.W1),
                _cmp("W2", printed.W2.subs(Wsub), pf.W2.subs(Wsub)),
                _cmp("W3", printed.W3.subs(Wsub), pf.W3.subs(Wsub)),
            ),
        ),
        Entry(
            "eqn_work_final_L",
            "W_{T,T1} = 2 W_const + alpha L - 2 alpha h + 2 alpha (int_a G - int_b G)",
            "agrees",
            "With W_const and h as derived.",
            "tests/test_performance.py::test_work_by_direct_integration",
            (
                _cmp(
                    "W_{T,T1}",
                    printed.W_T_L.subs({printed.W_const_sym: pf.W_const, printed.h_sym: e.h}),
                    pf.W_T_L,
                ),
            ),
        ),
        Entry(
            "eqn_G_ham",
            "G as a composition of two dynamics; Hamiltonians H^1 = G + lambda1 F, "
            "H^2 = G - lambda2 F",
            "erratum",
            "Notation: the display writes G = F, then G = -F, for the two phases. H^2 = G - "
            "lambda2 F is the Hamiltonian of min int G with G' = -F; the actual second phase is "
            "min -int G with G' = F (Hamiltonian -G + lambda F, lambda' = +1). Both lead to "
            "F = f_u then f_bw on [t2+Tmin, t3], so eqn_optimal_G is unaffected.",
            "tests/test_optimal.py::test_bang_bang_beats_random_admissible",
        ),
        Entry(
            "unlabelled:tau1",
            "tau1 and its condition",
            "agrees",
            "Both printed lines agree; tau1 in [0, Tmin] iff gamma <= Tmin <= gamma eta.",
            "tests/test_optimal.py::test_tau_by_direct_integration",
            (
                _cmp("tau1", printed.TAU1, op.tau1),
                _cmp("tau1, line 2", printed.TAU1_LINE2, op.tau1),
                _cmp(
                    "Tmin upper bound for tau1 <= Tmin",
                    printed.TAU1_CONDITION_UPPER,
                    op.tau1_Tmin_range[1],
                ),
            ),
        ),
        Entry(
            "unlabelled:tau2",
            "tau2 and its condition",
            "erratum",
            "The first printed line agrees; the second has -alpha T2 where -f_fw T2 is right "
            "(they agree only for rho = 1), and so does the printed condition "
            "Tmin <= T2 + (alpha T2 - beta T1 - u1)/f_u: the right one is "
            "T2 + (f_fw T2 - beta T1 - u1)/f_u = T2 (1 + rho/eta) - gamma, as in STEP 4.",
            "tests/test_optimal.py::test_tau_by_direct_integration",
            (
                _cmp("tau2", printed.TAU2, op.tau2),
                _cmp("tau2, line 2", printed.TAU2_LINE2, op.tau2, False),
                _cmp(
                    "Tmin upper bound for tau2 <= T2 - Tmin",
                    printed.TAU2_CONDITION_UPPER,
                    op.tau2_Tmin_range[1],
                    False,
                ),
            ),
        ),
        Entry(
            "eqn_optimal_G",
            "optimal F on case 2: f_bw, f_u, f_bw",
            "erratum",
            "Typo in the last arc: printed [t2 + tau2, t2 + T2]; it starts where the f_u arc ends, "
            "at t2 + Tmin + tau2 (tau2 is measured from t2 + Tmin).",
            "tests/test_optimal.py::test_tau_by_direct_integration",
            (
                _cmp(
                    "start of the last f_bw arc",
                    printed.OPTIMAL_G_ARCS[2][1],
                    printed.OPTIMAL_G_ARCS[1][2],
                    False,
                ),
            ),
        ),
        Entry(
            "eqn_bound_final_u",
            "beta(T(eta+rho)/(2(1+rho)) - T1) >= u1 >= beta(T/2 - T1)",
            "agrees",
            "",
            "tests/test_bounds.py::test_bounds_by_sampling",
            (
                _cmp("u1 lower", printed.U1_BOUNDS[0], bd.u1_lower[0]),
                _cmp("u1 upper", printed.U1_BOUNDS[1], bd.u1_upper[0]),
            ),
        ),
        Entry(
            "eqn_bound_final_v",
            "-K f_bw T1 - u1 <= v1 <= -2 f_bw T1 - u1, K = min{1+eta, (eta-1)T3/T1 - 1}",
            "erratum",
            "The upper bound and the 1+eta branch of K agree; the second branch of K has a "
            "spurious -1: I(t3+T3) <= f_u T3 gives v1 >= -(eta-1) f_bw T3 - u1, i.e. "
            "K = min{1+eta, (eta-1)T3/T1}. The printed bound wrongly excludes feasible gaits.",
            "tests/test_bounds.py::test_v1_bound_printed_excludes_feasible_gait",
            (
                _cmp("v1 upper", printed.V1_BOUNDS[1], bd.v1_upper[0]),
                _cmp(
                    "v1 lower, K = 1 + eta", printed.V1_BOUNDS[0].subs(K, 1 + eta), bd.v1_lower[0]
                ),
                _cmp(
                    "v1 lower, K = (eta-1)T3/T1 - 1",
                    printed.V1_BOUNDS[0].subs(K, (eta - 1) * T3 / T1 - 1),
                    bd.v1_lower[1],
                    False,
                ),
            ),
        ),
        Entry(
            "eqn_bound_final_Tmin",
            "max{gamma, T2(1+rho) - gamma eta} <= Tmin <= min{gamma eta, T2(1+rho/eta) - gamma}",
            "agrees",
            "",
            "tests/test_bounds.py::test_bounds_by_sampling",
            tuple(
                _cmp(f"Tmin {side} {i + 1}", pr.subs(gamma, printed.GAMMA), dv)
                for side, prs, dvs in (
                    ("lower", printed.TMIN_LOWER, bd.Tmin_lower),
                    ("upper", printed.TMIN_UPPER, bd.Tmin_upper),
                )
                for i, (pr, dv) in enumerate(zip(prs, dvs, strict=True))
            ),
        ),
        Entry(
            "eqn_bound_final_T1",
            "0 < T1 < T rho/(1+rho)",
            "erratum",
            "Necessary (T3 > 0) but not sufficient, contrary to the text after it: the v1 "
            "interval is empty unless also T1 <= T rho/(1+rho) (eta-1)/(eta+1) (with the "
            "printed K: (eta-1)/(eta+2)).",
            "tests/test_bounds.py::test_T1_printed_interval_not_sufficient",
            (
                _cmp("T1 upper (T3 > 0)", printed.T1_BOUNDS[1], bd.T1_upper[0]),
                _cmp(
                    "T1 upper (v1 interval not empty)", printed.T1_BOUNDS[1], bd.T1_upper[1], False
                ),
            ),
        ),
        Entry(
            "eqn_bound_final_eta",
            "1 <= eta",
            "agrees",
            "From F in [f_bw, f_u]; the bang-bang solution needs eta > 1 (tau1, tau2 divide by "
            "f_u - f_bw).",
            "",
            (_cmp("eta lower", printed.ETA_LOWER, sp.Integer(1)),),
        ),
        Entry("fig_sim_P_U", "Fig. 3: P_u over (T1r, Tminr)", "not a formula"),
        Entry("fig_opt_f", "Fig. 4: the optimal force", "not a formula"),
        Entry("fig_sim_x", "Fig. 5: x1, x2 and the centre of mass", "not a formula"),
        Entry(
            "unlabelled:STEP5_quadratic",
            "STEP 5: P_u is a quadratic in Tmin",
            "agrees",
            "Derived: P_u = a Tmin^2 + b Tmin + c with a > 0 (f_u > f_bw), vertex "
            "Tmin = T(f_bw - f_fw)/(4 f_bw); the optimum is the vertex clipped to the Tmin "
            "bounds (wormsym.optimal).",
            "tests/test_optimal.py::test_P_u_is_convex_quadratic_in_Tmin",
            (_cmp("degree of P_u in Tmin", 2, sp.Poly(sp.cancel(op.P_u), Tmin).degree()),),
        ),
        Entry(
            "unlabelled:problem2_V",
            "Problem 2: V is maximal at T1 = T rho/(1+rho)",
            "erratum",
            "dV/dT1 = beta > 0 holds at fixed u1, but T1 = T rho/(1+rho) is infeasible (T3 = 0, "
            "and the v1 interval is empty above T rho/(1+rho)(eta-1)/(eta+1)). u1 is bounded by "
            "eqn_bound_final_u, and V at the upper bound of u1 is T beta f_u/(4 alpha) for every "
            "T1: the maximum of V is reached along that edge for every feasible T1, not at a "
            "particular T1.",
            "tests/test_optimal_checks.py::test_problem2_V_claim",
            (
                _cmp(
                    "claimed maximiser T1 vs the largest feasible T1",
                    printed.T1_BOUNDS[1],
                    bd.T1_upper[1],
                    False,
                ),
                _cmp("d V_max / d T1", 0, sp.diff(p2.V_max, T1)),
            ),
        ),
        Entry(
            "unlabelled:discussion_H_I",
            "Discussion: all admissible H, I meeting eqn_excursion_compute_final_L give the same "
            "power",
            "agrees",
            "W_{T,T1} under E(T) = L contains no integral of H or I.",
            "tests/test_optimal_checks.py::test_complete_optimal_force_simulated",
            (
                _cmp(
                    "d W_T_L / d J_H + d W_T_L / d J_I",
                    0,
                    sp.diff(pf.W_T_L, JH) + sp.diff(pf.W_T_L, JI),
                ),
            ),
        ),
        Entry(
            "unlabelled:T2_ratio",
            "T2 = (1-rho)/(2 rho) (T1 + T3) from u(t1+T) = u(t1)",
            "agrees",
            "",
            "tests/test_gait.py::test_T3_from_sequence",
            (_cmp("T2/(T1+T3)", printed.T2_CLAIM_RATIO, g.T2_over_T1_plus_T3),),
        ),
    ]
    return tuple(out)


def by_label() -> dict[str, Entry]:
    """The register as ``{label: entry}``."""
    return {en.label: en for en in entries()}


def table(width: int = 100) -> str:
    """The register as a plain-text table: label, status, and the note (wrapped)."""
    import textwrap

    head = f"{'label':32s} {'status':14s} "
    rows = [head + "title / what differs", "-" * width]
    for en in entries():
        text = en.title + (f" -- {en.note}" if en.note else "")
        wrapped = textwrap.wrap(text, width - len(head)) or [""]
        rows.append(f"{en.label:32s} {en.status:14s} {wrapped[0]}")
        rows.extend(" " * len(head) + w for w in wrapped[1:])
    return "\n".join(rows)
