"""The bench scripts' own tables stay in step with the code they measure."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _load(name: str):
    spec = importlib.util.spec_from_file_location(f"bench_{name}", ROOT / "bench" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[f"bench_{name}"] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


def test_every_planted_mutation_still_applies():
    """``bench/mutation.py`` plants each error by a textual replacement; a mutation whose
    text is no longer in its file would plant nothing (four once went stale that way)."""
    mutation = _load("mutation")
    stale = [m.id for m in mutation.MUTATIONS if m.old not in (ROOT / m.file).read_text()]
    assert not stale, f"mutations whose text is gone from their file: {stale}"
    ids = [m.id for m in mutation.MUTATIONS]
    assert len(ids) == len(set(ids))
    for m in mutation.MUTATIONS:
        assert m.old != m.new and all((ROOT / t.split("::")[0]).exists() for t in m.tests), m.id
