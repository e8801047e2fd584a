"""The package layout: layers, their import rules, no import cycles.

The layer map and the direction below are the ones ARCHITECTURE.md describes (written
down once, here, as data; a test checks that ARCHITECTURE.md names the same order).

* every module of the package belongs to exactly one declared layer, and every declared
  name exists (the map cannot go stale silently);
* imports point one way: no module imports a module of a sibling layer or of a higher
  one (:data:`LAYER_ORDER`), at module level, inside a function or under
  ``if TYPE_CHECKING:``, absolute or relative; a failure names both files;
* the import graph of the package, built statically from every ``import`` statement
  (module level and inside functions; ``if TYPE_CHECKING:`` blocks excluded), has no
  cycles;
* ``wormsym.simulate``, ``wormsym.numeric`` and the numeric modules of
  ``wormsym.optimize`` (and what they stand on) import no SymPy, and the symbolic layers
  import no matplotlib: each checked in a fresh interpreter, by importing the modules
  and looking at ``sys.modules``;
* the tests mirror the modules: every module ``wormsym/<layer>/<module>.py`` has its
  test module ``tests/<layer>/test_<module>.py`` (root modules: ``tests/test_<module>.py``),
  and every test module is named after a module or is one of the few listed in
  ``CROSS_CUTTING`` (about the whole package).
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "wormsym"

#: layer -> module names; a name covers the module and, for a package, its submodules
LAYERS: dict[str, tuple[str, ...]] = {
    "root": ("wormsym",),
    "model": ("wormsym.model",),
    "simulate": ("wormsym.simulate",),
    "derive": ("wormsym.derive",),
    "numeric": ("wormsym.numeric",),
    "export": ("wormsym.export",),
    "pipeline": ("wormsym.design",),
    "paper": ("wormsym.paper",),
    "optimize": ("wormsym.optimize",),
    "peers": ("wormsym.peers",),
    "verbs": ("wormsym.verbs",),
    "display": ("wormsym.display",),
    "app": ("wormsym.app",),
    "entry": ("wormsym.__main__",),
}
#: the direction, lowest first: a module imports only its own layer and the layers of
#: lower ranks (never a sibling of its rank, never a higher rank). The ranks are those of
#: ARCHITECTURE.md: model -> simulate / derive -> numeric / export -> pipeline ->
#: paper / optimize / peers -> verbs -> app. ``root`` (the package itself: ``__version__``, no
#: imports) is below everything; ``entry`` (``python -m wormsym``) above the app it runs.
#: ``pipeline`` is ``wormsym.design``, the one module that joins the generated numeric
#: evaluators with the simulator (evaluate, build, simulate a gait): above both its
#: sources, below the paper, the optimiser and the peers that call it.
LAYER_ORDER: tuple[tuple[str, ...], ...] = (
    ("root",),
    ("model",),
    ("simulate", "derive"),
    ("numeric", "export"),
    ("pipeline",),
    ("paper", "optimize", "peers"),
    ("verbs",),
    ("display",),
    ("app",),
    ("entry",),
)
#: imports against the direction still present: (importer, imported) -> why it stays.
#: Empty: no real inversion is left (``wormsym.app.optimize_verb``, CLI code that belongs
#: in the app, imports only the model and is no inversion).
ALLOWED_INVERSIONS: dict[tuple[str, str], str] = {}
#: import cycles still present in this layout
PENDING_CYCLES: list[list[str]] = []

#: layers that must not load SymPy (the generated evaluators, the physics, the numeric
#: optimiser) and the modules they stand on
SYMPY_FREE = (
    "wormsym.numeric",
    "wormsym.simulate",
    "wormsym.optimize",
    "wormsym.design",
    "wormsym.model.params",
    "wormsym.model.force",
    "wormsym.model.labels",
    "wormsym.model.cases",
    "wormsym.model.crawler",
    "wormsym.model.waves",
)
#: the symbolic modules inside a SymPy-free layer (the optimiser's closed forms and
#: Pontryagin's conditions)
SYMPY_ALLOWED = ("wormsym.optimize.symbolic", "wormsym.optimize.pontryagin")
#: the symbolic layers: no plotting
NO_MATPLOTLIB = ("model", "derive", "paper", "export")


def _modules() -> dict[str, Path]:
    """Every module of the package: dotted name -> file."""
    out = {}
    for p in sorted(PACKAGE.rglob("*.py")):
        parts = list(p.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = p
    return out


MODULES = _modules()


def _covers(name: str, module: str) -> bool:
    """``name`` is ``module`` or a package above it (the root package covers only itself)."""
    return module == name or (name != "wormsym" and module.startswith(name + "."))


def layer_of(module: str) -> list[str]:
    """The layers whose most specific declared name covers ``module``."""
    best: dict[str, int] = {}
    for layer, names in LAYERS.items():
        for n in names:
            if _covers(n, module):
                best[layer] = max(best.get(layer, -1), n.count("."))
    if not best:
        return []
    top = max(best.values())
    return sorted(k for k, v in best.items() if v == top)


def _type_checking(node: ast.AST) -> bool:
    t = node.test if isinstance(node, ast.If) else None
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (
        isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING"
    )


def _imports(tree: ast.AST, type_checking: bool = False):
    """Every import statement; ``if TYPE_CHECKING:`` bodies only with ``type_checking``."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.Import | ast.ImportFrom):
            yield node
        for child in ast.iter_child_nodes(node):
            if (
                not type_checking
                and isinstance(node, ast.If)
                and _type_checking(node)
                and child in node.body
            ):
                continue
            stack.append(child)


