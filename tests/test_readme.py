"""The front page (README.md) and the book's guides (book/guide/*.md) stay true.

* the README is at most 200 lines, and its Quickstart block is the two command lines that
  ``.ci/run`` reads (line 2 of the first fenced block after ``## Quickstart``);
* every repository path they name (in backticks, or as a relative link) exists;
* every ``wormsym VERB`` they show is a verb of the command line, and every ``--option``
  on that line is one of the verb's options;
* every dotted ``wormsym.x.y`` name is a module, or an attribute of one;
* the README's examples are the commands' output (trimmed with ``...``);
* what the guides copy is the original: the model file shown is the built-in file, the
  TeX Live list is the README's (which ``.ci/run`` installs);
* every guide page is in the book's table of contents, and no page uses tracker wording.
"""

from __future__ import annotations

import argparse
import importlib
import json
import re
import shlex
from pathlib import Path

import pytest

from wormsym.app.cli import build_parser, main

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
GUIDE = ROOT / "book" / "guide"
PAGES = [README, *sorted(GUIDE.glob("*.md"))]
IDS = [p.relative_to(ROOT).as_posix() for p in PAGES]
#: folders the pages name as outputs (written by a command, not in the repository)
OUTPUTS = ("build/", "_build/", "/tmp/", ".venv/")
#: a repository path: under one of the tracked top-level folders, a top-level file, or a
#: chapter file
PATH = re.compile(
    r"^(?:wormsym|tests|bench|derivations|book|\.ci)/[\w./*-]+(?:::\w+)?$"
    r"|^[A-Z][A-Z_]+\.(?:md|cff)$|^(?:LICENSE|pyproject\.toml)$"
    r"|^\d\d-[\w-]+\.md$"  # a chapter, by its file name in derivations/
)
FENCE = re.compile(r"^```([^\n]*)\n(.*?)^```", re.M | re.S)


def _fenced(text: str) -> list[tuple[str, str]]:
    """``(info string, body)`` of every fenced code block."""
    return FENCE.findall(text)


def _code_spans(text: str) -> list[str]:
    """The lines of fenced code blocks, then the inline code spans (which may wrap)."""
    spans = [ln for _, body in _fenced(text) for ln in _joined(body)]
    rest = FENCE.sub("", text)
    return spans + [" ".join(s.split()) for s in re.findall(r"`([^`]+)`", rest)]


def _joined(body: str) -> list[str]:
    """A code block's lines, a line ending in a backslash joined to the next."""
    return body.replace("\\\n", " ").splitlines()


def missing_paths(text: str) -> list[str]:
    """The repository paths named in ``text`` (code or relative link) that do not exist."""
    spans = [s.split(" # ")[0] for s in _code_spans(text)]  # not a shell comment's words
    tokens = {t.strip(",;:()'\"").rstrip(".") for s in spans for t in s.split()}
    links = {u.split("#")[0] for u in re.findall(r"\]\(([^)\s]+)\)", text)}
    tokens |= {u for u in links if u and not re.match(r"^[a-z]+:", u)}
    out = []
    for tok in sorted(tokens):
        if "<" in tok or tok.startswith(OUTPUTS) or not PATH.match(tok):
            continue
        path, _, test = tok.partition("::")
        if "/" not in path and not (ROOT / path).exists():  # a chapter, named from derivations/
            path = f"derivations/{path}"
        if "*" in path:
            found = bool(list(ROOT.glob(path)))
        else:
            found = (ROOT / path).exists()
        if found and test:
            found = bool(re.search(rf"^def {test}\(", (ROOT / path).read_text(), re.M))
        if not found:
            out.append(tok)
    return out


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(sub.choices)


def _options(parser: argparse.ArgumentParser) -> set[str]:
    """The options a page may show: not the hidden ones (a removed flag, ``--method``)."""
    return {o for a in parser._actions if a.help != argparse.SUPPRESS for o in a.option_strings}


COMMAND = re.compile(r"^(?:\$ )?(?:\S*/)?wormsym (--[\w-]+|[a-z][\w-]*)(.*)$")


