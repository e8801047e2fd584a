"""Register, section "Optimization": the performance indices and the problem statement."""

from __future__ import annotations

from wormsym.paper import printed
from wormsym.paper.register.core import Check, Record

SECTION = "Optimization: performance indices"

RECORDS = (
    Record(
        "eqn_X_P",
        "X = int u, P = (1/T) int F v",
        "erratum",
        "With F = |f| (eqn_actuator) the printed P is identically zero on the paper's gait: "
        "f(t) = -f(t - T/2) gives F(t + T/2) = F(t) and v(t + T/2) = -v(t), so the two halves "
        "of int F v cancel. P must use the signed f: P = (1/T) int f v = W_{T,T1}/T, as "
        "eqn_work (W_T = 2 W_{T/2}) does. f v is half the actuator's mechanical power "
        "f (x2' - x1') = 2 f v; so this P is half the average power the text names.",
        "tests/paper/test_register.py::test_P_with_abs_f_vanishes_over_a_period",
        (
            Check(
                "T P: int over the period of F v (as printed) vs of f v",
                # first half: W_{T/2}; second half: F = -f there, so int F v = -W_{T/2}
                lambda d: d.performance.W_T / 2 - d.performance.W_T / 2,
                lambda d: d.performance.W_T,
                False,
            ),
        ),
    ),
    Record("eqn_V_T", "V = X / T", "definition"),
    Record(
        "eqn_P_U",
        "P_u = P / X",
        "definition",
        "With P = W_{T,T1}/T (signed f; see eqn_X_P): P_u = W/(T X).",
    ),
    Record(
        "unlabelled:T1_pick",
        "'Pick T1 such that T1 in [0, T/2 - T2]' (Solution to the first problem)",
        "agrees",
        "With the derived T2, T/2 - T2 = T rho/(1+rho): the condition T3 >= 0 (with the printed "
        "eqn_T2 the interval would be empty). Its ends are degenerate (no case 1, no case 3) and "
        "it is necessary, not sufficient: see eqn_bound_final_T1.",
        "tests/derive/test_gait.py::test_T3_from_sequence",
        (Check("T/2 - T2", lambda d: printed.T1_PICK[1], lambda d: d.gait.T1_max),),
    ),
)
