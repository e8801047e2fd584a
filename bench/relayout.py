"""Move wormsym's flat package into its layer packages (issue 11, item 4), in one step.

Usage (from the repository root, with every other change committed)::

    .venv/bin/python bench/relayout.py            # apply (git mv + rewrites), prints each step
    .venv/bin/python bench/relayout.py --dry-run  # only show where each module goes
    .venv/bin/python bench/relayout.py --check    # exit 0 if applied, 1 if not

What it does, in order (each step prints one line):

1. discovers every file under ``wormsym/`` (tracked and untracked, not ignored) and places
   each by :data:`MODULE_MOVES` / :data:`STAYS` / :data:`DATA_MOVES`; a module or data file
   it does not know how to place stops it before anything is changed (exit 2);
2. rewrites every relative import inside the package as an absolute ``wormsym.`` import;
3. breaks the import cycles (:data:`SYMBOL_MOVES`): moves the named top-level definitions
   to the module where they belong, with the imports they need, imports them back where the
   old module still uses or exports them, and points the importers at the new place;
4. ``git mv``\\ s the modules into ``wormsym/model``, ``derive``, ``paper``, ``export``,
   ``app`` (new packages with their docstrings) and the built-in crawler models;
5. rewrites every import and every ``wormsym.<old>`` name and ``wormsym/<old>`` path in the
   repository's ``*.py, *.md, *.toml, *.yml, *.yaml, *.cfg, *.txt, *.cff, *.ipynb`` files and
   ``.ci/run`` (the package, tests, bench, notebooks, book configuration, README, the
   console script in pyproject.toml) -- not CHANGELOG.md (history) nor this script;
6. regroups ``book/api.md`` by layer, splices ``bench/relayout_README_layout.md`` over the
   README's ``## Layout`` section, writes the new layer map into ``tests/test_layout.py``;
7. sorts the rewritten imports (``ruff check --fix --select I``), checks the new import
   graph has no cycles and every module is in a layer, and regenerates
   ``wormsym/numeric/formulas.py`` (``wormsym export --lang python``) if its text changed.

It is idempotent: on an applied tree it says so and exits 0; a half-applied tree (some old
modules and some new ones) is an error, and an error after step 1 prints how to go back to
the last commit. It commits nothing unless ``--commit``. Afterwards: re-make the editable
install for the ``wormsym`` console script (``.venv/bin/pip install -e . --no-deps``;
``python -m wormsym`` works at once), run ``ruff check wormsym tests bench`` and the suite.

Rehearsal (never on the working checkout): copy the repository without ``.venv`` and
``_build``, commit everything in the copy, run this script there with the copy first on
``PYTHONPATH``, and run the tests there.
"""

from __future__ import annotations

import argparse
import ast
import builtins
import re
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
T0 = time.monotonic()

# -- the layout ---------------------------------------------------------------------------
#: new layer packages: dotted name -> (layer, package docstring)
PACKAGES = {
    "wormsym.model": (
        "model",
        "The model as data: symbols, parameters, the friction law, modes, crawlers.\n"
        "Symbols and the one parameter table with its rules (``symbols``, ``params``,\n"
        "``labels``), TABLE I's numbering (``cases``), the friction law and the eight modes\n"
        "(``modes``) and N-block crawlers from TOML model files (``crawler``; the built-in\n"
        "models are ``crawlers/*.toml``). ``params``, ``labels``, ``cases`` and ``crawler``\n"
        "load no SymPy.",
    ),
    "wormsym.derive": (
        "derive",
        "The derivations, in the paper's order, and the generic schedule route.\n"
        "The gait (``gait``), STEP 1 (``boundary``, ``excursion``), STEP 2\n"
        "(``performance``), STEP 3 and 5 (``optimal``), STEP 4 (``bounds``), and the generic\n"
        "piecewise-constant-schedule route (``schedule``) with its results beyond the paper\n"
        "(``extensions``). SymPy; no plotting.",
    ),
    "wormsym.paper": (
        "paper",
        "The paper itself: what it printed, compared, and its examples reproduced.\n"
        "Its printed formulas (``printed``, for comparison only), the equation register by\n"
        "paper section (``register``), the worked example (``examples``), the second problem\n"
        "as the paper places it (``second_problem``), independent checks of the optimal\n"
        "control (``checks``) and the reproduction of the Simulations section\n"
        "(``reproduce``).",
    ),
    "wormsym.export": (
        "export",
        "Code from the derivations: the catalogue, exact evaluation, every language.\n"
        "One catalogue of formulas (``catalog``), exact rational evaluation compiled from it\n"
        "(``exact``) and SymPy's printers for every language (``languages``; its Python\n"
        "output is :mod:`wormsym.numeric.formulas`).",
    ),
    "wormsym.app": (
        "app",
        "Presentation only: the command line and the book.\n"
        "The ``wormsym`` command (``cli``), the book build (``book``), figures (``plots``),\n"
        "book helpers (``present``), the derivation report (``report``) and output folders\n"
        "(``outdir``). No mathematics here.",
    ),
}
#: the paragraph of wormsym/__init__.py's docstring that names the layers
PACKAGE_DOC = """\
Layers (the README's *Layout*): :mod:`wormsym.model` (symbols, parameters, the friction
law and modes, crawler models), :mod:`wormsym.derive` (the paper's steps in its order and
the generic schedule route), :mod:`wormsym.paper` (printed forms, the register, examples,
the reproduction), :mod:`wormsym.export` and :mod:`wormsym.numeric` (code generated from
the derivations), :mod:`wormsym.simulate` (the physics, no SymPy), :mod:`wormsym.design`
(evaluate, build, simulate), :mod:`wormsym.optimize`, :mod:`wormsym.peers` and
:mod:`wormsym.app` (command line and book).
"""
#: old module -> new module (a package moves with its submodules)
MODULE_MOVES = {
    "wormsym.symbols": "wormsym.model.symbols",
    "wormsym.params": "wormsym.model.params",
    "wormsym.labels": "wormsym.model.labels",
    "wormsym.cases": "wormsym.model.cases",
    "wormsym.model": "wormsym.model.modes",
    "wormsym.crawler": "wormsym.model.crawler",
    "wormsym.calculus": "wormsym.derive.calculus",
    "wormsym.gait": "wormsym.derive.gait",
    "wormsym.boundary": "wormsym.derive.boundary",
    "wormsym.excursion": "wormsym.derive.excursion",
    "wormsym.performance": "wormsym.derive.performance",
    "wormsym.optimal": "wormsym.derive.optimal",
    "wormsym.bounds": "wormsym.derive.bounds",
    "wormsym.schedule": "wormsym.derive.schedule",
    "wormsym.extensions": "wormsym.derive.extensions",
    "wormsym.printed": "wormsym.paper.printed",
    "wormsym.register": "wormsym.paper.register",
    "wormsym.examples": "wormsym.paper.examples",
    "wormsym.checks": "wormsym.paper.checks",
    "wormsym.second_problem": "wormsym.paper.second_problem",
    "wormsym.reproduce": "wormsym.paper.reproduce",
    "wormsym.export": "wormsym.export.languages",
    "wormsym.catalog": "wormsym.export.catalog",
    "wormsym.exact": "wormsym.export.exact",
    "wormsym.cli": "wormsym.app.cli",
    "wormsym.book": "wormsym.app.book",
    "wormsym.plots": "wormsym.app.plots",
    "wormsym.present": "wormsym.app.present",
    "wormsym.report": "wormsym.app.report",
    "wormsym.outdir": "wormsym.app.outdir",
}
#: modules and packages that stay where they are: name -> layer
STAYS = {
    "wormsym": "root",
    "wormsym.__main__": "root",
    "wormsym.design": "pipeline",
    "wormsym.numeric": "numeric",
    "wormsym.simulate": "simulate",
    "wormsym.optimize": "optimize",
    "wormsym.peers": "peers",
}
#: data folders: old path -> new path (relative to the repository)
DATA_MOVES = {"wormsym/models": "wormsym/model/crawlers"}
#: the one line that locates the built-in models, before -> after
DATA_LOCATORS = {
    "wormsym/model/crawler.py": (
        'MODEL_DIR = Path(__file__).parent / "models"',
        'MODEL_DIR = Path(__file__).parent / "crawlers"',
    )
}
#: the layer order (the README's, and tests/test_layout.py's map)
LAYER_ORDER = (
    "root", "model", "derive", "paper", "numeric", "export", "simulate", "pipeline",
    "optimize", "peers", "app",
)  # fmt: skip