def _resolve(name: str) -> str:
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name


def import_graph(type_checking: bool = False) -> dict[str, set[str]]:
    """Module -> the package modules it imports (``from p import m`` counts as ``p.m``).

    ``type_checking``: count the imports under ``if TYPE_CHECKING:`` too.
    """
    graph = {}
    for mod, path in MODULES.items():
        is_pkg = path.name == "__init__.py"
        out = set()
        for node in _imports(ast.parse(path.read_text(), str(path)), type_checking):
            if isinstance(node, ast.Import):
                out |= {_resolve(a.name) for a in node.names if a.name.split(".")[0] == "wormsym"}
                continue
            if node.level:
                base = mod.split(".") if is_pkg else mod.split(".")[:-1]
                base = base[: len(base) - node.level + 1]
                src = ".".join(base + ([node.module] if node.module else []))
            else:
                src = node.module or ""
            if src.split(".")[0] != "wormsym":
                continue
            for a in node.names:
                full = f"{src}.{a.name}"
                out.add(full if full in MODULES else _resolve(src))
        out.discard(mod)
        out.discard("")
        graph[mod] = out
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan), sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found = []
    sys.setrecursionlimit(max(10_000, sys.getrecursionlimit()))

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))
        return None

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(found)


def rank_of(layer: str) -> int:
    """The position of ``layer`` in :data:`LAYER_ORDER` (lowest first)."""
    (rank,) = [i for i, group in enumerate(LAYER_ORDER) if layer in group]
    return rank


def inversions(graph: dict[str, set[str]]) -> list[tuple[str, str, str, str]]:
    """``(importer, imported, importer's layer, imported's layer)`` for every edge of
    ``graph`` that points to a sibling or higher layer, sorted."""
    out = []
    for a, targets in graph.items():
        (la,) = layer_of(a)
        for b in targets:
            (lb,) = layer_of(b)
            if la != lb and rank_of(lb) >= rank_of(la):
                out.append((a, b, la, lb))
    return sorted(out)


def _file(module: str) -> str:
    path = MODULES.get(module)
    return str(path.relative_to(ROOT)) if path else f"({module})"


def test_every_module_is_in_exactly_one_layer():
    where = {m: layer_of(m) for m in MODULES}
    assert not [m for m, ls in where.items() if not ls], "modules in no layer"
    assert not {m: ls for m, ls in where.items() if len(ls) > 1}, "modules in two layers"


