"""``wormsym derive``'s report: every derivation step, and its progress lines."""

import json

from wormsym.app import cli
from wormsym.verbs import report


def test_derivation_report_names_each_step():
    seen = []
    text = report.derivation_report(progress=seen.append)
    steps = [what for what, _ in report.STEPS] + [
        "the equation register (printed vs derived)",
        "extensions (beyond the paper)",
    ]
    n = len(steps)
    assert seen == [f"[{k}/{n}] {what}" for k, what in enumerate(steps, 1)]
    for section, _ in report.derived_results():
        assert section in text
    assert "Extensions (beyond the paper" in text
    for label in ("ext:X_unequal", "ext:wave3_X", "ext:wave3_E1"):
        assert f"  {label}: " in text


def test_derive_shows_progress_on_stderr_unless_quiet(monkeypatch, capsys):
    def fake(latex=False, progress=None):
        if progress:
            progress("[1/11] a step")
        return "the report"

    monkeypatch.setattr(report, "derivation_report", fake)
    assert cli.main(["derive"]) == 0  # stdout a file or a pipe: progress all the same
    out = capsys.readouterr()
    assert out.out == "the report\n" and out.err == "wormsym derive: [1/11] a step\n"
    assert cli.main(["derive", "--quiet"]) == 0
    out = capsys.readouterr()
    assert out.out == "the report\n" and out.err == ""


def test_derive_json_has_progress_too_and_quiet_silences_it(monkeypatch, capsys):
    def fake(progress=None):
        if progress:
            progress("[1/11] a step")
        return {"results": {}, "register": [], "register_counts": {}, "extensions": []}

    monkeypatch.setattr(report, "derivation_data", fake)
    assert cli.main(["derive", "--json"]) == 0
    out = capsys.readouterr()
    assert json.loads(out.out) == fake() and out.err == "wormsym derive: [1/11] a step\n"
    assert cli.main(["derive", "--json", "--quiet"]) == 0
    assert capsys.readouterr().err == ""
