"""Generated numeric evaluators: up to date, equal to exact evaluation, validated."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from gaits import points
from hypothesis import given

from wormsym import catalog, export, numeric
from wormsym.params import ParameterError
from wormsym.symbols import CODE_NAME

SHIPPED = Path(numeric.__file__).parent / "formulas.py"
KW = dict(T=10, f_bw=1, f_fw=0.1, f_u=5, L=28, T1=10 / 33, u1=15 / 4, v1=-655 / 132, Tmin=459 / 220)


def test_generated_module_is_up_to_date():
    """Fails when the derivations changed and `wormsym export --lang python --out
    wormsym/numeric` was not re-run."""
    assert SHIPPED.read_text() == export.python_source()


def test_every_catalogue_formula_has_an_evaluator():
    assert set(numeric.NAMES) == {f.name for f in catalog.catalog()}


@given(points)
def test_numeric_equals_exact_rational_evaluation(p):
    kw = {CODE_NAME[s]: float(v) for s, v in p.vals.items()}
    for f in catalog.catalog():
        exact = f.expr.subs(p.vals)
        got = getattr(numeric, f.name)(**kw)
        np.testing.assert_allclose(got, float(exact), rtol=1e-11, atol=1e-12, err_msg=f.name)


def test_broadcasting_matches_scalar_calls():
    T1 = np.linspace(0.1, 0.5, 7)[:, None]
    Tm = np.linspace(0.5, 1, 5)[None, :]
    kw = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=28.0, u1=7.0)
    tlo = numeric.Tmin_lo(**kw, T1=T1)
    thi = numeric.Tmin_hi(**kw, T1=T1)
    Tmin = tlo + Tm * (thi - tlo)
    grid = numeric.P_u(**kw, T1=T1, Tmin=Tmin)
    assert grid.shape == (7, 5)
    for i in range(7):
        for j in range(5):
            assert grid[i, j] == numeric.P_u(**kw, T1=T1[i, 0], Tmin=Tmin[i, j])


def test_validation_names_the_bound_and_nan_option():
    u1 = np.array([3.75, 1.0, 3.75])
    with pytest.raises(ParameterError, match=r"eqn_bound_final_u .* index \(1,\).*\[2\.11"):
        numeric.P_u(**{**KW, "u1": u1})
    out = numeric.P_u(**{**KW, "u1": u1}, invalid="nan")
    assert np.isnan(out[1]) and np.isfinite(out[[0, 2]]).all()
    with pytest.raises(ParameterError, match="T1 must be finite"):
        numeric.T3(T=10, f_bw=1, f_fw=0.1, T1=np.nan)
    with pytest.raises(ParameterError, match="f_bw >= f_fw"):
        numeric.T2(T=10, f_bw=1, f_fw=2)
    with pytest.raises(ParameterError, match="eta > 1"):
        numeric.tau1(**{**KW, "f_u": 1})
    with pytest.raises(TypeError, match="needs"):
        numeric.P_u(T=10)
    with pytest.raises(TypeError, match="unknown parameter"):
        numeric.T2(T=10, f_bw=1, f_fw=0.1, rho=0.1)
    with pytest.raises(ParameterError, match="eqn_bound_final_T1"):
        numeric.T3(T=10, f_bw=1, f_fw=0.1, f_u=5, T1=0.7)


def test_L_attainable():
    assert numeric.L_attainable(**KW)
    assert not numeric.L_attainable(**{**KW, "L": 25.0})


@pytest.mark.parametrize("module", ["wormsym.numeric", "wormsym.simulate", "wormsym.cli"])
def test_fast_layers_do_not_import_sympy(module):
    code = f"import sys, {module}; assert 'sympy' not in sys.modules, 'sympy imported'"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_numeric_uses_no_sympy_expression_at_call():
    assert all(not isinstance(v, sp.Basic) for v in numeric.evaluate_all(**KW).values())
