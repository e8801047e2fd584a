"""ARCHITECTURE.md and CONTRIBUTING.md stay true: what they name exists.

* every repository path they name in backticks exists (``tests/x.py::test_name``: the
  file defines that test), template paths with ``<...>`` and output folders excepted;
* every ``wormsym VERB`` they show is a verb of the command line, with its options;
* every dotted ``wormsym.x.y`` name is a module, or an attribute of one;
* ARCHITECTURE.md states the layer order of ``tests/test_layout.py`` (``LAYER_ORDER``).

The checks are those of ``tests/test_readme.py`` (README and the book's guide pages).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from test_readme import missing_paths, unknown_commands, unknown_names

ROOT = Path(__file__).resolve().parents[1]
GUIDES = ("ARCHITECTURE.md", "CONTRIBUTING.md")


@pytest.mark.parametrize("guide", GUIDES)
def test_named_paths_exist(guide):
    assert missing_paths((ROOT / guide).read_text()) == []


@pytest.mark.parametrize("guide", GUIDES)
def test_named_commands_are_verbs(guide):
    assert unknown_commands((ROOT / guide).read_text()) == []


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
    assert unknown_commands(text) == ["wormsym frobnicate --x 1"]
    assert unknown_names(text) == ["wormsym.model.nothing"]
