"""wormsym.model.symbols: the nomenclature -- names, assumptions, order, definitions."""

import sympy as sp

from wormsym.model import symbols as s
from wormsym.model.params import GAIT_NAMES


def test_parameters_are_the_gait_inputs_in_cli_order():
    assert tuple(p.name for p in s.PARAMETERS) == (
        "T",
        "f_bw",
        "f_fw",
        "f_u",
        "L",
        "T1",
        "u1",
        "v1",
        "T_min",
    )
    assert tuple(s.CODE_NAME[p] for p in s.PARAMETERS) == GAIT_NAMES
    assert s.CODE_NAME[s.Tmin] == "Tmin"
    assert len(set(s.PARAMETERS)) == 9


def test_assumptions():
    for sym in (s.f_fw, s.f_bw, s.f_u, s.T, s.L, s.T1, s.Tmin, s.rho, s.alpha, s.eta):
        assert sym.is_positive, sym
    assert s.beta.is_nonnegative and s.beta.is_positive is None
    for sym in (s.u1, s.v1, s.t, s.tau1, s.tau2, s.JH, s.JI):
        assert sym.is_real and sym.is_positive is None, sym
    assert s.F(s.t).is_positive and s.f(s.t).is_real
    assert s.I_(s.t).func.__name__ == "I" and s.I_ is not sp.I
    assert [x.name for x in (s.T1, s.T2, s.T3, s.T8)] == ["T1", "T2", "T3", "T8"]


def test_groups_in_primary_symbols():
    # the paper's nomenclature: rho = f_fw/f_bw, alpha, beta half sum and half difference
    assert s.to_primary(s.alpha + s.beta) == s.f_bw
    assert sp.expand(s.to_primary(s.alpha - s.beta)) == s.f_fw
    assert s.to_primary(s.rho * s.f_bw) == s.f_fw
    assert s.to_primary(s.eta * s.f_bw) == s.f_u
    assert s.is_zero(s.rho * s.eta - s.f_fw * s.f_u / s.f_bw**2)
    assert not s.is_zero(s.alpha - s.f_bw)