def unknown_commands(text: str) -> list[str]:
    """``wormsym VERB`` lines of ``text`` whose verb, or one of whose options, is unknown.

    A line counts when it starts with ``wormsym`` (after an optional ``$ `` prompt or a
    path such as ``.venv/bin/``); ``wormsym sweep VERB`` takes the options of both."""
    top = build_parser()
    verbs = _subparsers(top)
    out = []
    for line in _code_spans(text):
        m = COMMAND.match(line.strip())
        if not m:
            continue
        verb, rest = m.groups()
        if verb.startswith("--"):
            if verb not in _options(top):
                out.append(line)
            continue
        if verb not in verbs:
            out.append(line)
            continue
        known = _options(verbs[verb])
        if verb == "sweep" and (inner := re.match(r"\s*([a-z][\w-]*)", rest)):
            known |= _options(verbs.get(inner.group(1), top))
        if rest.startswith(":"):  # a message: "wormsym evaluate: warning: ..."
            continue
        bad = [o for o in re.findall(r"(?<![\w-])--[a-z][\w-]*", rest) if o not in known]
        if bad:
            out.append(f"{line} (unknown: {', '.join(bad)})")
    return out


def unknown_names(text: str) -> list[str]:
    """The dotted ``wormsym.x.y`` names of ``text`` that are neither modules nor attributes."""
    out = []
    for name in sorted(set(re.findall(r"(?<![/\w.-])wormsym(?:\.\w+)+", text))):
        parts = name.split(".")
        if parts[-1] in ("pdf", "tex", "html"):  # a file, such as _build/latex/wormsym.pdf
            continue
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


def tracker_words(text: str) -> list[str]:
    """Tracker wording a reader should not see."""
    bad = re.compile(r"\bissues?\b|\bTODO\b|\blast round\b|\bthis round\b", re.I)
    return [m.group(0) for m in bad.finditer(text)]


# -- the front page ------------------------------------------------------------------


def test_readme_is_at_most_200_lines():
    n = len(README.read_text().splitlines())
    assert n <= 200, n


def _quickstart() -> list[str]:
    """As ``.ci/run`` reads it: the first fenced block after ``## Quickstart``."""
    text = README.read_text()
    start = text.index("\n## Quickstart\n")
    return _fenced(text[start:])[0][1].splitlines()


def test_quickstart_is_two_command_lines():
    lines = _quickstart()
    assert len(lines) == 2, lines
    setup = (
        "python3 -m venv .venv && .venv/bin/pip install -q uv && "
        ".venv/bin/uv pip install -q --compile-bytecode -e '.["
    )
    assert all(ln.startswith(setup) for ln in lines), lines
    assert "wormsym book" in lines[0] and "-m pytest" in lines[1]  # .ci/run runs line 2


def _examples() -> list[tuple[list[str], list[str]]]:
    """``(argv, shown lines)`` of each console block of the README's Examples section."""
    text = README.read_text()
    start = text.index("\n## Examples\n")
    sec = text[start : text.index("\n## ", start + 1)]
    out = []
    for info, body in _fenced(sec):
        if info.strip() != "console":
            continue
        lines = body.replace("\\\n", " ").splitlines()
        assert lines[0].startswith("$ wormsym "), lines[0]
        assert not any(ln.startswith("$ ") for ln in lines[1:]), "one command per block"
        out.append((shlex.split(lines[0])[2:], lines[1:]))
    return out


def test_readme_has_five_examples():
    assert len(_examples()) == 5


def _line_matches(shown: str, line: str) -> bool:
    """A shown line is the output's line; ending in `` ...``, the start of it."""
    return line.startswith(shown[:-4]) if shown.endswith(" ...") else line == shown


def missing_runs(shown: list[str], out: list[str]) -> list[list[str]]:
    """The runs of ``shown`` (split at ``...`` lines) that are not consecutive lines of
    ``out``, each after the one before."""
    runs, run = [], []
    for ln in [*shown, "..."]:
        if ln == "...":
            runs += [run] if run else []
            run = []
        else:
            run.append(ln)
    missing, at = [], 0
    for run in runs:
        for k in range(at, len(out) - len(run) + 1):
            if all(_line_matches(s, o) for s, o in zip(run, out[k : k + len(run)], strict=True)):
                at = k + len(run)
                break
        else:
            missing.append(run)
    return missing


@pytest.mark.parametrize("argv,shown", _examples(), ids=[" ".join(a[:2]) for a, _ in _examples()])
def test_readme_example_is_the_output(argv, shown, capsys):
    """Each example's shown lines are the output's, in order; ``...`` marks a cut."""
    assert main(argv) == 0
    out = capsys.readouterr().out.splitlines()
    assert len([ln for ln in shown if ln != "..."]) >= 4, shown
    assert missing_runs(shown, out) == [], argv


