"""Nomenclature of the paper: every symbol, with its assumptions, in one place.

The primary symbols are the physical constants ``f_fw, f_bw, f_u``, the period ``T``
and the gait variables ``T1, u1, v1, Tmin``; the paper's groups ``rho, eta``
(dimensionless ratios) and ``alpha, beta`` (forces per unit mass: half the sum and
half the difference of the friction forces, which the paper's nomenclature calls
dimensionless; see the register) are symbols too, with their definitions in
:data:`DEFINITIONS`. Derivations are carried out in the primary symbols; the paper's
printed formulas (which use the groups) are compared after :func:`to_primary`.

Notes
-----
Masses are ``m1 = m2 = 1`` as in the paper ("For convenience, m_i = 1").
"""

from __future__ import annotations

import sympy as sp

from wormsym.model.params import GAIT_PARAMETERS

# physical constants (nomenclature of the paper)
f_fw = sp.Symbol("f_fw", positive=True)  #: friction force in forward motion
f_bw = sp.Symbol("f_bw", positive=True)  #: friction force in backward motion
f_u = sp.Symbol("f_u", positive=True)  #: upper bound of the actuator force
f_0 = sp.Symbol("f_0", real=True)  #: static friction (value while at rest)
rho = sp.Symbol("rho", positive=True)  #: f_fw / f_bw
alpha = sp.Symbol("alpha", positive=True)  #: (f_fw + f_bw) / 2
beta = sp.Symbol("beta", nonnegative=True)  #: (f_bw - f_fw) / 2
eta = sp.Symbol("eta", positive=True)  #: f_u / f_bw
gamma = sp.Symbol("gamma", nonnegative=True)  #: (beta*T1 + u1) / f_u (STEP 4)
K = sp.Symbol("K", real=True)  #: min{1+eta, (eta-1) T3/T1 - 1} (STEP 4, printed)

# times
t = sp.Symbol("t", real=True)
s = sp.Symbol("s", real=True)  #: local time inside one case
t1 = sp.Symbol("t1", real=True)
T = sp.Symbol("T", positive=True)
T1, T2, T3, T4, T5, T6, T7, T8 = sp.symbols("T1:9", positive=True)
Tmin = sp.Symbol("T_min", positive=True)
Tmax = sp.Symbol("T_max", positive=True)

# state at t1 and the excursion limit
u1 = sp.Symbol("u1", real=True)
v1 = sp.Symbol("v1", real=True)
d1 = sp.Symbol("d1", real=True)
L = sp.Symbol("L", positive=True)

# velocities of the two blocks and the configuration variables
x1, x2 = sp.Function("x1", real=True), sp.Function("x2", real=True)
u = sp.Function("u", real=True)
v = sp.Function("v", real=True)
d = sp.Function("d", real=True)

# actuator: f(t) signed, F(t) = |f(t)| >= f_bw > 0
f = sp.Function("f", real=True)
F = sp.Function("F", positive=True)
H = sp.Function("H", real=True)
G = sp.Function("G", real=True)
I_ = sp.Function("I", real=True)  # 'I' would shadow sympy's imaginary unit

# co-states and switching times of STEP 3
lambda1 = sp.Function("lambda1", real=True)
lambda2 = sp.Function("lambda2", real=True)
tau1 = sp.Symbol("tau1", real=True)
tau2 = sp.Symbol("tau2", real=True)

# end values and integrals of H, G, I that the results depend on
H1 = sp.Symbol("H_end", real=True)  #: H(t1 + T1)
G_end = sp.Symbol("G_end", real=True)  #: G(t2 + T2)
G_mid = sp.Symbol("G_mid", real=True)  #: G(t2 + Tmin)
I3 = sp.Symbol("I_end", real=True)  #: I(t3 + T3)
JH = sp.Symbol("J_H", real=True)  #: int_{t1}^{t2} H dt
JGa = sp.Symbol("J_Ga", real=True)  #: int_{t2}^{t2+Tmin} G dt
JGb = sp.Symbol("J_Gb", real=True)  #: int_{t2+Tmin}^{t3} G dt
JI = sp.Symbol("J_I", real=True)  #: int_{t3}^{t4} I dt

#: the paper's groups (rho, eta dimensionless; alpha, beta forces) in the primary symbols
DEFINITIONS: dict[sp.Symbol, sp.Expr] = {
    rho: f_fw / f_bw,
    alpha: (f_fw + f_bw) / 2,
    beta: (f_bw - f_fw) / 2,
    eta: f_u / f_bw,
}

#: the gait parameters that every evaluator takes, in CLI order: the symbols of the
#: rows of :data:`wormsym.model.params.GAIT_PARAMETERS` (the one parameter table)
PARAMETERS: tuple[sp.Symbol, ...] = tuple(
    {s.name: s for s in (T, f_bw, f_fw, f_u, L, T1, u1, v1, Tmin)}[p.symbol]
    for p in GAIT_PARAMETERS
)

#: parameter symbol -> its name in the CLI, the API and exported code
CODE_NAME: dict[sp.Symbol, str] = {
    s: p.name for s, p in zip(PARAMETERS, GAIT_PARAMETERS, strict=True)
}


def to_primary(expr: sp.Expr) -> sp.Expr:
    """Replace rho, alpha, beta, eta by their definitions in f_fw, f_bw, f_u.

    Parameters
    ----------
    expr : sympy.Expr
        An expression that may contain the paper's groups rho, alpha, beta, eta.

    Returns
    -------
    sympy.Expr
        The same expression in the primary symbols only.
    """
    return sp.sympify(expr).subs(DEFINITIONS)


def is_zero(expr: sp.Expr) -> bool:
    """Decide ``expr == 0`` for rational functions of the primary symbols.

    Uses ``cancel`` after :func:`to_primary` (no blanket ``simplify``).
    """
    return sp.cancel(sp.together(to_primary(expr))) == 0