@dataclass(frozen=True)
class SymbolMove:
    """Top-level definitions that move to break an import cycle (old module names)."""

    src: str
    dst: str
    names: tuple[str, ...]
    why: str
    dst_doc: str = ""  # docstring when ``dst`` is a new module


SYMBOL_MOVES = (
    SymbolMove(
        "wormsym.excursion",
        "wormsym.optimal",
        ("AttainableResult", "p_arc", "_J_one_arc", "attainable"),
        "excursion -> optimal -> performance -> excursion: the attainable band needs STEP 3's "
        "bang-bang G, so it is derived after STEP 3, in optimal (STEP 3 and 5)",
    ),
    SymbolMove(
        "wormsym.optimize.core",
        "wormsym.optimize.problem",
        ("PROBLEMS", "EXCURSIONS", "REL_E", "Problem", "Gait", "measure", "admissible"),
        "optimize.core <-> optimize.search: the problem, the gait and its exact measurement "
        "are what both the global search and the local improvement stand on",
        '"""The optimisation problem, a candidate gait and its exact measurement.\n\n'
        ":class:`Problem` (energy or speed, the excursion variant and the constants),\n"
        ":class:`Gait` (a piecewise-constant force and initial velocities), :func:`measure`\n"
        "(one exactly simulated period) and :func:`admissible` (periodic, ``|f| <= f_u``,\n"
        "the excursion condition). Shared by :mod:`wormsym.optimize.core` and\n"
        ':mod:`wormsym.optimize.search` (numeric, SymPy-free).\n"""\n',
    ),
    SymbolMove(
        "wormsym.simulate",
        "wormsym.simulate.run",
        ("simulate",),
        "simulate.periodic -> simulate (package) -> simulate.periodic: the dispatcher between "
        "the exact and the ivp route moves out of the package's __init__",
        '"""The one entry point of the simulator: the exact event-driven route or solve_ivp.\n\n'
        "Re-exported as :func:`wormsym.simulate.simulate`; a module of its own so that the\n"
        'package\'s modules (periodic orbits) can call it without importing the package.\n"""\n',
    ),
)

#: text files rewritten (suffixes), files and folders never touched
SUFFIXES = {".py", ".md", ".toml", ".yml", ".yaml", ".cfg", ".txt", ".cff", ".ipynb"}
EXTRA_FILES = {".ci/run"}
SKIP = {"CHANGELOG.md", "bench/relayout.py", "bench/relayout_README_layout.md"}
SKIP_DIRS = ("_build/", ".venv/", "book/_build/")


#: set once the script starts changing files (an error after that says how to go back)
STARTED: list[bool] = []


class RelayoutError(Exception):
    """A condition the script cannot handle: it stops with this message."""


def say(msg: str) -> None:
    """One progress line with the elapsed time."""
    print(f"[relayout {time.monotonic() - T0:6.1f}s] {msg}", flush=True)


def git(*args: str, check: bool = True) -> str:
    """Run git in the repository."""
    r = subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True)
    if check and r.returncode:
        raise RelayoutError(f"git {' '.join(args)}: {r.stderr.strip()}")
    return r.stdout


# -- names and files ----------------------------------------------------------------------
def mod_path(name: str, pkg: bool) -> str:
    """``wormsym.a.b`` -> ``wormsym/a/b.py`` (or ``.../__init__.py``)."""
    base = name.replace(".", "/")
    return f"{base}/__init__.py" if pkg else f"{base}.py"


def repo_files() -> list[str]:
    """Tracked and untracked (not ignored) files, repository-relative."""
    out = git("ls-files", "-co", "--exclude-standard").splitlines()
    return sorted({f for f in out if (ROOT / f).is_file() and "__pycache__" not in f})


def package_modules(files: list[str]) -> dict[str, str]:
    """Dotted module name -> path, for every .py file of the package."""
    mods = {}
    for f in files:
        if f.startswith("wormsym/") and f.endswith(".py"):
            parts = f[:-3].split("/")
            if parts[-1] == "__init__":
                parts.pop()
            mods[".".join(parts)] = f
    return mods


def longest(name: str, table: dict[str, str]) -> str | None:
    """The longest key of ``table`` that is ``name`` or a dotted prefix of it."""
    best = None
    for k in table:
        if (name == k or name.startswith(k + ".")) and (best is None or len(k) > len(best)):
            best = k
    return best


def new_name(name: str) -> str:
    """Where an old dotted module (or module attribute) name goes."""
    k = longest(name, MODULE_MOVES)
    return name if k is None else MODULE_MOVES[k] + name[len(k) :]


def layer_package(name: str) -> str:
    """``wormsym.derive.gait`` -> ``wormsym.derive``."""
    return ".".join(name.split(".")[:2])


def plan(files: list[str]) -> tuple[list[tuple[str, str]], dict[str, str]]:
    """File moves ``[(old, new)]`` and the layer of every module; raise on the unknown."""
    moves, layers, unknown = [], {}, []
    for f in files:
        if not f.startswith("wormsym/"):
            continue
        data = next((k for k in DATA_MOVES if f.startswith(k + "/")), None)
        if data is not None:
            moves.append((f, DATA_MOVES[data] + f[len(data) :]))
            continue
        parts = f.removesuffix(".py").split("/")
        if not f.endswith(".py"):  # a data file: it moves with the package folder it is in
            folder = ".".join(parts[:-1])
            k, s = longest(folder, MODULE_MOVES), longest(folder, STAYS)
            if k is not None and (s is None or len(k) > len(s)):
                moves.append((f, new_name(folder).replace(".", "/") + "/" + parts[-1]))
            elif s is not None and s != "wormsym":
                pass
            else:
                unknown.append(f"{f} (a data file outside any known package or data folder)")
            continue
        is_pkg = parts[-1] == "__init__"
        name = ".".join(parts[:-1] if is_pkg else parts)
        k, s = longest(name, MODULE_MOVES), longest(name, STAYS)
        if is_pkg and name in PACKAGES:  # a new layer package (step 4 creates them)
            layers[name] = PACKAGES[name][0]
        elif k is not None and (s is None or len(k) > len(s)):
            tgt = new_name(name)
            layers[tgt] = PACKAGES[layer_package(tgt)][0]
            moves.append((f, mod_path(tgt, is_pkg)))
        elif s is not None and (s != "wormsym" or name == "wormsym" or name == "wormsym.__main__"):
            layers[name] = STAYS[s]
        else:
            unknown.append(f"{f} (module {name}: no place for it in MODULE_MOVES or STAYS)")
    if unknown:
        raise RelayoutError(
            "do not know where these go (add them to MODULE_MOVES, STAYS or DATA_MOVES in "
            "bench/relayout.py):\n  " + "\n  ".join(unknown)
        )
    for sm in SYMBOL_MOVES:  # modules created by the cycle fixes
        if new_name(sm.dst) not in layers:
            layers[new_name(sm.dst)] = layers[new_name(sm.src)]
    for pkg, (layer, _) in PACKAGES.items():
        layers[pkg] = layer
    return moves, layers


