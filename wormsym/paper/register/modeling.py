"""Register, section "Modeling": Newton's equations, friction, the eight modes, the gait."""

from __future__ import annotations

import sympy as sp

from wormsym.derive import gait
from wormsym.model.symbols import T1, T3, F, f_bw, f_fw, t
from wormsym.paper import printed
from wormsym.paper.examples import figure2_conditions
from wormsym.paper.register.core import Check, Derived, Record

SECTION = "Modeling"

_Fs = sp.Symbol("F", positive=True)
_c = sp.Symbol("c", positive=True)  #: a constant actuator magnitude
_epos, _bpos = sp.symbols("e_pos b_pos", positive=True)
_Fpos = f_bw.subs(f_bw, f_fw + _bpos) + _epos  # F = f_bw + e with f_bw = f_fw + b


def _fig2():
    return figure2_conditions()


def _max_acc(d: Derived) -> sp.Expr:
    """The largest |x_i''| over cases 1-6 at F = f_bw + e, f_bw = f_fw + b (e, b > 0)."""
    accs = [a for c in range(1, 7) for a in (d.modes[c].x1dd, d.modes[c].x2dd)]
    sub = {_Fs: f_bw + _epos}
    return sp.simplify(sp.Max(*(sp.Abs(a.subs(sub)) for a in accs)).subs(f_bw, f_fw + _bpos))


def _upper_limit_t(ex: sp.Expr) -> sp.Expr:
    return ex.replace(
        lambda a: isinstance(a, sp.Integral),
        lambda a: sp.Integral(a.function, (printed.sigma, printed.ti, t)),
    )


def _cases_v(d: Derived) -> tuple[Check, ...]:
    """eqn_cases_v: the printed rates dv/dt, as printed and with the upper limit t."""
    out = []
    for c in range(1, 7):
        ex = printed.CASES_V[c]
        out.append(
            Check(
                f"dv/dt case {c} (as printed)",
                lambda d, ex=ex: sp.diff(ex, t),
                lambda d, c=c: d.modes[c].vdot.subs(_Fs, F(t)),
                False,
            )
        )
    for c in range(1, 7):
        ex = printed.CASES_V[c]
        out.append(
            Check(
                f"dv/dt case {c} (upper limit t)",
                lambda d, ex=ex: sp.diff(_upper_limit_t(ex), t).subs(F(t), _Fs),
                lambda d, c=c: d.modes[c].vdot,
            )
        )
    return tuple(out)


def _cases_u(d: Derived) -> tuple[Check, ...]:
    return tuple(
        Check(
            f"du/dt case {c}", lambda d, c=c: printed.CASES_UDOT[c], lambda d, c=c: d.modes[c].udot
        )
        for c in range(1, 7)
    )


def _u_period(d: Derived) -> tuple[Check, ...]:
    dur = gait.durations()
    return tuple(
        Check(
            f"u(t1+T), line {i + 1}",
            lambda d, ln=ln: sp.sympify(ln).subs(dur),
            lambda d: d.gait.u_end,
        )
        for i, ln in enumerate(printed.U_PERIOD_LINES)
    )


