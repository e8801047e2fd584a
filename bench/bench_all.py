"""Every speed figure of the project with its goal beside it, in one run.

1. cold start of the light verbs (``bench_startup``): median of whole processes, < 0.3 s;
2. error-bounded ``numeric.P_u`` vs hand-written numpy on 10^6 points (``bench_numeric``),
   <= 2x, on the (T1, Tmin) grid and on the one-parameter sweep (``Tmin``, the others scalars);
3. ``wormsym simulate --model FILE --periods 1 --json`` on the 10-block model of
   ``bench_crawler`` (9 actuators x 10^4 segments written as fractions), the default
   (float event) route: wall seconds of the whole command, median of 3, < 3 s;
4. ``wormsym derive``: CPU seconds of one whole process, < 10 s;
5. ``wormsym reproduce``: CPU seconds of one whole process (no slower than 7 s);
6. ``wormsym optimize`` at the paper's constants, energy and speed, both variants, at every
   ``L = 2.5, 5, ..., 60`` (96 runs each of ``--fast`` and full):
   the slowest whole command with ``--fast`` (< 5 s) and without (< 60 s);
7. with ``--suite``: ``pytest -m "not slow"`` (on 2 processes, ``-n 2``, when pytest-xdist
   is installed), wall and CPU seconds and the test count, < 90 s (minutes on a loaded
   machine: off by default);
8. with ``--quickstart``: the README's Quickstart line 1 (a new virtual environment, uv,
   ``wormsym book``) on a clean clone of the last commit, wall seconds, < 3 min;
9. with ``--ci``: ``.ci/run`` on a clean clone of the last commit (the README's test
   command and ruff; the Debian tools as this machine has them), wall seconds of the whole
   run and of the tests, <= 8 min.

The clones get ``../shared`` beside them when the repository has one (the paper's source),
and uv an empty cache (``UV_CACHE_DIR``), as on a fresh machine.

The README's performance table is printed at the end (``--table``: only the table) so
that its numbers come from here. On a shared machine every figure moves with the load:
say so beside them.

Run: python bench/bench_all.py [--suite] [--quickstart] [--ci] [--table]
"""

from __future__ import annotations

import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

import bench_crawler  # noqa: E402
import bench_numeric  # noqa: E402
import bench_startup  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def _child_cpu(cmd: list[str], **kw) -> tuple[float, float, subprocess.CompletedProcess]:
    """``(wall s, CPU s of the children, result)`` of one command."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, env=bench_startup._env(), **kw)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, r


def _clone(tmp: str) -> Path:
    """A clean clone of the last commit in ``tmp/main`` (with ``../shared`` if there is one)."""
    dest = Path(tmp) / "main"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(dest)], check=True)
    shared = ROOT.parent / "shared"
    if shared.exists():
        (Path(tmp) / "shared").symlink_to(shared.resolve())
    return dest


def quickstart_line(n: int) -> str:
    """Line ``n`` (1 or 2) of the README's Quickstart block (as ``.ci/run`` reads it)."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    block = text.split("## Quickstart", 1)[1].split("```", 2)[1]
    return block.splitlines()[n]


def _fresh_env(tmp: str) -> dict[str, str]:
    """The environment of a fresh machine's install: uv's cache empty (pip keeps none here)."""
    return {**os.environ, "UV_CACHE_DIR": str(Path(tmp) / "uv-cache")}


def _fmt_min(secs: float) -> str:
    return f"{int(secs // 60)} min {secs % 60:04.1f} s"


def quickstart_figure() -> tuple[str, str, str]:
    """The Quickstart's first line on a clean clone: wall time of the whole line."""
    with tempfile.TemporaryDirectory() as tmp:
        repo = _clone(tmp)
        t = time.perf_counter()
        r = subprocess.run(["bash", "-c", quickstart_line(1)], cwd=repo, capture_output=True,
                           text=True, env=_fresh_env(tmp))  # fmt: skip
        wall = time.perf_counter() - t
    assert r.returncode == 0, r.stderr[-3000:]
    return ("Quickstart line 1 (venv, uv, wormsym book) on a clean clone", _fmt_min(wall),
            "< 3 min")  # fmt: skip


def ci_figures() -> list[tuple[str, str, str]]:
    """``.ci/run`` on a clean clone: the whole run and the tests' own time."""
    with tempfile.TemporaryDirectory() as tmp:
        repo = _clone(tmp)
        t = time.perf_counter()
        r = subprocess.run(["bash", ".ci/run"], cwd=repo, capture_output=True, text=True,
                           env=_fresh_env(tmp))  # fmt: skip
        wall = time.perf_counter() - t
    assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]
    m = re.search(r"(\d+) passed.* in ([\d.]+)s", r.stdout)
    tests = f"{m.group(1)} tests in {_fmt_min(float(m.group(2)))}" if m else "?"
    return [(".ci/run on a clean clone (uv, the whole suite on 2 processes, ruff)",
             f"{_fmt_min(wall)} ({tests})", "<= 8 min")]  # fmt: skip


