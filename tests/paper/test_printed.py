"""wormsym.paper.printed: the transcriptions are in the paper's symbols, and those that
the paper prints correctly agree with the derivation (the errata: tests/paper/test_register.py)."""

import sympy as sp

from wormsym.derive import boundary, performance
from wormsym.model.cases import CASE_SIGNS
from wormsym.model.symbols import T, alpha, beta, f_bw, f_fw, is_zero, to_primary
from wormsym.paper import printed


def test_u_dot_of_each_case_by_the_friction_law():
    """u' = (x1'' + x2'')/2: the actuator forces cancel, each block adds its friction
    (-f_fw moving forward, +f_bw moving backward)."""
    for case, (_, s1, s2) in CASE_SIGNS.items():
        if case > 6:
            continue
        fric = [-f_fw if s > 0 else f_bw for s in (s1, s2)]
        assert is_zero(to_primary(printed.CASES_UDOT[case]) - sum(fric) / 2), case


def test_printed_in_the_papers_groups():
    assert printed.V.free_symbols & {alpha, beta}
    assert printed.X == T * printed.V


def test_correctly_printed_results_agree_with_the_derivation():
    pf, b = performance.derive(), boundary.derive()
    assert is_zero(to_primary(printed.V) - pf.V)
    assert is_zero(to_primary(printed.G_MID) - b.G_mid)
    for got, want in ((printed.H_END, b.H_end), (printed.G_END, b.G_end), (printed.I_END, b.I_end)):
        assert is_zero(to_primary(got) - want)
    assert isinstance(printed.K_PRINTED, sp.Min)