def state(files: list[str]) -> str:
    """``"old"``, ``"applied"`` or ``"mixed"``."""
    fs = set(files)
    old = [o for o in MODULE_MOVES if mod_path(o, False) in fs or mod_path(o, True) in fs]
    done = all(mod_path(p, True) in fs for p in PACKAGES) and any(
        mod_path(new_name(o), False) in fs or mod_path(new_name(o), True) in fs
        for o in MODULE_MOVES
    )
    if done and not [o for o in old if o not in PACKAGES]:
        return "applied"
    if not any(mod_path(p, True) in fs for p in PACKAGES):
        return "old"
    return "mixed"


# -- import statements --------------------------------------------------------------------
@dataclass
class Stmt:
    """One import statement found in a text: its span, node and indentation."""

    start: int
    end: int
    node: ast.Import | ast.ImportFrom
    indent: str


def _offsets(text: str) -> list[int]:
    out, n = [0], 0
    for line in text.splitlines(keepends=True):
        n += len(line)
        out.append(n)
    return out


def _span(text_offsets: list[int], node: ast.AST, line0: int = 0, col0: int = 0):
    a = text_offsets[node.lineno - 1 + line0] + node.col_offset + (col0 if node.lineno == 1 else 0)
    b = text_offsets[node.end_lineno - 1 + line0] + node.end_col_offset
    b += col0 if node.end_lineno == 1 else 0
    return a, b


def py_imports(text: str, path: str) -> list[Stmt]:
    """Every import statement of a Python file (any scope)."""
    tree = ast.parse(text, path)
    offs = _offsets(text)
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import | ast.ImportFrom):
            a, b = _span(offs, node)
            line_start = offs[node.lineno - 1]
            out.append(Stmt(a, b, node, text[line_start:a]))
    return sorted(out, key=lambda s: s.start)


_IMPORT_LINE = re.compile(r"^([ \t]*)(?:from[ \t]+wormsym\b|import[ \t]+wormsym\b)", re.M)


def text_imports(text: str) -> list[Stmt]:
    """Import statements of wormsym in a non-Python text (notebook cells, Markdown)."""
    out = []
    for m in _IMPORT_LINE.finditer(text):
        indent = m.group(1)
        start = m.start() + len(indent)
        end = text.find("\n", start)
        end = len(text) if end < 0 else end
        snippet = text[start:end]
        if "(" in snippet and ")" not in snippet:
            close = text.find(")", end)
            if close < 0:
                continue
            end = close + 1
            snippet = text[start:end]
        code = snippet.split("#", 1)[0].rstrip().rstrip(";").rstrip("`").rstrip()
        try:
            tree = ast.parse(code.replace("\n" + indent, "\n"))
        except SyntaxError:
            continue
        if len(tree.body) == 1 and isinstance(tree.body[0], ast.Import | ast.ImportFrom):
            node = tree.body[0]
            out.append(Stmt(start, start + len(code), node, indent))
    return out


def imports_of(text: str, path: str) -> list[Stmt]:
    """Import statements of a file of any kind."""
    return py_imports(text, path) if path.endswith(".py") else text_imports(text)


def format_from(module: str, names: list[tuple[str, str | None]]) -> str:
    """``from module import a, b as c``."""
    parts = [n if a is None or a == n else f"{n} as {a}" for n, a in names]
    return f"from {module} import {', '.join(parts)}"


def format_import(node: ast.Import) -> str:
    """``import a.b as c, d``."""
    return "import " + ", ".join(
        a.name if a.asname is None else f"{a.name} as {a.asname}" for a in node.names
    )


def apply_edits(text: str, edits: list[tuple[int, int, str]]) -> str:
    """Replace spans (non-overlapping) of ``text``."""
    for a, b, new in sorted(edits, key=lambda e: e[0], reverse=True):
        text = text[:a] + new + text[b:]
    return text


def all_modules() -> set[str]:
    """Every module name of the package as it is on disk now."""
    return set(package_modules(repo_files()))


# -- step 2: relative imports -> absolute ---------------------------------------------------
def absolutize(text: str, module: str, is_pkg: bool, path: str) -> str:
    """Rewrite every relative import of ``module`` as an absolute one."""
    edits = []
    for st in py_imports(text, path):
        n = st.node
        if isinstance(n, ast.ImportFrom) and n.level:
            base = module.split(".") if is_pkg else module.split(".")[:-1]
            base = base[: len(base) - n.level + 1]
            absolute = ".".join(base + ([n.module] if n.module else []))
            head = re.match(r"from\s+\.+[\w.]*", text[st.start : st.end])
            if head is None:
                raise RelayoutError(f"{path}:{n.lineno}: cannot read the relative import")
            edits.append((st.start, st.start + head.end(), f"from {absolute}"))
    return apply_edits(text, edits)


# -- step 3: moving definitions -------------------------------------------------------------
def _binding_of(node: ast.stmt) -> dict[str, tuple]:
    """Names bound by a top-level statement and what they are."""
    out: dict[str, tuple] = {}
    if isinstance(node, ast.Import):
        for a in node.names:
            if a.asname:
                out[a.asname] = ("import", a.name)
            else:
                out[a.name.split(".")[0]] = ("import", a.name.split(".")[0])
    elif isinstance(node, ast.ImportFrom):
        for a in node.names:
            out[a.asname or a.name] = ("from", node.module, a.name)
    elif isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
        out[node.name] = ("def",)
    elif isinstance(node, ast.Assign | ast.AnnAssign | ast.AugAssign):
        targets = node.targets if isinstance(node, ast.Assign) else [node.target]
        for t in targets:
            for x in ast.walk(t):
                if isinstance(x, ast.Name):
                    out[x.id] = ("def",)
    return out


def top_bindings(tree: ast.Module) -> dict[str, tuple]:
    """Every name bound at the top level of a module (imports under ``if`` included)."""
    out: dict[str, tuple] = {}
    for node in tree.body:
        if isinstance(node, ast.If | ast.Try):
            for sub in ast.walk(node):
                if isinstance(sub, ast.Import | ast.ImportFrom):
                    out.update(_binding_of(sub))
        else:
            out.update(_binding_of(node))
    return out


def bound_inside(nodes: list[ast.AST]) -> set[str]:
    """Names bound anywhere inside ``nodes`` (arguments, assignments, local imports...)."""
    out = set()
    for top in nodes:
        for x in ast.walk(top):
            if isinstance(x, ast.Name) and isinstance(x.ctx, ast.Store | ast.Del):
                out.add(x.id)
            elif isinstance(x, ast.arg):
                out.add(x.arg)
            elif (
                isinstance(x, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef)
                and x not in nodes
            ):
                out.add(x.name)
            elif isinstance(x, ast.Import | ast.ImportFrom):
                out.update(_binding_of(x))
            elif isinstance(x, ast.ExceptHandler) and x.name:
                out.add(x.name)
    return out


