"""The paper's printed formulas, transcribed from its LaTeX source as SymPy.

Nothing in wormsym computes with these: they exist only to be compared with the
derived results in :mod:`wormsym.paper.register`. Each is typed in exactly as printed,
typos included, in the paper's own symbols (``rho, alpha, beta, eta, gamma, K``);
:func:`wormsym.model.symbols.to_primary` turns them into the primary symbols.
Where the paper uses absolute time it has ``t1 = 0`` (its simulations do too);
the transcriptions below set ``t1 = 0`` where the printed form needs it.
"""

from __future__ import annotations

import sympy as sp

from wormsym.model.symbols import (
    H1,
    I3,
    JH,
    JI,
    T1,
    T2,
    T3,
    T4,
    T5,
    T6,
    F,
    G_end,
    G_mid,
    JGa,
    JGb,
    K,
    L,
    T,
    Tmin,
    alpha,
    beta,
    eta,
    f_bw,
    f_fw,
    f_u,
    gamma,
    rho,
    t,
    tau1,
    tau2,
    u1,
    v1,
)

sigma = sp.Symbol("sigma", real=True)
ti = sp.Symbol("t_i", real=True)
vi = sp.Symbol("v_i", real=True)
Ti = sp.Symbol("T_i", positive=True)

# --- eqn_cases_v: v(t) per case, as printed (integral from t_i to t_i + T_i)
CASES_V = {
    1: vi + sp.Integral(F(sigma), (sigma, ti, ti + Ti)) + alpha * (t - ti),
    2: vi + sp.Integral(F(sigma), (sigma, ti, ti + Ti)),
    3: vi + sp.Integral(F(sigma), (sigma, ti, ti + Ti)) - alpha * (t - ti),
    4: vi - sp.Integral(F(sigma), (sigma, ti, ti + Ti)) - alpha * (t - ti),
    5: vi - sp.Integral(F(sigma), (sigma, ti, ti + Ti)),
    6: vi - sp.Integral(F(sigma), (sigma, ti, ti + Ti)) + alpha * (t - ti),
}
#: eqn_cases_u: u'(t) per case as printed
CASES_UDOT = {1: beta, 2: -f_fw, 3: beta, 4: beta, 5: -f_fw, 6: beta}

# --- periodic gait
#: the claim in the text before eqn_T2: T2 = (1 - rho) / (2 rho) (T1 + T3)
T2_CLAIM_RATIO = (1 - rho) / (2 * rho)
#: eqn_T2 as printed
T2_PRINTED = T / 2 * ((1 + rho) / (1 - rho))
#: eqn_T3 as printed
T3_PRINTED = T / 2 * (2 * rho / (1 + rho)) - T1
#: the display u(t1 + T) = ... = u1, its three lines (line 2's "f_f" read as f_fw)
U_PERIOD_LINES = (
    u1 + beta * (T1 + T3 + T4 + T6) - f_fw * (T2 + T5),
    u1 + 2 * beta * (T1 + T3) - 2 * f_fw * T2,
    u1,
)
#: "Pick T1 such that T1 in [0, T/2 - T2]" (Solution to the first problem)
T1_PICK = (0, T / 2 - T2)

# --- STEP 1: eqn_H_bound, eqn_G_bound, eqn_I_bound (each line as printed)
H_BOUND = H1 + f_bw * T1 + (u1 + v1)  # = x2'(t2)
G_BOUND = -G_end - f_fw * T2 + (2 * u1 + 2 * beta * T1)  # = x1'(t3)
I_BOUND_LINE1 = I3 - alpha * T3 + beta * T1 - f_fw * T2 + u1  # printed "vdot(t4)"
I_BOUND_LINE2 = I3 - f_bw * T1 - T * f_fw / (1 + rho) + u1
c1 = -(u1 + v1)
c2 = 2 * u1 - T * f_fw / 2 * (1 - rho) / (1 + rho)
c3 = -(u1 + v1) + T * f_fw / (1 + rho)
H_END = -f_bw * T1 + c1  # eqn_H_bound_final
G_END = 2 * beta * T1 + c2  # eqn_G_bound_final
I_END = -f_bw * T1 + c3  # eqn_I_bound_final
G_MID = beta * T1 + u1  # eqn_G_internal

# --- eqn_excursion_compute_final: the printed integrands (t1 = 0, absolute t)
_t2, _t3 = T1, T1 + T2
_t4 = _t3 + T3
#: the constant terms of E(T)/2 as printed ("2h collects the constant terms")
H_FUNCTION = (
    -sp.integrate(alpha * t + v1, (t, 0, _t2))
    - sp.integrate(-alpha * T1 - u1, (t, _t2, _t2 + Tmin))
    + sp.integrate(-alpha * T1 - u1, (t, _t2 + Tmin, _t3))
    + sp.integrate(-alpha * t + f_bw * T1 + beta * T2 + u1, (t, _t3, _t4))
)
#: the printed final line: E = 2h + 2(J_I - J_H) - 2(J_Ga - J_Gb), with a symbol h
h_sym = sp.Symbol("h", real=True)
E_STRUCTURE = 2 * h_sym + 2 * (JI - JH) - 2 * (JGa - JGb)
#: eqn_excursion_compute_final_L: J_I - J_H
D_IH = L / 2 - h_sym + JGa - JGb