def test_a_module_outside_the_map_is_in_no_layer():
    """Positive control: the root package does not cover its submodules."""
    assert layer_of("wormsym.nowhere") == [] and layer_of("wormsym") == ["root"]


def test_every_declared_name_exists():
    declared = [n for names in LAYERS.values() for n in names]
    assert len(declared) == len(set(declared))
    assert not [n for n in declared if n not in MODULES], "declared, but no such module"


def test_the_import_graph_sees_known_edges():
    """Positive control for the graph: edges that are there by construction."""
    g = import_graph()
    simulate_pkg = "wormsym.simulate"
    assert f"{simulate_pkg}.chain" in g[simulate_pkg]  # the package re-exports the chain
    assert "wormsym.model.params" in g["wormsym.model.force"]
    assert "wormsym.simulate.crawler" in g["wormsym.paper.beyond"]  # `from p import m`
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_the_order_lists_every_layer_once():
    ranked = [layer for group in LAYER_ORDER for layer in group]
    assert sorted(ranked) == sorted(LAYERS) and len(ranked) == len(set(ranked))


def test_the_direction_check_can_fail():
    """Positive control: upward, sibling and (in a fake package) relative imports are
    reported; downward ones and imports within a layer are not."""
    fake = {
        "wormsym.model.crawler": {"wormsym.simulate.chain", "wormsym.model.params"},
        "wormsym.derive.wave": {"wormsym.simulate.crawler", "wormsym.model.waves"},
        "wormsym.export.exact": {"wormsym.numeric.formulas"},
        "wormsym.app.cli": {"wormsym.paper.reproduce", "wormsym.model.crawler"},
        "wormsym.paper.reproduce": {"wormsym.display.plots"},
        "wormsym.__main__": {"wormsym.app.cli"},
    }
    got = {(a, b) for a, b, _, _ in inversions(fake)}
    assert got == {
        ("wormsym.model.crawler", "wormsym.simulate.chain"),  # up
        ("wormsym.derive.wave", "wormsym.simulate.crawler"),  # sibling
        ("wormsym.export.exact", "wormsym.numeric.formulas"),  # sibling
        ("wormsym.paper.reproduce", "wormsym.display.plots"),  # up
    }
    # the graph resolves relative imports and sees imports inside functions
    src = "from ..simulate import chain\n\ndef f():\n    from wormsym.app import plots\n"
    nodes = list(_imports(ast.parse(src)))
    assert [n.level for n in nodes if isinstance(n, ast.ImportFrom)] == [2, 0] or [
        n.level for n in nodes if isinstance(n, ast.ImportFrom)
    ] == [0, 2]
    src = "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from wormsym.app import cli\n"
    assert len(list(_imports(ast.parse(src)))) == 1
    assert len(list(_imports(ast.parse(src), type_checking=True))) == 2


def test_imports_point_one_way():
    """No module imports a sibling or a higher layer (module level, in functions, under
    ``TYPE_CHECKING``, absolute or relative), except the listed, pending ones."""
    found = inversions(import_graph(type_checking=True))
    bad = [
        f"{_file(a)} ({la}) imports {b} in {_file(b)} ({lb})"
        for a, b, la, lb in found
        if (a, b) not in ALLOWED_INVERSIONS
    ]
    assert not bad, "imports against the layer order:\n" + "\n".join(bad)
    stale = sorted(set(ALLOWED_INVERSIONS) - {(a, b) for a, b, _, _ in found})
    assert not stale, f"allowed inversions that are gone (remove them): {stale}"


def test_no_import_cycles():
    found = cycles(import_graph())
    known = sorted(sorted(c) for c in PENDING_CYCLES)
    assert found == known, f"import cycles: {found}; listed as known: {known}"


