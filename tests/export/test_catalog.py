"""wormsym.export.catalog: the one list of exported formulas."""

import sympy as sp

from wormsym.export.catalog import catalog
from wormsym.model.symbols import PARAMETERS, T1, T, Tmin


def _by_name():
    return {f.name: f for f in catalog()}


def test_names_unique_and_expressions_in_the_primary_symbols():
    rows = catalog()
    names = [f.name for f in rows]
    assert len(names) == len(set(names))
    assert {"T2", "T3", "X", "V", "P_u", "E_min", "E_max", "Tmin_opt"} <= set(names)
    for f in rows:
        assert f.expr.free_symbols <= set(PARAMETERS), f.name
        assert f.label and f.doc, f.name
        assert f.args == tuple(s for s in PARAMETERS if s in f.expr.free_symbols)


def test_args_are_in_cli_order():
    c = _by_name()
    # t_dmax = T1 + Tmin + T/2 (t1 = 0): the parameters T, T1, Tmin in CLI order
    assert c["t_dmax"].args == (T, T1, Tmin)
    assert c["t_dmin"].args == (T1, Tmin)


def test_relations_between_rows():
    c = _by_name()
    # the average velocity is the distance per period
    assert sp.cancel(c["V"].expr - c["X"].expr / T) == 0
    assert sp.cancel(c["t_dmax"].expr - c["t_dmin"].expr - T / 2) == 0
    assert sp.cancel(c["P_u_over_floor"].expr * c["P_u_floor"].expr - c["P_u"].expr) == 0
    # the quadratics in Tmin, coefficient by coefficient, give back the formula
    for key in ("P_u", "E_min", "E_max"):
        a, b, k = (c[f"{key}_{p}"].expr for p in "abc")
        assert sp.cancel(a * Tmin**2 + b * Tmin + k - c[key].expr) == 0, key


def test_band_guard_is_the_band_width():
    """band_width(at) = -2 (f_bw + f_fw)(f_u - f_bw)^2 D, D = sigma_H (T1 - sigma_H) +
    sigma_I (T3 - sigma_I) (hand-derived: E_max - E_min = 2 (f_u - f_bw) D), and p_H,
    p_I, lambda_L are guarded by it (0 where it vanishes) and the derivation elsewhere."""
    from wormsym.derive import gait, optimal
    from wormsym.export.catalog import band_width
    from wormsym.model.symbols import T3, f_bw, f_fw, f_u

    at = optimal.attainable()
    T3e = gait.durations()[T3]
    D = at.sigma_H * (T1 - at.sigma_H) + at.sigma_I * (T3e - at.sigma_I)
    assert sp.cancel(band_width(at) + 2 * (f_bw + f_fw) * (f_u - f_bw) ** 2 * D) == 0
    assert sp.cancel(at.E_max - at.E_min - 2 * (f_u - f_bw) * D) == 0
    c = _by_name()
    for key, raw in (("p_H", at.p_H), ("p_I", at.p_I), ("lambda_L", at.lam)):
        (zero, cond), (main, true) = c[key].expr.args
        assert zero == 0 and true == sp.true and main == raw
        assert sp.cancel(cond.lhs - band_width(at)) == 0 and cond.rhs == 0
