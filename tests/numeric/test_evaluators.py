"""wormsym.numeric.evaluators: one explicit, generated function per formula."""

import ast
import inspect
from pathlib import Path

import pytest

from wormsym import numeric
from wormsym.numeric import evaluators, formulas
from wormsym.numeric.validate import NEEDED

SHIPPED = Path(evaluators.__file__)


def test_every_formula_has_an_explicit_function_with_its_parameters():
    """Read from the file (what grep and an IDE see), not from the module's objects."""
    tree = ast.parse(SHIPPED.read_text())
    defs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    assert list(defs) == list(formulas.ARGS)
    for name, node in defs.items():
        assert [a.arg for a in node.args.kwonlyargs] == [*formulas.ARGS[name], "invalid"], name
        assert node.args.kwarg is not None and node.args.kwarg.arg == "more"
        doc = ast.get_docstring(node)
        assert f"``{formulas.LABELS[name]}``" in doc and "Parameters" in doc, name


def test_the_package_exports_them_with_their_signatures():
    for name in formulas.ARGS:
        fn = getattr(numeric, name)
        assert fn is getattr(evaluators, name) and fn.__name__ == name
        params = inspect.signature(fn).parameters
        assert [p for p in params if params[p].default is NEEDED] == list(formulas.ARGS[name])
        assert name in numeric.__all__


def test_a_missing_parameter_is_named():
    with pytest.raises(TypeError, match=r"X\(\) needs u1 \(it depends on"):
        numeric.X(T=10, f_bw=1, f_fw=0.1, T1=0.3)


@pytest.mark.slow  # runs the derivations (the catalogue)
def test_generated_module_is_up_to_date():
    """Fails when `wormsym export --lang python --out wormsym/numeric` was not re-run."""
    from wormsym.export import languages

    assert SHIPPED.read_text() == languages.evaluators_source()
