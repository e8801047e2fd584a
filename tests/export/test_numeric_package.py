"""wormsym.export.numeric_package: the generator of wormsym/numeric/formulas.py and
evaluators.py. That the committed modules are its output is checked in
tests/numeric/test_formulas.py and tests/numeric/test_evaluators.py; here, the structure
of the texts and the exact branch of a guard, against the catalogue and the error model."""

import ast
from fractions import Fraction

import pytest

from wormsym.export import errors
from wormsym.export import numeric_package as gen
from wormsym.export.catalog import catalog


@pytest.fixture(scope="module")
def module():
    ns = {}
    exec(compile(gen.python_source(), "formulas.py", "exec"), ns)
    return ns


def test_every_formula_has_its_functions_and_safe_exponent(module):
    for f in catalog():
        for suffix in ("", "_bound", "_exact"):
            assert callable(module[f.name + suffix]), f.name + suffix
        _, _, deg = errors.value_and_bound(f)
        assert module["SAFE_EXPONENT"][f.name] == errors.EXP_BUDGET // deg
        assert module["ARGS"][f.name] == tuple(f.arg_names)
    for name in ("violation", "feasible", "attainable", "_span"):
        assert callable(module[name])


def test_a_guard_takes_its_exact_branch_where_the_band_is_one_value(module):
    """``lambda_L`` is 0 by definition where E_min = E_max (catalog.band_guard); at
    ``T1 = 0`` the f_u arcs have no length, the band is one value and ``0/0`` is avoided."""
    at = dict(T=8, f_bw=1, f_fw=Fraction(1, 2), f_u=3, L=5, T1=0, u1=0, v1=0, Tmin=0)

    def exact(name):
        return module[name + "_exact"](*(Fraction(at[a]) for a in module["ARGS"][name]))

    assert exact("E_min") == exact("E_max")
    assert exact("lambda_L") == 0


def test_the_evaluators_module_wraps_every_formula():
    text = gen.evaluators_source()
    tree = ast.parse(text)
    defs = [n.name for n in tree.body if isinstance(n, ast.FunctionDef)]
    assert defs == [f.name for f in catalog()]
    assert gen.HEADER in text and gen.HEADER in gen.python_source()