def _loaded(modules: list[str], banned: str) -> list[str]:
    """Import ``modules`` in a fresh interpreter; which of them bring in ``banned``."""
    code = (
        "import importlib, json, sys\n"
        f"mods = {modules!r}\n"
        "for m in mods: importlib.import_module(m)\n"
        f"print(json.dumps({banned!r} in sys.modules))\n"
    )

    def run(code: str) -> bool:
        r = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=300
        )
        assert r.returncode == 0, r.stderr[-2000:]
        return json.loads(r.stdout.strip().splitlines()[-1])

    if not run(code):
        return []
    return [m for m in modules if run(code.replace(f"mods = {modules!r}", f"mods = [{m!r}]"))]


def test_numeric_simulate_optimize_import_no_sympy():
    mods = [
        m
        for m in MODULES
        if any(_covers(n, m) for n in SYMPY_FREE) and not any(_covers(n, m) for n in SYMPY_ALLOWED)
    ]
    assert "wormsym.simulate" in mods and "wormsym.numeric.formulas" in mods
    assert _loaded(mods, "sympy") == []


def test_symbolic_layers_import_no_matplotlib():
    mods = [m for m in MODULES if set(layer_of(m)) & set(NO_MATPLOTLIB)]
    mods += list(SYMPY_ALLOWED)
    assert _loaded(mods, "matplotlib") == []


def test_the_banned_module_check_can_fail():
    """Positive control: a module that does import the banned one is reported."""
    assert _loaded(["wormsym.optimize.symbolic"], "sympy") == ["wormsym.optimize.symbolic"]


# -- the tests mirror the modules ---------------------------------------------------------

TESTS = ROOT / "tests"
#: packages whose submodules are data (the register's sections): the package has one test
#: module, named after it; its submodules have none of their own
DATA_PACKAGES = ("wormsym.paper.register",)
#: test modules about the whole package, named after no module (each with its reason)
CROSS_CUTTING = {
    "test_layout.py": "the layers, the import rules, this mirror rule",
    "test_guides.py": "ARCHITECTURE.md and CONTRIBUTING.md name what exists",
    "test_book.py": "the built book: every chapter, page and figure",
    "test_api_properties.py": "properties of the public API across modules",
    "app/test_cli_properties.py": "properties of every CLI command (wormsym.app.cli)",
    "app/test_cli_golden.py": "every verb's output at fixed inputs against its record",
    "test_readme.py": "README.md and book/guide/ name what exists; the examples are real",
    "test_names.py": "one class per name across the package; imports at the top",
    "test_bench.py": "the bench scripts' tables (bench/mutation.py) follow the code they plant in",
}


def mirror_of(module: str) -> Path:
    """``tests/<layer>/test_<module>.py`` for ``wormsym.<layer>.<module>``; a root
    module's test is ``tests/test_<module>.py`` (``__main__``: ``tests/test_main.py``)."""
    parts = module.split(".")[1:]
    name = parts[-1].strip("_")
    return TESTS.joinpath(*parts[:-1], f"test_{name}.py")


def _needs_tests() -> list[str]:
    """Every module but the package ``__init__`` files and the data packages' submodules
    (a data package itself needs one)."""
    out = []
    for mod, path in MODULES.items():
        if any(mod.startswith(p + ".") for p in DATA_PACKAGES):
            continue
        if path.name == "__init__.py" and mod not in DATA_PACKAGES:
            continue
        out.append(mod)
    return out


def test_the_mirror_rule_maps_known_names():
    """Positive control: the map on names whose test files are known."""
    assert mirror_of("wormsym.simulate.chain") == TESTS / "simulate" / "test_chain.py"
    assert mirror_of("wormsym.design") == TESTS / "test_design.py"
    assert mirror_of("wormsym.__main__") == TESTS / "test_main.py"
    assert mirror_of("wormsym.paper.register") == TESTS / "paper" / "test_register.py"
    needs = _needs_tests()
    assert "wormsym.model.modes" in needs and "wormsym.paper.register" in needs
    assert "wormsym.simulate" not in needs and "wormsym.paper.register.step1" not in needs


def test_every_module_has_its_test_module():
    missing = [
        f"{m}: no {mirror_of(m).relative_to(ROOT)}"
        for m in _needs_tests()
        if not mirror_of(m).is_file()
    ]
    assert not missing, "modules without their test module:\n" + "\n".join(missing)