def loaded_names(nodes: list[ast.AST]) -> set[str]:
    """Names read anywhere inside ``nodes``."""
    return {
        x.id
        for top in nodes
        for x in ast.walk(top)
        if isinstance(x, ast.Name) and isinstance(x.ctx, ast.Load)
    }


def _stmt_lines(text: str, node: ast.stmt) -> tuple[int, int]:
    """0-based [first, last) line range of a top-level statement with its decorators and the
    comment lines directly above it."""
    lines = text.splitlines()
    first = min([node.lineno] + [d.lineno for d in getattr(node, "decorator_list", [])]) - 1
    while first > 0 and lines[first - 1].startswith("#"):
        first -= 1
    return first, node.end_lineno


def import_line(binding: tuple, name: str) -> str:
    """The import statement that binds ``name`` as ``binding`` does."""
    if binding[0] == "import":
        mod = binding[1]
        return f"import {mod}" if mod == name else f"import {mod} as {name}"
    return format_from(binding[1], [(binding[2], name)])


def insert_imports(text: str, lines: list[str], path: str) -> str:
    """Add import lines after the last top-level import of a module (or its docstring)."""
    if not lines:
        return text
    tree = ast.parse(text, path)
    last = 0
    for i, node in enumerate(tree.body):
        if isinstance(node, ast.Import | ast.ImportFrom):
            last = node.end_lineno
        elif i == 0 and isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant):
            last = node.end_lineno
    src = text.splitlines(keepends=True)
    return "".join(src[:last] + [ln + "\n" for ln in lines] + src[last:])


def remove_unused_imports(text: str, path: str) -> str:
    """Drop top-level import names a module no longer uses (``__all__`` counts as use)."""
    tree = ast.parse(text, path)
    used = loaded_names([tree])
    used |= {
        x.value.id
        for x in ast.walk(tree)
        if isinstance(x, ast.Attribute) and isinstance(x.value, ast.Name)
    }
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(
            isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets
        ):
            used |= {c.value for c in ast.walk(node.value) if isinstance(c, ast.Constant)}
    offs = _offsets(text)
    edits = []
    for node in tree.body:
        if not isinstance(node, ast.Import | ast.ImportFrom) or (
            isinstance(node, ast.ImportFrom) and node.module == "__future__"
        ):
            continue
        keep = [a for a in node.names if (a.asname or a.name.split(".")[0]) in used]
        if len(keep) == len(node.names):
            continue
        a, b = offs[node.lineno - 1], offs[node.end_lineno]
        if not keep:
            edits.append((a, b, ""))
        elif isinstance(node, ast.ImportFrom):
            edits.append(
                (a, b, format_from(node.module, [(k.name, k.asname) for k in keep]) + "\n")
            )
        else:
            node.names = keep
            edits.append((a, b, format_import(node) + "\n"))
    return apply_edits(text, edits)


def move_symbols(sm: SymbolMove, mods: dict[str, str]) -> list[str]:
    """Move ``sm.names`` from ``sm.src`` to ``sm.dst`` (old names); return the files written."""
    src_path = mods.get(sm.src)
    if src_path is None:
        raise RelayoutError(f"cycle fix: module {sm.src} not found")
    src_text = (ROOT / src_path).read_text()
    src_tree = ast.parse(src_text, src_path)
    nodes, spans = [], []
    for node in src_tree.body:
        names = set(_binding_of(node))
        if names and names <= set(sm.names) and not isinstance(node, ast.Import | ast.ImportFrom):
            nodes.append(node)
            spans.append(_stmt_lines(src_text, node))
    found = {n for node in nodes for n in _binding_of(node)}
    if found != set(sm.names):
        raise RelayoutError(
            f"cycle fix {sm.src} -> {sm.dst}: expected top-level definitions "
            f"{sorted(sm.names)}, found {sorted(found)}; update SYMBOL_MOVES"
        )
    src_lines = src_text.splitlines(keepends=True)
    merged: list[list[int]] = []
    for a, b in spans:  # spans separated only by blank lines stay one block
        if merged and all(not ln.strip() for ln in src_lines[merged[-1][1] : a]):
            merged[-1][1] = b
        else:
            merged.append([a, b])
    segment = "\n\n".join("".join(src_lines[a:b]) for a, b in merged).rstrip() + "\n"
    remaining = "".join(
        line for i, line in enumerate(src_lines) if not any(a <= i < b for a, b in spans)
    )
    remaining = re.sub(r"\n{4,}", "\n\n\n", remaining)

    dst_path = mods.get(sm.dst)
    new_dst = dst_path is None
    if new_dst:
        dst_path = mod_path(sm.dst, False)
        future = (
            "from __future__ import annotations\n"
            if "from __future__ import annotations" in src_text
            else ""
        )
        dst_text = sm.dst_doc + ("\n" + future if future else "")
    else:
        dst_text = (ROOT / dst_path).read_text()
    dst_tree = ast.parse(dst_text, dst_path)
    dst_b, src_b = top_bindings(dst_tree), top_bindings(src_tree)
    seg_tree = ast.parse(segment)
    # local imports of dst itself inside the moved code: drop them, call dst's names directly
    edits: list[tuple[int, int, str]] = []
    offs = _offsets(segment)
    self_aliases = set()
    for x in ast.walk(seg_tree):
        if isinstance(x, ast.ImportFrom) and any(f"{x.module}.{a.name}" == sm.dst for a in x.names):
            other = [a for a in x.names if f"{x.module}.{a.name}" != sm.dst]
            self_aliases |= {
                a.asname or a.name for a in x.names if f"{x.module}.{a.name}" == sm.dst
            }
            a, b = offs[x.lineno - 1], offs[x.end_lineno]
            line_indent = re.match(r"[ \t]*", segment[a:b]).group(0)
            edits.append(
                (
                    a,
                    b,
                    (
                        line_indent
                        + format_from(x.module, [(o.name, o.asname) for o in other])
                        + "\n"
                    )
                    if other
                    else "",
                )
            )
    for x in ast.walk(seg_tree):
        if (
            isinstance(x, ast.Attribute)
            and isinstance(x.value, ast.Name)
            and x.value.id in self_aliases
        ):
            if x.attr not in dst_b:
                raise RelayoutError(
                    f"cycle fix: moved code uses {sm.dst}.{x.attr}, which is not top-level there"
                )
            edits.append((*_span(offs, x), x.attr))
    local = bound_inside(seg_tree.body) - self_aliases
    free = loaded_names(seg_tree.body) - local - set(sm.names) - set(dir(builtins)) - self_aliases
    need: list[str] = []
    src_alias = sm.src.rsplit(".", 1)[1]
    qualify = set()
    for n in sorted(free):
        sb, db = src_b.get(n), dst_b.get(n)
        if sb is None:
            raise RelayoutError(f"cycle fix: moved code reads {n!r}, bound nowhere in {sm.src}")
        if db is not None and db == sb and db[0] != "def":
            continue
        if sb[0] == "def":
            if db is None:
                need.append(format_from(sm.src, [(n, None)]))
            else:
                qualify.add(n)
        elif db is None:
            need.append(import_line(sb, n))
        else:
            raise RelayoutError(f"cycle fix: {n!r} means different things in {sm.src} and {sm.dst}")
    if qualify:
        if src_alias in dst_b and dst_b[src_alias] != ("from", sm.src.rsplit(".", 1)[0], src_alias):
            raise RelayoutError(f"cycle fix: {src_alias!r} is taken in {sm.dst}")
        if src_alias not in dst_b:
            need.append(format_from(sm.src.rsplit(".", 1)[0], [(src_alias, None)]))
        for x in ast.walk(seg_tree):
            if isinstance(x, ast.Name) and x.id in qualify and isinstance(x.ctx, ast.Load):
                edits.append((*_span(offs, x), f"{src_alias}.{x.id}"))
    segment = apply_edits(segment, edits)
    if new_dst:
        dst_text = dst_text + "\n" + "\n".join(dict.fromkeys(need)) + "\n\n\n" + segment
    else:
        dst_text = insert_imports(dst_text, list(dict.fromkeys(need)), dst_path)
        dst_text = dst_text.rstrip() + "\n\n\n" + segment
    # import back what the old module still uses or exports
    rem_tree = ast.parse(remaining, src_path)
    used = loaded_names([rem_tree])
    for node in rem_tree.body:
        if isinstance(node, ast.Assign) and any(
            isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets
        ):
            used |= {c.value for c in ast.walk(node.value) if isinstance(c, ast.Constant)}
    back = [n for n in sm.names if n in used]
    if back:
        remaining = insert_imports(
            remaining, [format_from(sm.dst, [(n, None) for n in back])], src_path
        )
    remaining = remove_unused_imports(remaining, src_path)
    (ROOT / dst_path).write_text(dst_text)
    (ROOT / src_path).write_text(remaining)
    ast.parse(dst_text, dst_path)
    return [src_path, dst_path]