def test_trimmed_output_check_can_fail():
    out = ["a 1", "b 2", "c 3", "d 4"]
    assert missing_runs(["a 1", "b 2", "...", "d 4"], out) == []
    assert missing_runs(["a ...", "...", "c 3", "d 4"], out) == []
    assert missing_runs(["a 1", "c 3"], out) == [["a 1", "c 3"]]  # a cut not marked
    assert missing_runs(["c 3", "...", "a 1"], out) == [["a 1"]]  # out of order
    assert missing_runs(["b 3"], out) == [["b 3"]]


def test_readme_performance_table_names_its_bench():
    text = README.read_text()
    start = text.index("\n## Performance\n")
    sec = text[start : text.find("\n## ", start + 1)]
    assert "bench/bench_all.py" in sec
    rows = [ln for ln in sec.splitlines() if ln.startswith("| ")]
    assert rows[0] == "| figure | measured | goal |" and len(rows) >= 8, rows


# -- every page: what it names exists -------------------------------------------------


@pytest.mark.parametrize("page", PAGES, ids=IDS)
def test_named_paths_exist(page):
    assert missing_paths(page.read_text()) == []


@pytest.mark.parametrize("page", PAGES, ids=IDS)
def test_named_commands_are_verbs(page):
    assert unknown_commands(page.read_text()) == []


@pytest.mark.parametrize("page", PAGES, ids=IDS)
def test_named_modules_exist(page):
    assert unknown_names(page.read_text()) == []


@pytest.mark.parametrize("page", PAGES, ids=IDS)
def test_no_tracker_wording(page):
    assert tracker_words(page.read_text()) == []


def test_the_checks_can_fail():
    """Positive controls: a lost path, test and link, a made-up verb, option and module."""
    text = (
        "See `bench/no_such_bench.py`, `tests/test_readme.py::test_no_such_test` and\n"
        "[the lost page](book/guide/no-such-page.md).\n\n"
        "```bash\nwormsym frobnicate --T 1\nwormsym evaluate \\\n    --no-such-flag 3\n```\n"
        "and `wormsym sweep evaluate --L 1:2:1 --bogus`, `wormsym.numeric.no_such_function`,"
        " `wormsym.no_such_module`.\nThe issue tracker.\n"
    )
    assert missing_paths(text) == [
        "bench/no_such_bench.py",
        "book/guide/no-such-page.md",
        "tests/test_readme.py::test_no_such_test",
    ]
    bad = unknown_commands(text)
    assert len(bad) == 3 and "frobnicate" in bad[0], bad
    assert "--no-such-flag" in bad[1] and "--bogus" in bad[2], bad
    assert unknown_names(text) == ["wormsym.no_such_module", "wormsym.numeric.no_such_function"]
    assert tracker_words(text) == ["issue"]
    good = "`wormsym/model/crawlers/*.toml`, `wormsym sweep evaluate --L 1:2:1 --workers 2`"
    assert missing_paths(good) == [] and unknown_commands(good) == []
    removed = "`wormsym simulate --model inchworm --method ivp`"  # replaced by --route
    assert unknown_commands(removed) == [f"{removed[1:-1]} (unknown: --method)"]


# -- the guides: what they copy is the original, and the book lists them ---------------


def test_guide_model_files_are_the_builtins_and_run(tmp_path, capsys):
    """Every model file the crawler guide shows is a built-in's file and simulates."""
    text = (GUIDE / "crawlers.md").read_text()
    shown = [body for info, body in _fenced(text) if info.strip() == "toml"]
    names = ["inchworm", "spring-pair", "capsule", "two-anchor", "smooth-anchor", "isotropic-pair"]
    assert len(shown) == len(names)
    for body, name in zip(shown, names, strict=True):
        assert body == (ROOT / "wormsym" / "model" / "crawlers" / f"{name}.toml").read_text()
        path = tmp_path / f"{name}.toml"  # the example as a user would save it
        path.write_text(body)
        links = "[[link]]" in body
        argv = ["simulate", "--model", str(path), "--json", *(["--route", "ivp"] if links else [])]
        assert main(argv) == 0, name
        rep = json.loads(capsys.readouterr().out)
        assert rep["periodic"] and rep["X"] > 0 and not rep["crossing"], name
        assert ("spring_energy_change" in rep) == links
        assert ("actuator_impulses" in rep) == ('kind = "length"' in body)
        scale = sum(map(abs, rep["actuator_work"])) + sum(rep["dissipation"])
        assert abs(rep["energy_balance_residual"]) <= 1e-8 * scale


