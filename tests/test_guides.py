"""ARCHITECTURE.md and CONTRIBUTING.md stay true: what they name exists.

* every repository path they name in backticks exists (``tests/x.py::test_name``: the
  file defines that test), template paths with ``<...>`` and output folders excepted;
* every ``wormsym VERB`` they show is a verb of the command line (``build_parser``);
* every dotted ``wormsym.x.y`` name is a module, or an attribute of one;
* ARCHITECTURE.md states the layer order of ``tests/test_layout.py`` (``LAYER_ORDER``).
"""

from __future__ import annotations

import importlib
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
GUIDES = ("ARCHITECTURE.md", "CONTRIBUTING.md")
#: folders a guide names as outputs (written by a command, not in the repository)
OUTPUTS = ("build/", "/tmp/", "_build/")
PATH = re.compile(r"^(?:wormsym|tests|bench|derivations|book)/[\w./-]+(?:::\w+)?$|^[\w-]+\.md$")


def _code_spans(text: str) -> list[str]:
    """Inline code spans and the lines of fenced code blocks."""
    spans = []
    fenced = re.findall(r"^```[^\n]*\n(.*?)^```", text, re.M | re.S)
    for block in fenced:
        spans += block.splitlines()
    rest = re.sub(r"^```[^\n]*\n.*?^```", "", text, flags=re.M | re.S)
    spans += re.findall(r"`([^`\n]+)`", rest)
    return spans


def _tokens(spans: list[str]) -> list[str]:
    return [t.strip(",;:()") for s in spans for t in s.split()]


def missing_paths(text: str) -> list[str]:
    """The repository paths named in ``text`` that do not exist."""
    out = []
    for tok in sorted(set(_tokens(_code_spans(text)))):
        tok = tok.rstrip(".")
        if "<" in tok or tok.startswith(OUTPUTS) or not PATH.match(tok):
            continue
        path, _, test = tok.partition("::")
        p = ROOT / path
        if "/" not in path and not p.exists():  # a chapter, named from derivations/
            p = ROOT / "derivations" / path
        if not p.exists():
            out.append(tok)
        elif test and not re.search(rf"^def {test}\(", p.read_text(), re.M):
            out.append(tok)
    return out


def _verbs() -> set[str]:
    import argparse

    from wormsym.app.cli import build_parser

    (sub,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    return set(sub.choices)


def unknown_verbs(text: str, verbs: set[str]) -> list[str]:
    """The ``wormsym VERB`` of ``text`` whose VERB is not a command-line verb."""
    command = re.compile(r"^(?:\S*/)?wormsym ([a-z][\w-]*|--\w+)")
    found = {m.group(1) for s in _code_spans(text) if (m := command.match(s.strip()))}
    return sorted(v for v in found if v not in verbs and v not in ("--version", "--help"))


def unknown_names(text: str) -> list[str]:
    """The dotted ``wormsym.x.y`` names of ``text`` that are neither modules nor attributes."""
    out = []
    for name in sorted(set(re.findall(r"\bwormsym(?:\.\w+)+", text))):
        parts = name.split(".")
        if any(p.isupper() and len(p) > 1 for p in parts[1:]):  # a placeholder: NAME
            continue
        for k in range(len(parts), 0, -1):
            try:
                obj = importlib.import_module(".".join(parts[:k]))
            except ImportError:
                continue
            for attr in parts[k:]:
                obj = getattr(obj, attr, None)
            if obj is None:
                out.append(name)
            break
        else:
            out.append(name)
    return out


@pytest.mark.parametrize("guide", GUIDES)
def test_named_paths_exist(guide):
    assert missing_paths((ROOT / guide).read_text()) == []


@pytest.mark.parametrize("guide", GUIDES)
def test_named_commands_are_verbs(guide):
    assert unknown_verbs((ROOT / guide).read_text(), _verbs()) == []


@pytest.mark.parametrize("guide", GUIDES)
def test_named_modules_exist(guide):
    assert unknown_names((ROOT / guide).read_text()) == []


def test_architecture_states_the_layer_order():
    from test_layout import LAYER_ORDER

    text = (ROOT / "ARCHITECTURE.md").read_text()
    shown = " -> ".join(" / ".join(g) for g in LAYER_ORDER if g not in (("root",), ("entry",)))
    assert shown in text


def test_the_checks_can_fail():
    """Positive controls: a lost path, a lost test, a made-up verb and module are found."""
    text = (
        "`wormsym/model/nothing.py`, `tests/test_layout.py::test_no_such_test`, "
        "`tests/test_layout.py::test_no_import_cycles`, `wormsym/<layer>/<module>.py`\n"
        "```\nwormsym frobnicate --x 1\nwormsym evaluate --json\n```\n"
        "wormsym.model.nothing and wormsym.model.crawler.Block and wormsym.numeric.NAME"
    )
    lost = ["tests/test_layout.py::test_no_such_test", "wormsym/model/nothing.py"]
    assert missing_paths(text) == lost
    assert unknown_verbs(text, {"evaluate"}) == ["frobnicate"]
    assert unknown_names(text) == ["wormsym.model.nothing"]
