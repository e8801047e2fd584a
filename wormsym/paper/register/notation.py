"""Register, nomenclature (the list of symbols before the Modeling section)."""

from __future__ import annotations

from wormsym.model.symbols import alpha, beta, eta, rho
from wormsym.paper.register.core import Check, Record, force_degree

SECTION = "Nomenclature"

RECORDS = (
    Record(
        "unlabelled:nomenclature",
        "Nomenclature: f_i, f_u (|f| <= f_u), x_i, u = (x2'+x1')/2, v = (x2'-x1')/2, "
        "d = x2 - x1, rho = f_fw/f_bw, eta = f_u/f_bw, E(T) = max d - min d on a period",
        "definition",
        "Definitions; wormsym.model.symbols uses them as written (u, v with equal masses, d' = "
        "2v). "
        "rho and eta are ratios of forces (dimensionless); alpha and beta: see the next entry.",
        "",
        (
            Check("rho: degree in the forces", lambda d: 0, lambda d: force_degree(rho)),
            Check("eta: degree in the forces", lambda d: 0, lambda d: force_degree(eta)),
        ),
    ),
    Record(
        "unlabelled:nomenclature_alpha_beta",
        "Nomenclature: alpha = (f_fw+f_bw)/2 and beta = (f_bw-f_fw)/2, 'dimensionless constants'",
        "erratum",
        "The definitions agree, the word does not: alpha and beta are forces (per unit mass, "
        "m_i = 1), homogeneous of degree 1 in the forces, not dimensionless; e.g. u1 + beta T1 in "
        "eqn_V_final adds beta T1 to a velocity. Only rho and eta are dimensionless.",
        "tests/paper/test_register.py::test_alpha_beta_are_forces",
        (
            Check(
                "alpha: degree in the forces (printed: dimensionless)",
                lambda d: 0,
                lambda d: force_degree(alpha),
                False,
            ),
            Check(
                "beta: degree in the forces (printed: dimensionless)",
                lambda d: 0,
                lambda d: force_degree(beta),
                False,
            ),
        ),
    ),
)
