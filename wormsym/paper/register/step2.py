"""Register, STEP 2: X and V, the work of each case, W under E(T) = L."""

from __future__ import annotations

from wormsym.model.symbols import H1, I3, T1, T2, T3, G_end
from wormsym.paper import printed
from wormsym.paper.register.core import Check, Derived, Record

SECTION = "STEP 2"

_WORK = "tests/derive/test_performance.py::test_work_by_direct_integration"


def _wsub(d: Derived) -> dict:
    b = d.boundary
    return {H1: b.H_end, G_end: b.G_end, I3: b.I_end}


def _limits(d: Derived) -> tuple[Check, ...]:
    # the substitution's limits must be the function's values at the start and the end of
    # its own case: H on [t1, t2], G on [t2, t3], I on [t3, t4] (t1 = 0)
    own = {"H": (0, T1), "G": (T1, T1 + T2), "I": (T1 + T2, T1 + T2 + T3)}
    out = []
    for fn, (lo, hi) in printed.SUBSTITUTION_LIMITS.items():
        for side, p, q in (("lower", lo, own[fn][0]), ("upper", hi, own[fn][1])):
            out.append(
                Check(
                    f"{fn}: time of the {side} limit", lambda d, p=p: p, lambda d, q=q: q, fn == "H"
                )
            )
    return tuple(out)


RECORDS = (
    Record(
        "eqn_V_final",
        "X = T(u1 + beta T1 - T f_fw beta/(4 alpha)) and V = X/T",
        "agrees",
        "The display before it, X = int u = 2 int_{t1}^{t4} u, uses u(t + T/2) = u(t).",
        "tests/derive/test_performance.py::test_X_by_direct_integration",
        (
            Check("V", lambda d: printed.V, lambda d: d.performance.V),
            Check("X", lambda d: printed.X, lambda d: d.performance.X),
        ),
    ),
    Record(
        "eqn_work",
        "W_{T/2} = int F v = W1 + W2 + W3",
        "definition",
        "On the first half period f = F, so W_{T/2} = int f v there; W_{T,T1} = 2 W_{T/2} holds "
        "for the signed f v (for F v the halves cancel, see eqn_X_P). The paper's work is half "
        "the actuator's mechanical work; it equals half the energy friction dissipates "
        "(checked symbolically and by exact simulation).",
        "tests/derive/test_performance.py::test_energy_balance",
    ),
    Record(
        "unlabelled:substitution",
        "int F H = int_{H(0)}^{H(t1+T1)} H dH = H(t1+T1)^2/2, and the same for G and I "
        "(display after eqn_work)",
        "erratum",
        "The results H(t1+T1)^2/2, G(t2+T2)^2/2, I(t3+T3)^2/2 are right, but the limits of G and "
        "I are printed as G(0)..G(t1+T1) and I(0)..I(t1+T1): they must be G(t2)..G(t2+T2) and "
        "I(t3)..I(t3+T3) (G(t1+T1) = G(t2) = 0, so the printed G limits give -G(0)^2/2 "
        "with G(0) outside G's domain). H's limits are right with t1 = 0.",
        "tests/paper/test_register.py::test_substitution_limits",
        more_checks=_limits,
    ),
    Record(
        "unlabelled:W1_W2_W3",
        "W1, W2, W3 by integration by parts (display after the substitution)",
        "agrees",
        "Every line agrees (with t1 = 0 in W1's alpha t); W2 uses v(t2) = -(beta T1 + u1), "
        "and W3 uses v(t4) = -v1.",
        _WORK,
        (
            Check("W1", lambda d: printed.W1, lambda d: d.performance.W1),
            Check(
                "W2",
                lambda d: printed.W2.subs(_wsub(d)),
                lambda d: d.performance.W2.subs(_wsub(d)),
            ),
            Check(
                "W3",
                lambda d: printed.W3.subs(_wsub(d)),
                lambda d: d.performance.W3.subs(_wsub(d)),
            ),
        ),
    ),
    Record(
        "unlabelled:W_T",
        "W_{T,T1} = 2 W_{T/2} = 2 W_const + 2 alpha (int I - int H) (display before "
        "eqn_work_final_L)",
        "agrees",
        "With W_const as derived.",
        _WORK,
        (
            Check(
                "W_{T,T1}",
                lambda d: printed.W_T_BEFORE_L.subs(printed.W_const_sym, d.performance.W_const),
                lambda d: d.performance.W_T,
            ),
        ),
    ),
    Record(
        "eqn_work_final_L",
        "W_{T,T1} = 2 W_const + alpha L - 2 alpha h + 2 alpha (int_a G - int_b G)",
        "agrees",
        "With W_const and h as derived. (The LaTeX source writes the last lower limit as "
        "t_2+T_min, which typesets as T_m in; typesetting only.)",
        _WORK,
        (
            Check(
                "W_{T,T1}",
                lambda d: printed.W_T_L.subs(
                    {printed.W_const_sym: d.performance.W_const, printed.h_sym: d.excursion.h}
                ),
                lambda d: d.performance.W_T_L,
            ),
        ),
    ),
)
