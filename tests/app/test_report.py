"""``wormsym derive``'s report: every derivation step, and its progress lines."""

import io
import sys

from wormsym.app import cli, report


def test_derivation_report_names_each_step():
    seen = []
    text = report.derivation_report(progress=seen.append)
    n = len(report.STEPS)
    assert seen[:n] == [f"[{k}/{n}] {what}" for k, (what, _) in enumerate(report.STEPS, 1)]
    assert seen[n:] == [
        "the equation register (printed vs derived)",
        "extensions (beyond the paper)",
    ]
    for section, _ in report.derived_results():
        assert section in text
    assert "Extensions (beyond the paper" in text
    for label in ("ext:X_unequal", "ext:wave3_X", "ext:wave3_E1"):
        assert f"  {label}: " in text


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_derive_shows_progress_on_a_terminal_only(monkeypatch, capsys):
    def fake(latex=False, progress=None):
        if progress:
            progress("[1/9] a step")
        return "the report"

    monkeypatch.setattr(report, "derivation_report", fake)
    assert cli.main(["derive"]) == 0  # captured stdout is not a terminal: no progress
    out = capsys.readouterr()
    assert out.out == "the report\n" and out.err == ""
    monkeypatch.setattr(sys, "stdout", _Tty())
    assert cli.main(["derive"]) == 0
    assert capsys.readouterr().err == "wormsym derive: [1/9] a step\n"
