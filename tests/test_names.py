"""Package-wide rules on names and imports, read statically from every module's source.

* one class per name: no two classes of the package (top-level ``class`` statements and
  ``Literal`` / ``Union`` type aliases) share a name, so that a name in the docs, a
  message or an import means one thing;
* imports at the top: an ``import`` inside a function is allowed only where it saves
  something, that is for a heavy or optional third-party package (:data:`LAZY_PACKAGES`),
  for a module of the package that loads such a package the importing module does not
  load itself, or for an entry of :data:`ALLOWED` with its reason (the start-up time of
  a verb, a guard that must be in place first). Everything else goes to the top of its
  module. Entries of :data:`ALLOWED` that match no import any more fail too;
* short signatures: no public function of the package takes more than
  :data:`MAX_PARAMETERS` parameters (the generated numeric modules aside), the few listed
  in :data:`LONG_SIGNATURES` with their reasons.
"""

from __future__ import annotations

import ast
from collections import defaultdict
from functools import cache
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "wormsym"

#: third-party packages imported where they are needed: slow to import (seconds for
#: SymPy, matplotlib, Dask; tenths for SciPy's submodules, numpy) or not installed by
#: default (the peers, cluster and book extras); also every ``jupyter*`` package
LAZY_PACKAGES = frozenset(
    {
        "sympy",
        "scipy",
        "matplotlib",
        "numpy",
        "mpmath",
        "flint",
        "casadi",
        "mujoco",
        "highspy",
        "dask",
        "distributed",
        "pyarrow",
        "tqdm",
        "nbformat",
        "nbclient",
        "nbconvert",
        "jupytext",
        "myst_nb",
        "myst_parser",
        "IPython",
        "PIL",
        "selenium",
        "pypdf",
        "yaml",
    }
)

#: (importing module, imported module) -> why the import stays inside its function
ALLOWED: dict[tuple[str, str], str] = {
    ("wormsym", "importlib.metadata"): (
        "start-up: `import wormsym` imports nothing, so that the command line's Ctrl-C "
        "guard is in place before any slow import (importlib.metadata takes tens of ms)"
    ),
    ("wormsym.__main__", "wormsym.app.interrupt"): (
        "the Ctrl-C guard: an interrupt while the app loads is one line, exit 130"
    ),
    ("wormsym.__main__", "wormsym.app.cli"): (
        "loaded under the Ctrl-C guard of wormsym.app.interrupt (see run's docstring)"
    ),
    ("wormsym.app.cli", "wormsym.verbs.sweep"): (
        "start-up: the sweep's engine loads multiprocessing, concurrent.futures and logging "
        "(about 50 ms), which no other verb needs (tests/app/test_sweep.py: "
        "test_evaluate_does_not_import_the_sweep)"
    ),
    ("wormsym.app.cli", "shlex"): (
        "only an internal error's line quotes the command with it; not loaded at start-up otherwise"
    ),
    ("wormsym.app.cli", "wormsym.verbs.book"): (
        "start-up: the book build loads concurrent.futures, multiprocessing and compileall "
        "(about 40 ms), which only `wormsym book` needs"
    ),
    ("wormsym.app.cli", "wormsym.app.extras"): (
        "start-up: the extras' check loads importlib.metadata (tens of ms), needed only "
        "when a verb misses an optional package"
    ),
    ("wormsym.app.cli", "wormsym.model.schema"): (
        "start-up: the model files' JSON Schema (about 20 ms) is only `wormsym models --schema`'s"
    ),
}


def _lazy_package(top: str) -> bool:
    """Whether ``top`` is one of :data:`LAZY_PACKAGES` (any ``jupyter*`` package too)."""
    return top in LAZY_PACKAGES or top.startswith("jupyter")


def module_name(path: Path) -> str:
    """``wormsym.a.b`` for ``wormsym/a/b.py`` (a package: its ``__init__.py``)."""
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


@cache
def sources() -> dict[str, str]:
    """Every module of the package: name -> source."""
    return {module_name(p): p.read_text() for p in sorted(PACKAGE.rglob("*.py"))}


@cache
def parse(src: str) -> ast.Module:
    """``ast.parse(src)``, once per source (the package's are parsed by several tests)."""
    return ast.parse(src)


# -- one class per name ------------------------------------------------------------------


def _is_type_alias(node: ast.stmt) -> list[str]:
    """The names a module-level ``X = Literal[...]`` (or ``Union[...]``) defines."""
    if not isinstance(node, ast.Assign | ast.AnnAssign) or node.value is None:
        return []
    v = node.value
    if not (isinstance(v, ast.Subscript) and isinstance(v.value, ast.Name)):
        return []
    if v.value.id not in ("Literal", "Union"):
        return []
    targets = node.targets if isinstance(node, ast.Assign) else [node.target]
    return [t.id for t in targets if isinstance(t, ast.Name)]