def follow_moved_text(sm: SymbolMove, path: str, text: str) -> str:
    """Calls ``f(..., "<src file>", "<source text>", ...)`` (bench/mutation.py's entries)
    whose source text moved with the definitions now name the file it moved to."""
    if not path.endswith(".py"):
        return text
    src_file, dst_file = mod_path(sm.src, False), mod_path(sm.dst, False)
    srcs = {}
    for f, m in ((src_file, sm.src), (mod_path(sm.src, True), sm.src), (dst_file, sm.dst)):
        if (ROOT / f).exists():
            srcs[m] = (f, (ROOT / f).read_text())
    if sm.src not in srcs or sm.dst not in srcs:
        return text
    src_path, src_text = srcs[sm.src]
    dst_text = srcs[sm.dst][1]
    offs = _offsets(text)
    edits = []
    for call in ast.walk(ast.parse(text, path)):
        if not isinstance(call, ast.Call):
            continue
        args = call.args
        for a, b in zip(args, args[1:], strict=False):
            if (
                isinstance(a, ast.Constant)
                and a.value == src_path
                and isinstance(b, ast.Constant)
                and isinstance(b.value, str)
                and b.value not in src_text
                and b.value in dst_text
            ):
                edits.append((*_span(offs, a), repr(dst_file).replace("'", '"')))
    return apply_edits(text, edits)


def drop_alias_if_unused(text: str, alias: str, path: str) -> str:
    """Remove ``alias`` from the import statements binding it if nothing reads it."""
    tree = ast.parse(text, path)
    if alias in loaded_names([tree]):
        return text
    offs = _offsets(text)
    edits = []
    for st in py_imports(text, path):
        n = st.node
        keep = [a for a in n.names if (a.asname or a.name.split(".")[0]) != alias]
        if len(keep) == len(n.names):
            continue
        a, b = offs[n.lineno - 1], offs[n.end_lineno]
        if not keep:
            edits.append((a, b, ""))
        elif isinstance(n, ast.ImportFrom):
            edits.append(
                (a, b, st.indent + format_from(n.module, [(k.name, k.asname) for k in keep]) + "\n")
            )
        else:
            edits.append((a, b, st.indent + format_import(ast.Import(names=keep)) + "\n"))
    return apply_edits(text, edits)


def repoint_symbols(sm: SymbolMove, src_path: str, path: str, text: str, reexported: bool) -> str:
    """Point imports of the moved names (and ``src_alias.name``) at ``sm.dst`` (old names).

    Where the old module re-exports them, only files inside its package are changed (those
    are the ones that would close the cycle); otherwise every file.
    """
    src_dir = src_path.rsplit("/", 1)[0]
    if reexported and not path.startswith(src_dir + "/"):
        return text
    moved = set(sm.names)
    edits = []
    src_aliases: list[tuple[str, Stmt]] = []
    dst_bound = False
    for st in imports_of(text, path):
        n = st.node
        if isinstance(n, ast.ImportFrom) and n.module == sm.src and not n.level:
            mv = [(a.name, a.asname) for a in n.names if a.name in moved]
            if mv:
                rest = [(a.name, a.asname) for a in n.names if a.name not in moved]
                new = [format_from(sm.dst, mv)] + ([format_from(sm.src, rest)] if rest else [])
                edits.append((st.start, st.end, ("\n" + st.indent).join(new)))
        for a in n.names:
            full = f"{n.module}.{a.name}" if isinstance(n, ast.ImportFrom) else a.name
            if full == sm.src and (isinstance(n, ast.ImportFrom) or a.asname):
                src_aliases.append((a.asname or a.name, st))
            if full == sm.dst and (isinstance(n, ast.ImportFrom) or a.asname):
                dst_bound = True
    if not reexported and src_aliases:
        dst_alias = sm.dst.rsplit(".", 1)[1]
        pat = re.compile(
            r"\b("
            + "|".join(re.escape(a) for a, _ in src_aliases)
            + r")\.("
            + "|".join(moved)
            + r")\b"
        )
        uses = list(pat.finditer(text))
        for m in uses:
            edits.append((m.start(), m.end(), f"{dst_alias}.{m.group(2)}"))
        if uses and not dst_bound:
            _, st = src_aliases[0]
            parent, leaf = sm.dst.rsplit(".", 1)
            edits.append((st.end, st.end, "\n" + st.indent + format_from(parent, [(leaf, None)])))
    text = apply_edits(text, edits)
    if edits and path.endswith(".py") and not reexported:
        for alias, _ in src_aliases:
            text = drop_alias_if_unused(text, alias, path)
    if sm.src + "." in text and not reexported:
        text = re.sub(
            r"\b" + re.escape(sm.src) + r"\.(" + "|".join(moved) + r")\b", sm.dst + r".\1", text
        )
    return text


# -- step 5: module names, everywhere -------------------------------------------------------
_DOTTED = re.compile(r"(?<![\w./-])wormsym((?:\.\w+)+)")
_PATH = re.compile(r"(?<![\w./-])wormsym((?:/[\w.-]+)+/?)")


#: the old modules that are packages (filled before the move; a module's name without
#: ``.py`` is not rewritten as a path)
OLD_PACKAGES: set[str] = {"wormsym.register"}


def _old_paths() -> dict[str, str]:
    """Old file/folder path -> new, for the path rewrite (``wormsym/model.py``...)."""
    out = dict(DATA_MOVES)
    for old, new in MODULE_MOVES.items():
        o, n = old.replace(".", "/"), new.replace(".", "/")
        out[o + ".py"] = n + ".py"
        if old in OLD_PACKAGES:  # a package folder
            out[o] = n
    return out