def figures(
    suite: bool = False, quickstart: bool = False, ci: bool = False
) -> list[tuple[str, str, str]]:
    """``[(figure, measured, goal), ...]``."""
    out = []
    for label, t, goal in bench_startup.rows(7):
        out.append((f"cold start: {label}", f"{t:.3f} s", f"< {goal:.1f} s" if goal else ""))
    t_gen, t_hand = bench_numeric.pu_ratio()
    out.append(
        (
            "error-bounded P_u (1e-10 or exact) / hand numpy, 10^6 points",
            f"{t_gen / t_hand:.2f}x ({t_gen * 1e3:.0f} / {t_hand * 1e3:.0f} ms)",
            "<= 2x",
        )
    )
    t_gen, t_hand = bench_numeric.pu_ratio(kw=bench_numeric.pu_sweep())
    out.append(
        (
            "the same, sweep of Tmin over 10^6 points (others scalars)",
            f"{t_gen / t_hand:.2f}x ({t_gen * 1e3:.0f} / {t_hand * 1e3:.0f} ms)",
            "<= 2x",
        )
    )
    with tempfile.TemporaryDirectory() as tmp:
        model = os.path.join(tmp, "big-10.toml")
        Path(model).write_text(bench_crawler.model_text(10_000), encoding="utf-8")
        cmd = [sys.executable, "-m", "wormsym", "simulate", "--model", model, "--periods", "1"]
        runs = [_child_cpu([*cmd, "--json"]) for _ in range(3)]
    assert all(r.returncode == 0 for _, _, r in runs), runs[0][2].stderr
    walls = sorted(w for w, _, _ in runs)
    out.append(
        (
            "simulate --model (10 blocks, 9 x 10^4 segments), default route",
            f"{walls[1]:.2f} s wall (CPU {sorted(c for _, c, _ in runs)[1]:.2f} s)",
            "< 3 s",
        )
    )
    wall, cpu, r = _child_cpu([sys.executable, "-m", "wormsym", "derive"])
    assert r.returncode == 0, r.stderr
    out.append(("wormsym derive", f"{cpu:.1f} s CPU ({wall:.1f} s wall)", "< 10 s"))
    with tempfile.TemporaryDirectory() as tmp:
        out_dir = os.path.join(tmp, "reproduce")
        wall, cpu, r = _child_cpu([sys.executable, "-m", "wormsym", "reproduce", "--out", out_dir])
    assert r.returncode == 0, r.stderr
    out.append(("wormsym reproduce", f"{cpu:.1f} s CPU ({wall:.1f} s wall)", "<= 7 s"))
    paper = ["--T", "10", "--f-bw", "1", "--f-fw", "1/10", "--f-u", "5", "--quiet", "--json"]
    points = [f"{2.5 * k:g}" for k in range(1, 25)]  # L = 2.5, 5, ..., 60
    for mode, flags, goal in (("--fast", ["--fast"], "< 5 s"), ("full", [], "< 60 s")):
        walls = {}
        for pb in ("energy", "speed"):
            for exc in ("equal", "at-most"):
                for L in points:
                    cmd = [sys.executable, "-m", "wormsym", "optimize", "--problem", pb]
                    cmd += ["--excursion", exc, "--L", L]
                    wall, _, r = _child_cpu([*cmd, *paper, *flags])
                    assert r.returncode == 0, r.stderr
                    walls[pb, exc, L] = wall
        (pb, exc, L), worst = max(walls.items(), key=lambda kv: kv[1])
        out.append(
            (
                f"optimize {mode}: slowest at the paper's constants, L = 2.5, 5, ..., 60, "
                "both problems and variants",
                f"{worst:.1f} s wall ({pb}, E {'=' if exc == 'equal' else '<='} L, L = {L})",
                goal,
            )
        )
    if suite:
        cmd = [sys.executable, "-m", "pytest", "-q", "-m", "not slow", "-p", "no:cacheprovider"]
        import importlib.util

        if importlib.util.find_spec("xdist"):
            cmd += ["-n", "2"]
        wall, cpu, r = _child_cpu(cmd, cwd=ROOT)
        m = re.search(r"(\d+) passed", r.stdout)
        n = m.group(1) if m else "?"
        failed = re.search(r"(\d+) failed", r.stdout)
        what = f"{n} tests" + (f", {failed.group(1)} FAILED" if failed else "")
        out.append(
            (
                f'pytest {"-n 2 " if "-n" in cmd else ""}-m "not slow" ({what})',
                f"{wall:.0f} s wall, {cpu:.0f} s CPU",
                "< 90 s",
            )
        )
    if quickstart:
        out.append(quickstart_figure())
    if ci:
        out += ci_figures()
    return out


def table(rows: list[tuple[str, str, str]]) -> str:
    """The README's performance table (Markdown)."""
    lines = ["| figure | measured | goal |", "|---|---|---|"]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    return "\n".join(lines)


def main() -> None:
    rows = figures(
        suite="--suite" in sys.argv,
        quickstart="--quickstart" in sys.argv,
        ci="--ci" in sys.argv,
    )
    if "--table" not in sys.argv:
        for a, b, c in rows:
            print(f"{a:48s} {b:34s} {c}")
        print()
    print(table(rows))


if __name__ == "__main__":
    main()