# --- STEP 2
#: eqn_V_final
V = u1 + beta * T1 - T * f_fw * beta / (4 * alpha)
X = T * V
#: W1, W2, W3 as printed (unlabelled display after eqn_work), in end values
W1 = H1**2 / 2 + H1 * (alpha * T1 + v1) - alpha * JH
W2 = G_end**2 / 2 - (beta * T1 + u1) * G_end
W3 = I3**2 / 2 - (I3 + v1) * I3 + alpha * JI
#: eqn_work_final_L with symbols for W_const and h
W_const_sym = sp.Symbol("W_const", real=True)
#: the display before eqn_work_final_L: W_{T,T1} = 2 W_const + 2 alpha (int I - int H)
W_T_BEFORE_L = 2 * W_const_sym + 2 * alpha * (JI - JH)
#: the substitution display after eqn_work: int F H = int_{H(0)}^{H(t1+T1)} H dH, and the
#: same limits "G(0)..G(t1+T1)", "I(0)..I(t1+T1)" for G and I: the time arguments of the
#: lower and upper limits, as printed (t1 = 0)
SUBSTITUTION_LIMITS = {"H": (0, T1), "G": (0, T1), "I": (0, T1)}
W_T_L = 2 * W_const_sym + alpha * L - 2 * alpha * h_sym + 2 * alpha * JGa - 2 * alpha * JGb

# --- STEP 3 (unlabelled displays)
#: the costates as printed: lambda_1 = -t + tau1, lambda_2 = -t + tau2 (rates, and the time
#: at which each vanishes: t = tau1, t = tau2)
LAMBDA_RATES = (-1, -1)
LAMBDA_ZEROS = (tau1, tau2)
#: F_1 as printed: (value, start, end) in local time s = t - t2
F1_ARCS = ((f_bw, 0, tau1), (f_u, tau1, Tmin))
#: the display G(t2+Tmin) = int F = f_bw tau1 + (Tmin - tau1) f_u = beta T1 + u1
G_MID_LINES = (f_bw * tau1 + (Tmin - tau1) * f_u, beta * T1 + u1)
TAU1 = (Tmin * f_u - (beta * T1 + u1)) / (f_u - f_bw)
TAU1_LINE2 = (f_u - (beta * T1 + u1) / Tmin) / (f_u - f_bw) * Tmin
TAU1_CONDITION_UPPER = (beta * T1 + u1) / f_bw  # "if Tmin <= (beta T1 + u1)/f_bw"
#: the text states no lower side for tau1 >= 0: Tmin >= 0 is all that "Tmin in [0, T2]" gives
TAU1_CONDITION_LOWER = sp.Integer(0)
#: the display G(t2+T2) = int_{t2}^{t2+Tmin} F + G(t2+Tmin) = f_u tau2 + ... = 2 beta T1 + c2;
#: line 1 as printed: its integral int_{t2}^{t2+Tmin} F is G(t2+Tmin) by eqn_G
G_END_LINES = (
    G_mid + G_mid,
    f_u * tau2 + (T2 - (Tmin + tau2)) * f_bw + beta * T1 + u1,
    2 * beta * T1 + c2,
)
TAU2 = (Tmin * f_bw - 2 * alpha * T2 + beta * T1 + u1) / (f_u - f_bw)  # "f_b" read as f_bw
TAU2_LINE2 = ((-alpha * T2 + beta * T1 + u1) / (T2 - Tmin) - f_bw) / (f_u - f_bw) * (T2 - Tmin)
TAU2_CONDITION_UPPER = T2 + (alpha * T2 - beta * T1 - u1) / f_u
#: the text states no lower side for tau2 >= 0
TAU2_CONDITION_LOWER = sp.Integer(0)
#: F_2 as printed: (value, start, end) in local time s = t - t2
F2_ARCS = ((f_u, Tmin, tau2), (f_bw, tau2, T2))
#: eqn_optimal_G: (value, start, end) of each arc, in local time s = t - t2
OPTIMAL_G_ARCS = ((f_bw, 0, tau1), (f_u, tau1, Tmin + tau2), (f_bw, tau2, T2))

# --- STEP 4
#: the unlabelled display of force bounds: (lower, value, upper) of H(t1+T1), G(t2+Tmin),
#: G(t2+T2) - G(t2+Tmin) and I(t3+T3)
FORCE_BOUNDS = {
    "H": (f_bw * T1, H1, f_u * T1),
    "G(Tmin)": (f_bw * Tmin, G_mid, f_u * Tmin),
    "G(T2)-G(Tmin)": (f_bw * (T2 - Tmin), G_end - G_mid, f_u * (T2 - Tmin)),
    "I": (f_bw * T3, I3, f_u * T3),
}
# eqn_bound_final_*
U1_BOUNDS = (beta * (T / 2 - T1), beta * (T * (eta + rho) / (2 * (1 + rho)) - T1))
K_PRINTED = sp.Min(1 + eta, (eta - 1) * T3 / T1 - 1)
V1_BOUNDS = (-K * f_bw * T1 - u1, -2 * f_bw * T1 - u1)
GAMMA = (beta * T1 + u1) / f_u
TMIN_LOWER = (gamma, T2 * (1 + rho) - gamma * eta)
TMIN_UPPER = (gamma * eta, T2 * (1 + rho / eta) - gamma)
T1_BOUNDS = (0, T * rho / (1 + rho))
ETA_LOWER = 1