_ESCAPED = re.compile(r"wormsym(\\{1,2}\.)(?:\(([^()]*)\)|([\w\\.]*\w))")


def _escaped(m: re.Match) -> str:
    """``wormsym\\.(a\\.B|c)`` (a regular expression in a config) with new names."""
    sep = m.group(1)

    def one(name: str) -> str:
        return new_name("wormsym." + name.replace(sep, "."))[len("wormsym.") :].replace(".", sep)

    if m.group(2) is not None:
        return f"wormsym{sep}(" + "|".join(one(a) for a in m.group(2).split("|")) + ")"
    return f"wormsym{sep}" + one(m.group(3))


def rewrite_names(text: str) -> str:
    """Old dotted module names and paths -> new, in one pass (never twice)."""
    text = _ESCAPED.sub(_escaped, text)
    text = _DOTTED.sub(lambda m: new_name(m.group(0)), text)
    paths = _old_paths()

    def path(m: re.Match) -> str:
        s = m.group(0)
        core = s.rstrip("/")
        keys = [k for k in paths if core == k or core.startswith(k + "/")]
        if not keys:
            return s
        k = max(keys, key=len)
        return paths[k] + s[len(k) :]

    return _PATH.sub(path, text)


def rewrite_import(st: Stmt) -> str | None:
    """The statement(s) replacing one import statement, or None if it does not change."""
    n = st.node
    if isinstance(n, ast.Import):
        if not any(new_name(a.name) != a.name for a in n.names):
            return None
        return format_import(
            ast.Import(names=[ast.alias(new_name(a.name), a.asname) for a in n.names])
        )
    if n.level or not n.module or n.module.split(".")[0] != "wormsym":
        return None
    groups: dict[str, list[tuple[str, str | None]]] = {}
    changed = False
    for a in n.names:
        full = f"{n.module}.{a.name}"
        if longest(full, MODULE_MOVES) == full or (a.name != "*" and full in MODULE_MOVES):
            tgt = new_name(full)
            parent, leaf = tgt.rsplit(".", 1)
            alias = a.asname or (a.name if leaf != a.name else None)
            groups.setdefault(parent, []).append((leaf, alias))
            changed |= tgt != full
        else:
            mod = new_name(n.module)
            groups.setdefault(mod, []).append((a.name, a.asname))
            changed |= mod != n.module
    if not changed:
        return None
    return ("\n" + st.indent).join(format_from(m, names) for m, names in groups.items())


def rewrite_file(path: str, text: str) -> str:
    """Imports (structurally) and every other old name/path (textually) of one file."""
    stmts = imports_of(text, path)
    out, pos = [], 0
    for st in stmts:
        if st.start < pos:
            continue
        out.append(rewrite_names(text[pos : st.start]))
        new = rewrite_import(st)
        out.append(text[st.start : st.end] if new is None else new)
        pos = st.end
    out.append(rewrite_names(text[pos:]))
    return "".join(out)


MAX_LINE = 100


def wrap_long_lines(text: str, path: str) -> str:
    """Split the lines the longer names pushed over the line length (Python files).

    A plain string literal inside brackets is split into two adjacent literals (the same
    value); a docstring or comment line is wrapped at a space. Other long lines stay.
    """
    import io
    import tokenize

    lines = text.splitlines(keepends=True)
    long = {i for i, ln in enumerate(lines) if len(ln.rstrip("\n")) > MAX_LINE and "wormsym" in ln}
    if not long:
        return text
    depth, repl = 0, {}
    for tok in tokenize.generate_tokens(io.StringIO(text).readline):
        if tok.type == tokenize.OP and tok.string in "([{":
            depth += 1
        elif tok.type == tokenize.OP and tok.string in ")]}":
            depth -= 1
        i = tok.start[0] - 1
        if i not in long or i in repl:
            continue
        line = lines[i]
        body = line.rstrip("\n")
        indent = re.match(r"[ \t]*", line).group(0)
        if (
            tok.type == tokenize.COMMENT
            and body.lstrip().startswith("#")
            and tok.start[0] == tok.end[0]
        ):
            cut = body.rfind(" ", len(indent) + 2, MAX_LINE)
            if cut > 0:
                repl[i] = body[:cut] + "\n" + indent + "# " + body[cut + 1 :] + "\n"
        elif tok.type == tokenize.STRING and tok.start[0] == tok.end[0] and depth > 0:
            lit = tok.string
            if not re.fullmatch(r'"[^"\\]*"', lit) or body[: tok.start[1]].strip():
                continue
            rest = body[tok.end[1] :]
            cut = lit.rfind(" ", 1, MAX_LINE - tok.start[1] - 2)
            if cut > 1:
                repl[i] = f'{indent}{lit[: cut + 1]}"\n{indent}"{lit[cut + 1 :]}{rest}\n'
        elif tok.type == tokenize.STRING and tok.start[0] < tok.end[0]:  # a docstring line
            for j in range(tok.start[0], tok.end[0] - 1):
                if j in long and j not in repl:
                    b = lines[j].rstrip("\n")
                    ind = re.match(r"[ \t]*", b).group(0)
                    cut = b.rfind(" ", len(ind) + 1, MAX_LINE)
                    if cut > 0:
                        repl[j] = b[:cut] + "\n" + ind + b[cut + 1 :] + "\n"
    return "".join(repl.get(i, ln) for i, ln in enumerate(lines))


_FILE_UP = re.compile(r"Path\(__file__\)(\.resolve\(\))?((?:\.parent)+|\.parents\[(\d+)\])")


def fix_file_paths(text: str, old: str, new: str) -> str:
    """``Path(__file__)...parent`` chains that reach the repository: one more per level.

    A chain that stays inside the package (a module's own data) cannot be moved blindly:
    unless :data:`DATA_LOCATORS` handles the file, that is an error.
    """
    old_dirs, new_dirs = old.count("/"), new.count("/")

    def up(m: re.Match) -> str:
        n = int(m.group(3)) + 1 if m.group(3) is not None else m.group(2).count(".parent")
        if n <= old_dirs:
            if new in DATA_LOCATORS:
                return m.group(0)
            raise RelayoutError(f"{old}: {m.group(0)} points inside the package; place it by hand")
        k = n + new_dirs - old_dirs
        chain = f".parents[{k - 1}]" if m.group(3) is not None else ".parent" * k
        return f"Path(__file__){m.group(1) or ''}{chain}"

    return _FILE_UP.sub(up, text)


# -- step 6: the book's API page, the README, the layer map ---------------------------------
LAYER_TITLES = {
    "root": "The package",
    "model": "The model (`wormsym.model`)",
    "derive": "The derivations (`wormsym.derive`)",
    "paper": "The paper (`wormsym.paper`)",
    "numeric": "Generated numeric evaluators (`wormsym.numeric`)",
    "export": "Exported code and exact evaluation (`wormsym.export`)",
    "simulate": "The simulator (`wormsym.simulate`)",
    "pipeline": "The pipeline: evaluate, build, simulate (`wormsym.design`)",
    "optimize": "Global optima and bounds (`wormsym.optimize`)",
    "peers": "Peer tools (`wormsym.peers`)",
    "app": "Command line and book (`wormsym.app`)",
}


def layer_of(name: str, layers: dict[str, str]) -> str:
    """The layer of a module name, by its longest known prefix."""
    k = longest(name, layers)
    if k is None:
        raise RelayoutError(f"book/api.md documents {name}, which is in no layer")
    return layers[k]


