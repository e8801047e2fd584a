"""Package-wide rules on names and imports, read statically from every module's source.

* one class per name: no two classes of the package (top-level ``class`` statements and
  ``Literal`` / ``Union`` type aliases) share a name, so that a name in the docs, a
  message or an import means one thing;
* imports at the top: an ``import`` inside a function is allowed only where it saves
  something, that is for a heavy or optional third-party package (:data:`LAZY_PACKAGES`),
  for a module of the package that loads such a package the importing module does not
  load itself, or for an entry of :data:`ALLOWED` with its reason (the start-up time of
  a verb, a guard that must be in place first). Everything else goes to the top of its
  module. Entries of :data:`ALLOWED` that match no import any more fail too.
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
    # ---- TO MOVE (other branches): in-function imports of cheap modules in modules
    # ---- owned by the optimize, export, app and pipeline branches and by
    # ---- wormsym/simulate/crawler.py; move each to the top of its module (or give it
    # ---- a reason above) and delete its line here.
    ("wormsym.app.book", "compileall"): "TO MOVE",
    ("wormsym.app.book", "concurrent.futures"): "TO MOVE",
    ("wormsym.app.book", "importlib"): "TO MOVE",
    ("wormsym.app.book", "importlib.util"): "TO MOVE",
    ("wormsym.app.book", "json"): "TO MOVE",
    ("wormsym.app.book", "multiprocessing"): "TO MOVE",
    ("wormsym.app.book", "wormsym"): "TO MOVE",
    ("wormsym.app.book", "wormsym.app.outdir"): "TO MOVE",
    ("wormsym.app.cli", "shlex"): "TO MOVE",
    ("wormsym.app.cli", "textwrap"): "TO MOVE",
    ("wormsym.app.cli", "wormsym"): "TO MOVE",
    ("wormsym.app.cli", "wormsym.app.book"): "TO MOVE",
    ("wormsym.app.cli", "wormsym.app.extras"): "TO MOVE",
    ("wormsym.app.cli", "wormsym.app.optimize_verb"): "TO MOVE",
    ("wormsym.app.cli", "wormsym.app.outdir"): "TO MOVE",
    ("wormsym.app.cli", "wormsym.app.sweep"): "TO MOVE",
    ("wormsym.app.cli", "wormsym.model.crawler"): "TO MOVE",
    ("wormsym.app.cli", "wormsym.model.schema"): "TO MOVE",
    ("wormsym.app.drawing", "re"): "TO MOVE",
    ("wormsym.app.interrupt", "os"): "TO MOVE",
    ("wormsym.app.schemas", "json"): "TO MOVE",
    ("wormsym.app.schemas", "wormsym.design"): "TO MOVE",
    ("wormsym.app.schemas", "wormsym.model.labels"): "TO MOVE",
    ("wormsym.app.sweep", "concurrent.futures"): "TO MOVE",
    ("wormsym.app.sweep", "concurrent.futures.process"): "TO MOVE",
    ("wormsym.app.sweep", "ctypes"): "TO MOVE",
    ("wormsym.app.sweep", "importlib.util"): "TO MOVE",
    ("wormsym.app.sweep", "ipaddress"): "TO MOVE",
    ("wormsym.app.sweep", "logging"): "TO MOVE",
    ("wormsym.app.sweep", "multiprocessing"): "TO MOVE",
    ("wormsym.app.sweep", "multiprocessing.forkserver"): "TO MOVE",
    ("wormsym.app.sweep", "re"): "TO MOVE",
    ("wormsym.app.sweep", "signal"): "TO MOVE",
    ("wormsym.app.sweep", "tempfile"): "TO MOVE",
    ("wormsym.app.sweep", "threading"): "TO MOVE",
    ("wormsym.app.sweep", "wormsym"): "TO MOVE",
    ("wormsym.app.sweep", "wormsym.app.interrupt"): "TO MOVE",
    ("wormsym.app.sweep", "wormsym.app.outdir"): "TO MOVE",
    ("wormsym.design", "wormsym.model.crawler"): "TO MOVE",
    ("wormsym.design", "wormsym.model.labels"): "TO MOVE",
    ("wormsym.optimize.core", "wormsym.design"): "TO MOVE",
    ("wormsym.optimize.core", "wormsym.numeric"): "TO MOVE",
    ("wormsym.optimize.core", "wormsym.numeric.formulas"): "TO MOVE",
    ("wormsym.optimize.core", "wormsym.optimize.lobes"): "TO MOVE",
    ("wormsym.optimize.core", "wormsym.optimize.search"): "TO MOVE",
    ("wormsym.optimize.pontryagin", "wormsym.model.symbols"): "TO MOVE",
    ("wormsym.optimize.pontryagin", "wormsym.optimize.symbolic"): "TO MOVE",
    ("wormsym.optimize.search", "wormsym.simulate"): "TO MOVE",
    ("wormsym.optimize.study", "csv"): "TO MOVE",
    ("wormsym.optimize.study", "re"): "TO MOVE",
    ("wormsym.optimize.study", "wormsym.model.params"): "TO MOVE",
    ("wormsym.simulate.crawler", "json"): "TO MOVE",
    ("wormsym.simulate.crawler", "wormsym.simulate.ivp"): "TO MOVE",
    ("wormsym.simulate.crawler", "wormsym.simulate.closed"): (
        "numpy and SciPy's expm: only for --route closed-form (the rational route's start "
        "stays light)"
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