def class_names(srcs: dict[str, str]) -> dict[str, list[str]]:
    """Class (and type alias) name -> the modules that define it, at module level."""
    out: dict[str, list[str]] = defaultdict(list)
    for mod, src in srcs.items():
        for node in parse(src).body:
            if isinstance(node, ast.ClassDef):
                out[node.name].append(mod)
            for name in _is_type_alias(node):
                out[name].append(f"{mod} (type alias)")
    return dict(out)


def shared_names(srcs: dict[str, str]) -> dict[str, list[str]]:
    """The class names defined in more than one place."""
    return {k: v for k, v in class_names(srcs).items() if len(v) > 1}


def test_no_two_classes_share_a_name():
    clash = shared_names(sources())
    assert not clash, "class names defined twice (rename one to say what it is):\n" + "\n".join(
        f"{k}: {', '.join(v)}" for k, v in sorted(clash.items())
    )


def test_the_name_check_can_fail():
    srcs = {
        "wormsym.a": "class Block:\n    pass\n",
        "wormsym.b": "from typing import Literal\nBlock = Literal['x']\nclass Other: pass\n",
        "wormsym.c": "def f():\n    class Block: pass\n",  # local: not a name of the package
    }
    assert shared_names(srcs) == {"Block": ["wormsym.a", "wormsym.b (type alias)"]}


def test_the_package_classes_are_seen():
    names = class_names(sources())
    assert names["Block"] == ["wormsym.model.crawler"]
    assert names["Excursion"] == ["wormsym.model.params (type alias)"]
    assert "SymbolicBlock" in names and "CasePiece" in names and "ExcursionExtremes" in names


# -- imports at the top ------------------------------------------------------------------


