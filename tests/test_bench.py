"""The bench scripts' own tables stay in step with the code they measure and read."""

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


def test_the_benches_table_writer_is_what_the_chapters_read(tmp_path):
    """``bench/csv_table.py`` writes what :func:`wormsym.optimize.study.read_gap_map` reads
    back, row for row (an empty cell reads as nan)."""
    from wormsym.optimize import study

    p = tmp_path / "map.csv"
    cols = ["ratio", "problem", "excursion", "L", "value", "bound", "gap", "status", "seconds"]
    rows = [[0.5, "speed", "equal", 10.0, 2.0, 2.5, 0.2, "best_found", 1.0],
            [0.5, "energy", "equal", 63.5, "", "", "", "none: no gait, proved", 0.1]]  # fmt: skip
    _load("csv_table").write_table(p, cols, rows)
    assert p.read_text().splitlines()[0] == ",".join(cols)
    got = study.read_gap_map(p)
    assert [(r.ratio, r.problem, r.L, r.value, r.bound) for r in got[:1]] == [
        (0.5, "speed", 10.0, 2.0, 2.5)
    ]
    assert len(got) == 2 and got[1].value != got[1].value
