"""wormsym.app.book: the build log read as chapter progress (the built book: tests/test_book.py)."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_chapter_progress_lines():
    from wormsym.app.book import chapter_progress

    p = ROOT / "derivations" / "01-model.md"
    assert chapter_progress(f"{p}: Executing notebook using local CWD [mystnb]", ROOT) == (
        "executing derivations/01-model ..."
    )
    assert chapter_progress(f"{p}: Executed notebook in 12.34 seconds [mystnb]", ROOT) == (
        "derivations/01-model: executed in 12.3 s"
    )
    assert "cached" in chapter_progress(f"{p}: Using cached notebook: ID=3 [mystnb]", ROOT)
    assert chapter_progress("reading sources... [ 50%] derivations/01-model", ROOT) is None