def _targets(node: ast.Import | ast.ImportFrom, mod: str, modules: set[str]) -> list[str]:
    """The modules an import statement of module ``mod`` loads (submodules resolved)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    base = node.module or ""
    if node.level:
        pkg = mod if mod in modules and _is_package(mod) else mod.rpartition(".")[0]
        for _ in range(node.level - 1):
            pkg = pkg.rpartition(".")[0]
        base = f"{pkg}.{base}" if base else pkg
    return [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names]


def _is_package(mod: str) -> bool:
    return (ROOT / mod.replace(".", "/") / "__init__.py").is_file()


def _is_type_checking(node: ast.If) -> bool:
    t = node.test
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (
        isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING"
    )


def _module_level(tree: ast.Module):
    """The import statements run when the module loads (no function, no TYPE_CHECKING)."""
    stack: list[ast.AST] = list(tree.body)
    while stack:
        node = stack.pop()
        if isinstance(node, ast.Import | ast.ImportFrom):
            yield node
        elif isinstance(node, ast.If) and _is_type_checking(node):
            stack.extend(node.orelse)
        elif isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda):
            continue
        else:
            stack.extend(ast.iter_child_nodes(node))


def _in_functions(node: ast.AST, fn: str | None = None):
    """``(function name, import statement)`` for every import inside a function."""
    for child in ast.iter_child_nodes(node):
        if isinstance(child, ast.Import | ast.ImportFrom) and fn is not None:
            yield fn, child
        elif isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
            yield from _in_functions(child, child.name)
        else:
            yield from _in_functions(child, fn)


def lazy_import_violations(srcs: dict[str, str]) -> set[tuple[str, str]]:
    """``(module, imported)`` pairs of in-function imports that save nothing.

    An import inside a function is justified when the imported module is of a
    :data:`LAZY_PACKAGES` package, or is a module of the package whose loading (its
    module-level imports, transitively, and its parent packages) reaches such a package
    that the importing module itself does not reach. Each pair is reported once, however
    many functions repeat it (an in-function import repeated in a nested function counts
    once too).
    """
    modules = set(srcs)
    trees = {m: parse(s) for m, s in srcs.items()}
    direct = {
        m: {t for node in _module_level(tr) for t in _targets(node, m, modules)}
        for m, tr in trees.items()
    }

    @cache
    def heavy(mod: str) -> frozenset[str]:
        seen, todo, found = set(), [mod], set()
        while todo:
            m = todo.pop()
            if m in seen:
                continue
            seen.add(m)
            parts = m.split(".")
            todo += [".".join(parts[:i]) for i in range(1, len(parts)) if ".".join(parts[:i])]
            if m in direct:
                for t in direct[m]:
                    top = t.split(".")[0]
                    if _lazy_package(top):
                        found.add(top)
                    elif t in modules or top == "wormsym":
                        todo.append(t)
        return frozenset(found)

    bad = set()
    for m, tr in trees.items():
        for _fn, node in _in_functions(tr):
            for t in _targets(node, m, modules):
                top = t.split(".")[0]
                if _lazy_package(top):
                    continue
                if t in modules and heavy(t) - heavy(m):
                    continue
                bad.add((m, t))
    return bad


def test_imports_are_at_the_top_unless_lazy_saves_something():
    bad = lazy_import_violations(sources())
    unlisted = sorted(bad - set(ALLOWED))
    assert not unlisted, (
        "imports inside functions that save nothing (move them to the top of the module, "
        "or list them in ALLOWED with the reason):\n" + "\n".join(f"{m}: {t}" for m, t in unlisted)
    )


def test_every_allowed_lazy_import_is_still_needed():
    stale = sorted(set(ALLOWED) - lazy_import_violations(sources()))
    assert not stale, "ALLOWED entries that match no lazy import any more (delete them):\n" + (
        "\n".join(f"{m}: {t}" for m, t in stale)
    )


def test_the_lazy_import_check_can_fail():
    srcs = {
        "wormsym": "",
        "wormsym.light": "import json\n",
        "wormsym.heavy": "import sympy\n",
        "wormsym.user": (
            "import numpy\n"
            "def f():\n    import json\n    from wormsym import light\n"
            "def g():\n    from wormsym import heavy\n    import scipy.optimize\n"
        ),
        "wormsym.sym": "import sympy\ndef h():\n    from wormsym import heavy\n",
    }
    assert lazy_import_violations(srcs) == {
        ("wormsym.user", "json"),
        ("wormsym.user", "wormsym.light"),
        ("wormsym.sym", "wormsym.heavy"),  # sympy is loaded at the top already: no saving
    }


def test_type_checking_imports_are_not_module_level():
    tree = ast.parse("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import sympy\n")
    mods = [t for node in _module_level(tree) for t in _targets(node, "wormsym.x", set())]
    assert mods == ["typing"]


# -- short signatures ------------------------------------------------------------------------

#: the most parameters a public function of the package takes (``self``/``cls`` not
#: counted; ``*args`` and ``**kwargs`` count one each): more travel as a typed object (a
#: dataclass of options, a ``Problem``, ``Constants``)
MAX_PARAMETERS = 8
#: modules the rule does not cover: generated, one parameter per input of the formula
#: (``wormsym export --lang python`` writes them; the nine gait inputs and more)
GENERATED = ("wormsym.numeric.formulas", "wormsym.numeric.evaluators")
#: public functions with more parameters still, each with its reason
LONG_SIGNATURES: dict[str, str] = {}


def long_signatures(srcs: dict[str, str]) -> dict[str, int]:
    """``module.function`` (or ``module.Class.method``) -> its parameter count, for every
    public function and public method of a public class with more than
    :data:`MAX_PARAMETERS` (``__init__`` is public: it is the class's signature)."""
    out: dict[str, int] = {}

    def visit(body: list[ast.stmt], prefix: str, in_class: bool) -> None:
        for node in body:
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                if node.name.startswith("_") and node.name != "__init__":
                    continue
                a = node.args
                names = [x.arg for x in [*a.posonlyargs, *a.args, *a.kwonlyargs]]
                if in_class and names and names[0] in ("self", "cls"):
                    names = names[1:]
                n = len(names) + (a.vararg is not None) + (a.kwarg is not None)
                if n > MAX_PARAMETERS:
                    out[f"{prefix}.{node.name}"] = n
            elif isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                visit(node.body, f"{prefix}.{node.name}", True)

    for mod, src in srcs.items():
        if mod not in GENERATED:
            visit(parse(src).body, mod, False)
    return out


def test_no_public_function_takes_more_than_8_parameters():
    found = long_signatures(sources())
    bad = sorted(
        f"{name}: {n} parameters" for name, n in found.items() if name not in LONG_SIGNATURES
    )
    assert not bad, (
        f"public functions with more than {MAX_PARAMETERS} parameters (group them in an "
        "options dataclass, a Problem or Constants):\n" + "\n".join(bad)
    )
    stale = sorted(set(LONG_SIGNATURES) - set(found))
    assert not stale, f"LONG_SIGNATURES entries that are short now (delete them): {stale}"


def test_the_parameter_check_can_fail():
    srcs = {
        "wormsym.a": (
            "def nine(a, b, c, d, e, f, g, h, i): pass\n"
            "def eight(a, b, c, d, e, f, g, *rest): pass\n"
            "def _private(a, b, c, d, e, f, g, h, i): pass\n"
            "def star(a, b, c, d, e, f, g, *args, **kw): pass\n"
            "class C:\n"
            "    def method(self, a, b, c, d, e, f, g, h): pass\n"
            "    def __init__(self, a, b, c, d, e, f, g, h, *, i): pass\n"
            "class _Hidden:\n"
            "    def method(self, a, b, c, d, e, f, g, h, i): pass\n"
        ),
        "wormsym.numeric.formulas": "def P_u(a, b, c, d, e, f, g, h, i): pass\n",
    }
    assert long_signatures(srcs) == {"wormsym.a.nine": 9, "wormsym.a.star": 9,
                                     "wormsym.a.C.__init__": 9}  # fmt: skip