def _apt_block(text: str) -> str:
    """The ``apt-get install ... texlive`` command with its continuation lines, as
    ``.ci/run``'s awk reads it."""
    lines = text.splitlines()
    (i,) = [
        k
        for k, ln in enumerate(lines)
        if ln.startswith("apt-get install --no-install-recommends texlive")
    ]
    block = [lines[i]]
    while block[-1].endswith("\\"):
        i += 1
        block.append(lines[i])
    return "\n".join(block)


def test_tex_live_list_is_the_readmes():
    """The building guide's TeX Live list is the README's, which ``.ci/run`` installs."""
    readme = _apt_block(README.read_text())
    assert "latexmk" in readme and "tex-gyre" in readme
    assert _apt_block((GUIDE / "building.md").read_text()) == readme
    assert "README.md" in (ROOT / ".ci" / "run").read_text()


def test_every_guide_page_is_in_the_toc():
    toc = (ROOT / "book" / "_toc.yml").read_text()
    pages = sorted(GUIDE.glob("*.md"))
    assert len(pages) >= 6
    for p in pages:
        assert f"- file: book/guide/{p.stem}\n" in toc, p.name
    assert toc.index("caption: Using wormsym") < toc.index("caption: Reference")


def test_guide_pages_are_plain_markdown():
    """No code cells (nothing to execute at build time) and no notebook header."""
    for p in sorted(GUIDE.glob("*.md")):
        text = p.read_text()
        assert text.startswith("# "), p.name
        assert "{code-cell}" not in text and not text.startswith("---"), p.name
        # dollarmath is on: a bare dollar would start a formula
        assert "$" not in FENCE.sub("", text), p.name


def test_readme_speed_gaps_are_the_committed_table():
    """The README's range of speed gaps is that of ``bench/speed_gaps.csv``, and its largest
    gap to the closed-form bounds alone that of ``bench/lobe_bound.csv``."""
    import csv

    text = " ".join(README.read_text().split())
    m = re.search(
        r"\): ([0-9.]+)-([0-9.]+) % below the verdicts' bound \(the per-lobe bound included; "
        r"the closed-form bounds alone: up to ([0-9.]+) %",
        text,
    )
    assert m, "the README states the speed gaps"
    with (ROOT / "bench" / "speed_gaps.csv").open() as f:
        rows = [r for r in csv.DictReader(f) if r["gap"]]
    gaps = [float(r["gap"]) for r in rows]
    assert float(m.group(1)) == round(100 * min(gaps), 1)
    assert float(m.group(2)) == round(100 * max(gaps), 1)
    with (ROOT / "bench" / "lobe_bound.csv").open() as f:
        lob = [float(r["gap"]) for r in csv.DictReader(f)]
    assert float(m.group(3)) == round(100 * max(lob), 1)


@pytest.mark.slow
def test_readme_cost_table_is_a_live_computation():
    """The README's table of the three costs at the paper's constants (L = 10, 28, 45) is
    what ``wormsym.optimize.study.cost_table`` computes now (the searches are bounded by
    counts, so the same on every machine); chapter 10 computes the same table in a cell."""
    from wormsym.optimize import study
    from wormsym.paper.reproduce import PAPER

    table = study.cost_table_markdown(study.cost_table(PAPER))
    assert table in README.read_text(), table


def test_readme_gap_map_is_the_committed_table():
    """The README's largest gaps across friction ratios are ``bench/gap_map.csv``'s
    (``wormsym.optimize.study.gap_map_summary``)."""
    from wormsym.optimize import study

    text = " ".join(README.read_text().split())
    m = re.search(
        r"the largest speed gap is ([0-9.]+) % at f_fw/f_bw = 0.1, ([0-9.]+) % at 0.5, "
        r"([0-9.]+) % at 0.9 and ([0-9.]+) % at 0.99; energy is at the floor within the "
        r"relay's reach and up to ([0-9.]+) % above its bound beyond",
        text,
    )
    assert m, "the README states the gap map"
    summary = study.gap_map_summary(study.read_gap_map(ROOT / "bench" / "gap_map.csv"))
    speed = {r[0]: r[3] for r in summary if r[1] == "speed"}
    assert [m.group(k) for k in range(1, 5)] == [speed[x] for x in ("0.1", "0.5", "0.9", "0.99")]
    energy = max(float(r[3]) for r in summary if r[1] == "energy")
    assert float(m.group(5)) == energy