RECORDS = (
    Record("fig_model", "Fig. 1: the two-piece worm", "not a formula"),
    Record(
        "eqn_dyn",
        "Newton's equations for the two blocks",
        "definition",
        "The model: -f + f_1 = m_1 x1'', f + f_2 = m_2 x2'' (m_i = 1); wormsym.model.modes.newton.",
    ),
    Record(
        "eqn_friction",
        "Asymmetric Coulomb friction law",
        "definition",
        "f_i = -f_fw (x_i' > 0), f_bw (x_i' < 0), f_0 at rest; wormsym.model.modes.friction. "
        "At rest the friction is static (any value in [-f_fw, f_bw] that holds the block), "
        "which the simulator implements. The text's 'f_0 > 0 constant' is not a law: f_0 is "
        "whatever holds the block. Within the paper's forces (F >= f_bw) a block stays at rest "
        "over an interval only when pushed backward by exactly f_bw, so f_0 = f_bw there. "
        "The text allows f_bw = f_fw; then beta = 0, the derived T2 is 0 and eqn_bound_final_u "
        "forces u1 = 0: the six-mode gait needs f_bw > f_fw.",
        "",
        (Check("T2 at f_fw = f_bw", lambda d: 0, lambda d: d.gait.T2.subs(f_fw, f_bw)),),
    ),
    Record(
        "unlabelled:u_nonnegative",
        "'u(t) will always be nonnegative' (text after eqn_friction)",
        "agrees",
        "Holds on every periodic motion when f_bw > f_fw strictly, whatever the force: if "
        "u < 0, some block slides backward (friction +f_bw) and the other's friction is at "
        "least -f_fw, so u' >= (f_bw - f_fw)/2 > 0; u >= 0 is never left once reached and is "
        "reached by 2|u(0)|/(f_bw - f_fw), so a periodic u is never negative (N blocks: the "
        "momentum, when f_bw,i > sum of the others' f_fw,j for every i). Not 'for any t': a "
        "start with u(0) < 0 has u < 0 until then. Not at f_bw = f_fw, which the text allows: "
        "the mirror image of a forward gait is then a periodic gait with u < 0. The paper's "
        "gait under STEP 4 has u > 0 on the whole period (checked exactly).",
        "tests/paper/test_register.py::test_momentum_below_zero_always_rises_so_every_periodic_"
        "motion_has_u_nonnegative",
    ),
    Record("table_example", "Caption label of TABLE I (same table as tbl_cases)", "not a formula"),
    Record(
        "tbl_cases",
        "TABLE I: the eight modes",
        "definition",
        "The case numbering of the sign combinations. Derived: u', v' of every case "
        "(wormsym.model.modes.modes); cases 7 and 8 have both velocities negative, so u < 0, "
        "contradicting a forward gait (wormsym.model.modes.impossible_cases).",
        "tests/model/test_modes.py::test_cases_7_8_impossible",
    ),
    Record(
        "eqn_cases_v",
        "v(t) in cases 1-6",
        "erratum",
        "Typo: the integral of |f| is printed from t_i to t_i + T_i, a constant; it must run "
        "from t_i to t (otherwise v' = +-alpha, not F +- alpha). With upper limit t every "
        "case agrees with Newton's equations.",
        "tests/model/test_modes.py::test_modes_by_direct_newton",
        more_checks=_cases_v,
    ),
    Record(
        "eqn_cases_u",
        "u(t) in cases 1-6",
        "agrees",
        "",
        "tests/model/test_modes.py::test_modes_by_direct_newton",
        more_checks=_cases_u,
    ),
    Record(
        "eqn_cases_d",
        "d(t) = 2 int v + d_i",
        "erratum",
        "Typo as in eqn_cases_v: the integral must run from t_i to t, not to t_i + T_i "
        "(d' = 2v follows from d = x2 - x1 and v = (x2' - x1')/2).",
        "tests/model/test_modes.py::test_closed_forms_constant_F",
    ),
    Record("fig_first_case", "Fig. 2(a): (v, u) plane", "not a formula"),
    Record("fig_second_case", "Fig. 2(b): (d, v) plane", "not a formula"),
    Record(
        "fig_sim",
        "Fig. 2: a periodic orbit, |f| = 5, (v, u, d)(t1) = (-3, 1, 10), rho = 0.5",
        "not a formula",
        "Its parameters: see unlabelled:fig2_parameters.",
    ),
    Record(
        "unlabelled:fig2_parameters",
        "Fig. 2's parameters: |f| = 5 constant, (v(t1), u(t1), d1) = (-3, 1, 10), rho = 0.5",
        "erratum",
        "No periodic orbit of the paper's gait has these values for any f_bw > 0 (f_bw and T "
        "are not given): with a constant force the three boundary conditions of STEP 1 leave a "
        "residual in f_bw whose only root is f_bw = 0 (wormsym.paper.examples.figure2_conditions). "
        "With u1 = 1 the orbits form a family v1(f_bw) (v1 = -199/67 at f_bw = 1/2, the one "
        "wormsym reproduce plots), tending to -3 only as f_bw -> 0.",
        "tests/paper/test_register.py::test_fig2_parameters_give_no_orbit",
        (
            Check(
                "positive f_bw with an orbit (printed: one exists)",
                lambda d: 1,
                lambda d: len(_fig2().positive_roots),
                False,
            ),
        ),
    ),
    Record("eqn_actuator", "|f| = F on a period, f(t + T) = f(t)", "definition"),
    Record(
        "unlabelled:nonlinearity_bound",
        "'the nonlinearities in eqn_dyn are bounded by max F + f_bw' (after eqn_actuator)",
        "agrees",
        "Over the six modes the largest |x_i''| is F + f_bw (block 2 in case 1, block 1 in case "
        "4), given f_bw >= f_fw and F >= f_bw.",
        "tests/model/test_modes.py::test_modes_by_direct_newton",
        (Check("max |x_i''| over cases 1-6", lambda d: _Fpos + _bpos + f_fw, _max_acc),),
    ),
    Record(
        "unlabelled:F_ge_f_bw_reverses",
        "'If F(t) >= f_bw, the actuator can change the direction of motion of each part' "
        "(after eqn_actuator)",
        "erratum",
        "Stopping needs no bound, and reversing a block at rest forward needs F > f_fw, but "
        "reversing it backward needs F > f_bw: at F = f_bw exactly the static friction f_bw "
        "holds it. The optimal design has such arcs (F = f_bw at the start of case 3, where "
        "x1' = 0): block 1 then stays at rest; its acceleration, 0, is what case 3's formulas "
        "give at F = f_bw, so the derivations are unaffected.",
        "tests/paper/test_register.py::test_F_equal_f_bw_does_not_reverse",
        (
            Check(
                "x1'' of block 1 at rest pushed back by F = f_bw: reversing (< 0) vs case 3",
                lambda d: -sp.Symbol("a", positive=True),
                lambda d: d.modes[3].x1dd.subs(_Fs, f_bw),
                False,
            ),
        ),
    ),
    Record(
        "unlabelled:symmetry",
        "Third assumption: (v4, u4) = (-v1, u1), (x1', x2')(t4) = (x2', x1')(t1), and the "
        "display v(t1+T) = v(t1), d(t1+T) = d(t1)",
        "agrees",
        "x1' = u - v and x2' = u + v give the swap; with f(t) = -f(t - T/2) the second half "
        "mirrors the first (v -> -v, u -> u), so v and d return after T. It needs the boundary "
        "condition v(t4) = -v1 (eqn_I_bound) and u(t4) = u1 (eqn_T2).",
        "tests/paper/test_register.py::test_gait_moves_forward_and_closes",
        (
            Check(
                "u(t4) - u1 (with the derived T2)", lambda d: 0, lambda d: d.boundary.u_t4_minus_u1
            ),
        ),
    ),
    Record(
        "unlabelled:u_period",
        "The display u(t1+T) = u1 + beta(T1+T3+T4+T6) - f_fw(T2+T5) = ... = u1",
        "agrees",
        "Line 2 writes f_f for f_fw (typo). All three lines agree with the composed u(t1+T) "
        "when T2 takes its derived value (the claim T2 = (1-rho)/(2 rho)(T1+T3)).",
        "tests/derive/test_gait.py::test_T3_from_sequence",
        more_checks=_u_period,
    ),
    Record(
        "unlabelled:T2_ratio",
        "T2 = (1-rho)/(2 rho) (T1 + T3) from u(t1+T) = u(t1)",
        "agrees",
        "",
        "tests/derive/test_gait.py::test_T3_from_sequence",
        (
            Check(
                "T2/(T1+T3)", lambda d: printed.T2_CLAIM_RATIO, lambda d: d.gait.T2_over_T1_plus_T3
            ),
        ),
    ),
    Record(
        "eqn_T2",
        "T2 = (T/2)(1+rho)/(1-rho)",
        "erratum",
        "The fraction is inverted: T2 = (T/2)(1-rho)/(1+rho). The printed value exceeds T/2 "
        "for 0 < rho < 1, so T1 + T2 + T3 = T/2 would force T1 + T3 < 0; the paper's own c2 "
        "and its claim T2 = (1-rho)/(2 rho) (T1 + T3) use the derived value.",
        "tests/derive/test_gait.py::test_T2_printed_is_infeasible",
        (Check("T2", lambda d: printed.T2_PRINTED, lambda d: d.gait.T2, False),),
    ),
    Record(
        "eqn_T3",
        "T3 = (T/2)(2 rho/(1+rho)) - T1",
        "agrees",
        "",
        "tests/derive/test_gait.py::test_T3_from_sequence",
        (Check("T3", lambda d: printed.T3_PRINTED, lambda d: d.gait.T3),),
    ),
    Record(
        "unlabelled:any_F_periodic",
        "'Hence, for given T and T1, any piecewise continuous F(t) for t in [t1, t1+T/2] can "
        "generate a periodic motion with period T' (after eqn_T3)",
        "erratum",
        "False as stated: x2'(t2) = 0, x1'(t3) = 0 and v(t4) = -v1 (STEP 1) fix u1 + v1 and u1 "
        "from H(t1+T1) and G(t2+T2) and leave one condition on F alone, I(t3+T3) - H(t1+T1) = "
        "c3 - c1 = T f_fw/(1+rho). A constant F = c meets it only for c (T3 - T1) = "
        "T f_fw/(1+rho); for any other F the symmetric six-mode motion with these T1, T2, T3 "
        "does not close.",
        "tests/paper/test_register.py::test_not_every_F_closes_the_gait",
        (
            Check(
                "I(t3+T3) - H(t1+T1): any constant F = c (as claimed) vs STEP 1",
                lambda d: _c * (T3 - T1),
                lambda d: d.boundary.I_end - d.boundary.H_end,
                False,
            ),
        ),
    ),
)