def regroup_api(text: str, layers: dict[str, str]) -> str:
    """``book/api.md``: the automodule entries grouped under one heading per layer."""
    first = text.find("```{eval-rst}")
    if first < 0:
        raise RelayoutError("book/api.md: no eval-rst block")
    head = text[:first]
    last = text.rfind("```", first + 3)
    tail = text[last + 3 :]
    body = text[first:last]
    entries: list[tuple[str, str]] = []
    for m in re.finditer(r"^\.\. automodule:: (\S+)\n((?:[ \t]+\S.*\n)*)", body, re.M):
        entries.append((m.group(1), m.group(0).rstrip() + "\n"))
    stripped = re.sub(r"^\.\. automodule:: \S+\n(?:[ \t]+\S.*\n)*", "", body, flags=re.M)
    stray = [ln for ln in stripped.splitlines() if ln.strip() and not ln.startswith("```")]
    if stray:
        raise RelayoutError(f"book/api.md: text between the entries it cannot place: {stray[:3]}")
    head = head.replace(
        "The package follows the paper: each module is one step of the derivation.",
        "One section per layer of the package (the README's *Layout*): the model, the\n"
        "derivations in the paper's order, the paper's own forms and register, the generated\n"
        "and exported code, the simulator, the pipeline, the optimiser and the command line.",
    )
    by_layer: dict[str, list[str]] = {}
    listed = {name for name, _ in entries}
    for pkg, (layer, _) in PACKAGES.items():  # each section opens with its package's docstring
        if pkg not in listed:
            by_layer.setdefault(layer, []).append(f".. automodule:: {pkg}\n")
    for name, block in entries:
        by_layer.setdefault(layer_of(name, layers), []).append(block)
    parts = [head.rstrip() + "\n"]
    for layer in LAYER_ORDER:
        if layer in by_layer:
            parts.append(
                f"\n## {LAYER_TITLES[layer]}\n\n```{{eval-rst}}\n"
                + "\n".join(by_layer[layer])
                + "```\n"
            )
    return "".join(parts) + tail.lstrip("\n")


def splice_readme(text: str) -> str:
    """Replace the README's ``## Layout`` section by bench/relayout_README_layout.md."""
    new = (ROOT / "bench/relayout_README_layout.md").read_text().rstrip() + "\n"
    m = re.search(r"^## Layout\n.*?(?=^## |\Z)", text, re.M | re.S)
    if m is None:
        raise RelayoutError("README.md: no '## Layout' section")
    rest = text[m.end() :]
    return text[: m.start()] + new + ("\n" + rest if rest else "")


def layer_map_block(layers: dict[str, str]) -> str:
    """The ``LAYERS`` block of tests/test_layout.py for the new layout."""
    by: dict[str, list[str]] = {}
    for pkg, (layer, _) in PACKAGES.items():
        by.setdefault(layer, []).append(pkg)
    for name, layer in STAYS.items():
        by.setdefault(layer, []).append(name)
    lines = [
        "# --- LAYERS (written by bench/relayout.py) ---",
        "#: layer -> module names; a name covers the module and, for a package, its submodules",
        "LAYERS: dict[str, tuple[str, ...]] = {",
    ]
    for layer in LAYER_ORDER:
        names = ", ".join(f'"{n}"' for n in by[layer]) + ("," if len(by[layer]) == 1 else "")
        lines.append(f'    "{layer}": ({names}),')
    lines += [
        "}",
        "#: import cycles still present in this layout (bench/relayout.py removes them and empties"
        " this)",
        "PENDING_CYCLES: list[list[str]] = []",
        "# --- end LAYERS ---",
    ]
    return "\n".join(lines) + "\n"


def write_layer_map(text: str, layers: dict[str, str]) -> str:
    """Replace the marked block of tests/test_layout.py."""
    m = re.search(r"^# --- LAYERS .*?^# --- end LAYERS ---\n", text, re.M | re.S)
    if m is None:
        raise RelayoutError("tests/test_layout.py: no LAYERS block")
    return text[: m.start()] + layer_map_block(layers) + text[m.end() :]


# -- checks -----------------------------------------------------------------------------------
def import_cycles() -> list[list[str]]:
    """The cycles of the package's static import graph (tests/test_layout.py's own code)."""
    code = (
        "import sys; sys.path.insert(0, 'tests'); import test_layout as t; "
        "print(t.cycles(t.import_graph())); "
        "print([m for m in t.MODULES if len(t.layer_of(m)) != 1])"
    )
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    if r.returncode:
        raise RelayoutError(f"import graph: {r.stderr.strip()[-1500:]}")
    cyc, unplaced = (ast.literal_eval(x) for x in r.stdout.strip().splitlines()[-2:])
    if unplaced:
        raise RelayoutError(f"modules in no layer or in two: {unplaced}")
    return cyc


def run(cmd: list[str], what: str, check: bool = True) -> subprocess.CompletedProcess:
    """Run a command in the repository root (the copy first on the path)."""
    env = {**__import__("os").environ, "PYTHONPATH": str(ROOT)}
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=env)
    if check and r.returncode:
        raise RelayoutError(f"{what}: exit {r.returncode}\n{(r.stdout + r.stderr)[-3000:]}")
    return r


def lint_counts(ruff: str, files: list[str]) -> dict[tuple[str, str], int]:
    """``(file, rule) -> count`` of ruff's F, E9 and E501 findings."""
    import json

    r = run(
        [ruff, "check", "-q", "--select", "F,E9,E501", "--output-format", "json", *files],
        "ruff",
        check=False,
    )
    out: dict[tuple[str, str], int] = {}
    for d in json.loads(r.stdout or "[]"):
        k = (str(Path(d["filename"]).resolve().relative_to(ROOT)), d["code"])
        out[k] = out.get(k, 0) + 1
    return out


# -- main -------------------------------------------------------------------------------------
def text_files(files: list[str]) -> list[str]:
    """The files whose names and imports are rewritten."""
    out = []
    for f in files:
        if f in SKIP or f.startswith(SKIP_DIRS) or not (ROOT / f).is_file():
            continue
        if Path(f).suffix in SUFFIXES or f in EXTRA_FILES:
            out.append(f)
    return out