def test_every_test_module_names_a_module():
    named = {mirror_of(m) for m in _needs_tests()}
    stray = [
        str(p.relative_to(ROOT))
        for p in sorted(TESTS.rglob("test_*.py"))
        if p not in named and p.relative_to(TESTS).as_posix() not in CROSS_CUTTING
    ]
    assert not stray, (
        "test modules named after no module (move them, or list them in CROSS_CUTTING):\n"
        + "\n".join(stray)
    )
    assert all((TESTS / f).is_file() for f in CROSS_CUTTING), "CROSS_CUTTING lists a lost file"


def test_every_test_directory_is_a_package_of_the_layer():
    """Test directories are the layers' (``tests/<layer>/``), each a package, so that
    equal basenames in two layers (``test_bounds.py``) are distinct modules."""
    for d in sorted(
        p for p in TESTS.iterdir() if p.is_dir() and not p.name.startswith((".", "__"))
    ):
        assert (PACKAGE / d.name / "__init__.py").is_file(), f"tests/{d.name}: no such layer"
        assert (d / "__init__.py").is_file(), f"tests/{d.name}/__init__.py is missing"


# -- the app only parses and prints -----------------------------------------------------------

#: the computing layers: the app reaches them through wormsym.verbs only
COMPUTING = ("wormsym.numeric", "wormsym.simulate", "wormsym.optimize", "wormsym.design",
             "wormsym.derive")  # fmt: skip
#: app modules that need the computing layers' types: none (the figures, the motions and the
#: formula layout are the display layer, ``wormsym.display``; the report, the schemas, the
#: stored searches and the book build are verbs)
PRESENTATION: dict[str, str] = {}
#: argparse's private names that no function of the app may touch
ARGPARSE_PRIVATE = ("_actions", "_SubParsersAction", "_option_string_actions", "_HelpAction",
                    "_StoreAction", "_subparsers", "_positionals", "_optionals")  # fmt: skip


def app_violations(module: str, src: str) -> list[str]:
    """What in ``src`` (module ``module`` of the app) is not parsing or printing."""
    out = []
    for node in ast.walk(ast.parse(src)):
        if isinstance(node, ast.Attribute) and node.attr in ARGPARSE_PRIVATE:
            out.append(f"{module}:{node.lineno}: touches argparse's {node.attr}")
        if isinstance(node, ast.ImportFrom | ast.Import) and module not in PRESENTATION:
            names = [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            if isinstance(node, ast.ImportFrom) and node.module == "wormsym":
                names = [f"wormsym.{a.name}" for a in node.names]
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            for n in names:
                if any(n == c or n.startswith(c + ".") for c in COMPUTING):
                    out.append(f"{module}:{node.lineno}: imports {n} (go through wormsym.verbs)")
    return out


def test_the_app_only_parses_and_prints():
    """No function of wormsym/app touches argparse internals, and a verb's logic (a check,
    a computation) lives below the app: the app imports the computing layers only through
    wormsym.verbs (presentation modules aside, :data:`PRESENTATION`)."""
    found = []
    for path in sorted((PACKAGE / "app").glob("*.py")):
        found += app_violations(f"wormsym.app.{path.stem}", path.read_text(encoding="utf-8"))
    assert not found, "\n".join(found)
    assert set(PRESENTATION) <= {f"wormsym.app.{p.stem}" for p in (PACKAGE / "app").glob("*.py")}


def test_the_app_rule_can_fail():
    bad = (
        "import argparse\nfrom wormsym.design import simulate_gait\n"
        "def f(p):\n"
        "    return [a for a in p._actions if isinstance(a, argparse._SubParsersAction)]\n"
        "def g():\n    from wormsym import numeric\n"
    )
    found = app_violations("wormsym.app.cli", bad)
    assert len(found) == 4, found
    assert app_violations("wormsym.app.cli", "from wormsym.verbs import optimize\n") == []
