"""The equation register: complete, and every recorded status backed by a check."""

import re
from pathlib import Path

import pytest

from wormsym import register

ROOT = Path(__file__).resolve().parent.parent


def test_labels_match_paper_source():
    paper = register.find_paper()
    if paper is None or not paper.exists():
        pytest.skip("paper source not found (set WORMSYM_PAPER)")
    assert register.paper_labels(paper.read_text()) == register.PAPER_LABELS


def test_every_label_has_one_entry():
    labels = [e.label for e in register.entries()]
    assert len(labels) == len(set(labels))
    assert set(register.PAPER_LABELS) <= set(labels)
    extra = set(labels) - set(register.PAPER_LABELS)
    assert all(x.startswith("unlabelled:") for x in extra)


@pytest.mark.parametrize("entry", register.entries(), ids=lambda e: e.label)
def test_entry_status_is_backed(entry):
    assert entry.status in register.STATUSES
    for c in entry.comparisons:
        assert c.equal == c.expect_equal, (c.what, c.difference)
    if entry.status == "agrees":
        assert all(c.expect_equal for c in entry.comparisons)
        assert entry.comparisons or entry.evidence
    if entry.status == "erratum":
        assert entry.note and entry.evidence
        assert (
            entry.comparisons == ()
            or not all(c.expect_equal for c in entry.comparisons)
            or entry.label in {"eqn_cases_d", "eqn_G_ham"}
        )
    if entry.evidence:
        path, _, name = entry.evidence.partition("::")
        text = (ROOT / path).read_text()
        assert re.search(rf"^def {name}\(", text, re.M), entry.evidence


def test_register_table_lists_every_entry():
    tab = register.table()
    for e in register.entries():
        assert e.label in tab