def apply(args: argparse.Namespace) -> int:
    """Steps 1-7."""
    files = repo_files()
    st = state(files)
    if st == "applied":
        say("already applied: nothing to do")
        return 0
    if st == "mixed":
        raise RelayoutError(
            "the tree is half moved (old modules beside the new packages); fix by hand"
        )
    moves, layers = plan(files)
    OLD_PACKAGES.clear()
    OLD_PACKAGES.update(o for o in MODULE_MOVES if mod_path(o, True) in set(files))
    say(f"step 1: {len(package_modules(files))} modules, {len(moves)} files to move")
    if args.dry_run:
        for a, b in moves:
            print(f"  {a} -> {b}")
        for name, layer in sorted(layers.items()):
            print(f"  [{layer}] {name}")
        return 0
    dirty = git("status", "--porcelain", "--untracked-files=no").strip()
    if dirty and not args.allow_dirty:
        raise RelayoutError(f"uncommitted changes (commit them, or --allow-dirty):\n{dirty}")

    ruff = str(Path(sys.executable).parent / "ruff")
    py0 = [f for f in text_files(files) if f.endswith(".py") and f != "wormsym/numeric/formulas.py"]
    baseline = {(rewrite_names(f), code): n for (f, code), n in lint_counts(ruff, py0).items()}

    # step 2: relative -> absolute
    STARTED.append(True)
    mods = package_modules(files)
    n = 0
    for name, path in mods.items():
        p = ROOT / path
        old = p.read_text()
        new = absolutize(old, name, path.endswith("__init__.py"), path)
        if new != old:
            p.write_text(new)
            n += 1
    say(f"step 2: relative imports made absolute in {n} modules")

    # step 3: the cycle fixes (old names)
    touched: set[str] = set()
    for sm in SYMBOL_MOVES:
        mods = package_modules(repo_files())
        src_path = mods[sm.src]
        touched |= set(move_symbols(sm, mods))
        src_text = (ROOT / src_path).read_text()
        reexported = bool(re.search(rf"^from {re.escape(sm.dst)} import ", src_text, re.M))
        for f in text_files(repo_files()):
            if f == mod_path(sm.dst, False):
                continue
            t = (ROOT / f).read_text()
            if sm.src not in t and sm.src.rsplit(".", 1)[1] not in t and src_path not in t:
                continue
            new = repoint_symbols(sm, src_path, f, t, reexported)
            new = follow_moved_text(sm, f, new)
            if new != t:
                (ROOT / f).write_text(new)
                touched.add(f)
        say(f"step 3: {', '.join(sm.names)}: {sm.src} -> {sm.dst} ({sm.why})")
    new_files = [
        mod_path(sm.dst, False) for sm in SYMBOL_MOVES if (ROOT / mod_path(sm.dst, False)).exists()
    ]
    git("add", "--", *new_files)

    # step 4: the moves
    tracked = set(git("ls-files").splitlines())
    for pkg, (_, doc) in PACKAGES.items():
        init = ROOT / mod_path(pkg, True)
        init.parent.mkdir(parents=True, exist_ok=True)
        if not init.exists():
            summary, _, rest = doc.partition("\n")
            init.write_text(f'"""{summary}\n\n{rest}\n"""\n' if rest else f'"""{summary}"""\n')
    files = repo_files()
    moves, layers = plan(files)
    for a, b in moves:
        (ROOT / b).parent.mkdir(parents=True, exist_ok=True)
        if (ROOT / b).exists():
            raise RelayoutError(f"{b} exists already")
        if a in tracked:
            git("mv", a, b)
        else:
            (ROOT / a).rename(ROOT / b)
            git("add", "--", b)
    for pkg in PACKAGES:
        git("add", "--", mod_path(pkg, True))
    for d in sorted({str(Path(a).parent) for a, _ in moves}, key=len, reverse=True):
        p = ROOT / d
        cache = p / "__pycache__"
        if cache.is_dir():
            for c in cache.iterdir():
                c.unlink()
            cache.rmdir()
        if p.is_dir() and not any(p.iterdir()):
            p.rmdir()
    say(f"step 4: moved {len(moves)} files into {', '.join(PACKAGES)}")

    # step 5: names everywhere
    n = 0
    files = repo_files()
    moved_from = {b: a for a, b in moves}
    for f in text_files(files):
        p = ROOT / f
        old = p.read_text()
        new = rewrite_file(f, old)
        if f in moved_from and f.endswith(".py"):
            new = fix_file_paths(new, moved_from[f], f)
        if f.endswith(".py") and new != old:
            new = wrap_long_lines(new, f)
        for path, (before, after) in DATA_LOCATORS.items():
            if f == path:
                if before not in new:
                    raise RelayoutError(f"{path}: the line {before!r} is not there")
                new = new.replace(before, after)
        if new != old:
            p.write_text(new)
            n += 1
    say(f"step 5: imports and names rewritten in {n} files")

    # step 6: API page, README, layer map
    api = ROOT / "book/api.md"
    api.write_text(regroup_api(api.read_text(), layers))
    init = ROOT / "wormsym/__init__.py"
    it = init.read_text()
    m = re.search(r"\nModules follow the paper:.*?\n\"\"\"", it, re.S)
    if m is not None:
        init.write_text(it[: m.start()] + "\n" + PACKAGE_DOC + '"""' + it[m.end() :])
    readme = ROOT / "README.md"
    readme.write_text(splice_readme(readme.read_text()))
    tl = ROOT / "tests/test_layout.py"
    tl.write_text(write_layer_map(tl.read_text(), layers))
    say(
        "step 6: book/api.md grouped by layer, README '## Layout' replaced, "
        "tests/test_layout.py's layer map written"
    )

    # step 7: tidy and check
    py = [
        f
        for f in text_files(repo_files())
        if f.endswith(".py") and f != "wormsym/numeric/formulas.py"
    ]
    run([ruff, "check", "--fix", "--select", "I", "-q", *py], "ruff isort", check=False)
    after = lint_counts(ruff, py)
    worse = {k: v for k, v in after.items() if v > baseline.get(k, 0)}
    longer = sorted(f for (f, code) in worse if code == "E501")
    worse = {k: v for k, v in worse.items() if k[1] != "E501"}
    if longer:
        say(f"step 7: lines the longer names made too long (E501), wrap by hand: {longer}")
    if worse:
        shown = run(
            [ruff, "check", "-q", "--select", "F,E9", *sorted({f for f, _ in worse})],
            "ruff",
            check=False,
        )
        raise RelayoutError(
            f"ruff finds new errors after the rewrite {worse}:\n{shown.stdout[-3000:]}"
        )
    cyc = import_cycles()
    if cyc:
        raise RelayoutError(f"import cycles remain: {cyc}")
    say("step 7: imports sorted, ruff F clean, no import cycles, every module in one layer")
    if not args.no_regenerate:
        shipped = ROOT / "wormsym/numeric/formulas.py"
        gen = run(
            [
                sys.executable,
                "-c",
                "from wormsym.export.languages import python_source as s; "
                "import sys; sys.stdout.write(s())",
            ],
            "regenerating numeric/formulas.py",
        )
        if gen.stdout != shipped.read_text():
            shipped.write_text(gen.stdout)
            say("step 7: wormsym/numeric/formulas.py regenerated (its text changed)")
        else:
            say("step 7: wormsym/numeric/formulas.py is up to date")
    if args.commit:
        git("add", "-u")
        git("add", "--", "wormsym", "tests/test_layout.py")
        git(
            "commit",
            "-q",
            "-m",
            "Layout: the package by layer (bench/relayout.py, issue 11 item 4)",
        )
        say("committed")
    say("done; re-make the editable install for the console script: pip install -e . --no-deps")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Command line."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dry-run", action="store_true", help="only print the plan")
    ap.add_argument("--check", action="store_true", help="exit 0 if applied, 1 if not")
    ap.add_argument("--allow-dirty", action="store_true", help="run on uncommitted changes")
    ap.add_argument("--no-regenerate", action="store_true", help="skip the formulas.py check")
    ap.add_argument("--commit", action="store_true", help="commit the result")
    args = ap.parse_args(argv)
    try:
        if args.check:
            st = state(repo_files())
            print(st)
            return 0 if st == "applied" else 1
        return apply(args)
    except RelayoutError as exc:
        print(f"relayout: error: {exc}", file=sys.stderr)
        if STARTED:
            print(
                "relayout: the tree is partly rewritten; back to the last commit with "
                "`git reset -q --hard HEAD && git clean -fdq wormsym`, fix, run again",
                file=sys.stderr,
            )
        return 2


if __name__ == "__main__":
    sys.exit(main())
