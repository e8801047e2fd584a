"""Register, STEP 1: boundary conditions of H, G, I, the excursion E(T) and h."""

from __future__ import annotations

from wormsym.model.symbols import H1, G_end, T, Tmin
from wormsym.paper import printed
from wormsym.paper.register.core import Check, Record

SECTION = "STEP 1"

_BOUNDARY = "tests/derive/test_boundary.py::test_boundary_by_direct_integration"

RECORDS = (
    Record("eqn_H", "H(t) = int_{t1}^t F", "definition"),
    Record("eqn_G", "G(t) = int_{t2}^t F", "definition"),
    Record("eqn_I", "I(t) = int_{t3}^t F", "definition"),
    Record(
        "eqn_H_bound",
        "x2'(t2) = H(t1+T1) + f_bw T1 + (u1+v1) = 0",
        "agrees",
        "",
        _BOUNDARY,
        (Check("x2'(t2)", lambda d: printed.H_BOUND, lambda d: d.boundary.x2dot_t2),),
    ),
    Record(
        "eqn_G_bound",
        "x1'(t3) = -G(t2+T2) - f_fw T2 + (2u1 + 2 beta T1) = 0",
        "agrees",
        "",
        _BOUNDARY,
        (
            Check(
                "x1'(t3)",
                lambda d: printed.G_BOUND,
                lambda d: d.boundary.x1dot_t3.subs(H1, d.boundary.H_end),
            ),
        ),
    ),
    Record(
        "eqn_I_bound",
        "v(t4) = ... = -v1",
        "erratum",
        "Typos in the intermediate lines: the left side is printed as vdot(t4) for v(t4), and "
        "the second line has -f_bw T1 where +f_bw T1 is right (beta T1 - alpha T3 - f_fw T2 "
        "= f_bw T1 - T f_fw/(1+rho)). The final eqn_I_bound_final is unaffected.",
        _BOUNDARY,
        (
            Check(
                "v(t4), line 1",
                lambda d: printed.I_BOUND_LINE1,
                lambda d: d.boundary.v_t4.subs({H1: d.boundary.H_end, G_end: d.boundary.G_end}),
            ),
            Check(
                "v(t4), line 2",
                lambda d: printed.I_BOUND_LINE2,
                lambda d: d.boundary.v_t4.subs({H1: d.boundary.H_end, G_end: d.boundary.G_end}),
                False,
            ),
        ),
    ),
    Record(
        "eqn_H_bound_final",
        "H(t1+T1) = -f_bw T1 + c1, c1 = -(u1+v1)",
        "agrees",
        "",
        _BOUNDARY,
        (
            Check("H(t1+T1)", lambda d: printed.H_END, lambda d: d.boundary.H_end),
            Check("c1", lambda d: printed.c1, lambda d: d.boundary.c1),
        ),
    ),
    Record(
        "eqn_G_bound_final",
        "G(t2+T2) = 2 beta T1 + c2",
        "agrees",
        "",
        _BOUNDARY,
        (
            Check("G(t2+T2)", lambda d: printed.G_END, lambda d: d.boundary.G_end),
            Check("c2", lambda d: printed.c2, lambda d: d.boundary.c2),
        ),
    ),
    Record(
        "eqn_I_bound_final",
        "I(t3+T3) = -f_bw T1 + c3",
        "agrees",
        "",
        _BOUNDARY,
        (
            Check("I(t3+T3)", lambda d: printed.I_END, lambda d: d.boundary.I_end),
            Check("c3", lambda d: printed.c3, lambda d: d.boundary.c3),
        ),
    ),
    Record(
        "eqn_excursion_compute",
        "E(T) = 2 int_{t2+Tmin}^{t5+Tmax} v = 2(-int_{t1}^{t2+Tmin} v + int_{t2+Tmin}^{t4} v)",
        "agrees",
        "d is minimal at t2+Tmin and maximal at t5+Tmax, Tmax = Tmin, by the signs of v "
        "(v < 0 in case 1, v' = F > 0 in case 2, v > 0 in case 3) and v(t + T/2) = -v(t); "
        "Tmin lies strictly inside (0, T2) (v(t2) = -u(t2) < 0 < v(t3) = u(t3)).",
        "tests/derive/test_excursion.py::test_excursion_by_direct_integration",
    ),
    Record(
        "eqn_excursion_compute_final",
        "E(T) = 2h + 2(int I - int H) - 2(int_a G - int_b G)",
        "erratum",
        "The structure (coefficients of the integrals of H, G, I) agrees, and so do the "
        "integrands of cases 1 and 3 (with t1 = 0), but the printed integrand of case 2 has the "
        "constant -alpha T1 - u1; it is v(t2) = -(beta T1 + u1), since x2'(t2) = u(t2) + v(t2) "
        "= 0 and u(t2) = u1 + beta T1 (the paper's own W2 uses -(beta T1 + u1)). h computed "
        "from the printed integrands therefore differs from the derived h by "
        "(alpha - beta) T1 (2 Tmin - T2) = f_fw T1 (2 Tmin - T2). The paper never prints h.",
        "tests/derive/test_excursion.py::test_h_printed_integrand_fails",
        (
            Check(
                "E(T) structure",
                lambda d: printed.E_STRUCTURE.subs(printed.h_sym, d.excursion.h),
                lambda d: d.excursion.E,
            ),
            Check(
                "h (from the printed integrands, t1 = 0)",
                lambda d: printed.H_FUNCTION,
                lambda d: d.excursion.h,
                False,
            ),
        ),
    ),
    Record(
        "eqn_excursion_compute_final_L",
        "int I - int H = L/2 - h + int_a G - int_b G",
        "agrees",
        "With h as derived.",
        "tests/derive/test_excursion.py::test_excursion_by_direct_integration",
        (
            Check(
                "J_I - J_H",
                lambda d: printed.D_IH.subs(printed.h_sym, d.excursion.h),
                lambda d: d.excursion.D_IH,
            ),
        ),
    ),
    Record(
        "unlabelled:G_internal_sentence",
        "'v(t2+Tmin) = 0 shows that int_{t2}^{t2+T} F dt - beta T1 - u1 = 0' (before "
        "eqn_G_internal)",
        "erratum",
        "Typo: the upper limit is t2 + T, outside case 2 (G is defined on [t2, t2+T2]); it is "
        "t2 + Tmin, which gives eqn_G_internal.",
        _BOUNDARY,
        (Check("upper limit minus t2", lambda d: T, lambda d: Tmin, False),),
    ),
    Record(
        "eqn_G_internal",
        "G(t2+Tmin) = beta T1 + u1",
        "agrees",
        "",
        _BOUNDARY,
        (Check("G(t2+Tmin)", lambda d: printed.G_MID, lambda d: d.boundary.G_mid),),
    ),
)
