"""Mutation check: plant single errors in the package and confirm the fast tests catch each.

Each mutation is one small textual replacement in one package source file. It is applied to
a temporary copy of the repository (never to the working tree), and the tests named for it
are run there with this interpreter, ``PYTHONPATH=<copy>`` and ``-p no:cacheprovider``; the
script first checks that ``wormsym`` is imported from the copy (the package is installed
editable from the working tree). The generated evaluators (``wormsym/numeric/formulas.py``)
are not regenerated and their up-to-date check is not run: a symbolic mutation must be caught
by a test that checks the result itself. Usage::

    .venv/bin/python bench/mutation.py            # all mutations (0.2-5 min each on 2 shared cores)
    .venv/bin/python bench/mutation.py --list     # the table of mutations
    .venv/bin/python bench/mutation.py vertex T1-closed  # some, by id
    .venv/bin/python bench/mutation.py --head     # on the last commit, not the work tree

It prints one line per mutation (caught by which test, SURVIVED, or BROKEN where pytest
stopped for another reason than a failing test, e.g. a test file that is gone) and exits 1
if any mutation survives, is broken or no longer applies (its text is not in the source:
update the list; ``tests/test_bench.py`` checks that every one applies).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
IGNORE = shutil.ignore_patterns(
    ".git", ".venv", "_build", ".hypothesis", ".pytest_cache", ".ruff_cache", "__pycache__",
    "*.egg-info", "build",
)  # fmt: skip


@dataclass(frozen=True)
class Mutation:
    id: str
    file: str
    old: str
    new: str
    tests: tuple[str, ...]
    what: str


M = Mutation
MUTATIONS = (
    M("speed-bound-period-tight", "wormsym/optimize/bounds.py",
      "T / (2 * (1 + rho) ** 2)", "T / (2 * (1 + rho) ** 3)",
      ("tests/optimize/test_core.py::test_paper_parameters",
       "tests/optimize/test_bounds.py"),
      "over-tight period bound V_T (a factor 1/(1 + rho) too small)"),
    M("lobe-bound-tight", "wormsym/optimize/lobe_bound.py",
      "return (1 + 1e-12) * _lobe_value(", "return 0.995 * _lobe_value(",
      ("tests/optimize/test_lobe_bound.py",),
      "per-lobe speed bound 0.5 % too tight"),
    M("lobe-cells-points", "wormsym/optimize/lobe_bound.py",
      "        s1 = edges[..., 1:].reshape(N + 1, M + 1, keep * split)",
      "        s1 = edges[..., :-1].reshape(N + 1, M + 1, keep * split)",
      ("tests/optimize/test_lobe_bound.py",),
      "the per-lobe table's refined cells shrunk to their lower ends (a cover with holes)"),
    M("excursion-limit-tight", "wormsym/optimize/bounds.py",
      "return min(float(cell.max()), max_excursion(T, f_bw, f_fw, f_u))",
      "return min(0.995 * float(cell.max()), max_excursion(T, f_bw, f_fw, f_u))",
      ("tests/optimize/test_bounds.py",),
      "over-tight largest excursion with the impulse (0.5 % below its grid maximum)"),
    M("lobe-excursion-inequality-tight", "wormsym/optimize/lobe_bound.py",
      '"excursion": r.e - (r.u_a**2 + r.u_b**2) / f_u - 2 * r.C / alpha,',
      '"excursion": r.e - (r.u_a**2 + r.u_b**2) / f_u - 2.01 * r.C / alpha,',
      ("tests/optimize/test_lobe_bound.py",),
      "the per-lobe excursion inequality made 0.5 % stronger than proved"),
    M("speed-bound-swings-tight", "wormsym/optimize/bounds.py",
      "integrand = np.minimum(T, M / theta)",
      "integrand = 0.8 * np.minimum(T, M / theta)",
      ("tests/optimize/test_bounds.py",
       "tests/optimize/test_core.py::test_several_strokes_per_period_are_searched"),
      "over-tight whole-swing bound (0.8 of its Riemann sum)"),
    M("speed-bound-chain-tight-1", "wormsym/optimize/bounds.py",
      "    return y * y / 2 / T", "    return 0.99 * y * y / 2 / T",
      ("tests/optimize/test_bounds.py",),
      "the N-block speed bound 1 % too tight"),
    M("speed-bound-anisotropy-tight", "wormsym/optimize/bounds.py",
      "return beta * T * (0.5 + kappa(f_bw, f_fw, f_u) / alpha)",
      "return beta * T * (0.45 + kappa(f_bw, f_fw, f_u) / alpha)",
      ("tests/optimize/test_bounds.py",),
      "the anisotropy speed bound's constant 1/2 taken as 0.45"),
    M("speed-bound-slow-u-tight", "wormsym/optimize/bounds.py",
      "    rate = 1 / beta + 1 / f_fw\n", "    rate = 1.2 / beta + 1 / f_fw\n",
      ("tests/optimize/test_bounds.py",),
      "the slow-centre-of-mass bound with u rising 20 % slower than proved"),
    M("speed-bound-all-tight-1.5", "wormsym/optimize/bounds.py",
      "    return min(\n        speed_bound(L, f_bw, f_fw, f_u),",
      "    return 0.985 * min(\n        speed_bound(L, f_bw, f_fw, f_u),",
      ("tests/optimize",),
      "the least of the level-set bounds (speed_bound_all) 1.5 % too tight"),
    M("speed-bound-all-tight-0.5", "wormsym/optimize/bounds.py",
      "    return min(\n        speed_bound(L, f_bw, f_fw, f_u),",
      "    return 0.995 * min(\n        speed_bound(L, f_bw, f_fw, f_u),",
      ("tests/optimize",),
      "the least of the level-set bounds (speed_bound_all) 0.5 % too tight"),
    M("speed-bound-problem-tight-1.5", "wormsym/optimize/lobe_bound.py",
      "    return min(closed, speed_bound_lobes(T, L, f_bw, f_fw, f_u))",
      "    return 0.985 * min(closed, speed_bound_lobes(T, L, f_bw, f_fw, f_u))",
      ("tests/optimize",),
      "the verdicts' speed bound (Problem.bound: closed forms and per-lobe) 1.5 % too tight"),
    M("speed-bound-problem-tight-0.5", "wormsym/optimize/lobe_bound.py",
      "    return min(closed, speed_bound_lobes(T, L, f_bw, f_fw, f_u))",
      "    return 0.995 * min(closed, speed_bound_lobes(T, L, f_bw, f_fw, f_u))",
      ("tests/optimize",),
      "the verdicts' speed bound (Problem.bound: closed forms and per-lobe) 0.5 % too tight"),
    M("lobe-short-runs-free", "wormsym/optimize/lobe_bound.py",
      "    c = alpha * max(f_u * (T / grid[0]) / 2 - mu, 0.0)",
      "    c = 0.0 * alpha * max(f_u * (T / grid[0]) / 2 - mu, 0.0)",
      ("tests/optimize/test_lobe_bound.py",),
      "the per-lobe bound's runs shorter than a time cell dropped below the price f_u h/2"),
    M("lobe-cell-no-end", "wormsym/optimize/lobe_bound.py",
      "        for P in (np.minimum(p_cross, p_max), np.minimum(p_top, p_max), p_max):",
      "        for P in (np.minimum(p_cross, p_max),):",
      ("tests/optimize/test_lobe_bound.py",),
      "the per-lobe cell bound without the end of its range (wrong for negative prices)"),
    M("energy-turns-no-window-speed", "wormsym/optimize/bounds.py",
      "        return E / X - 1 + kt * turns * max(X / T - c0, 0.0) ** 2 / X",
      "        return E / X - 1 + kt * turns * max(X / T, 0.0) ** 2 / X",
      ("tests/optimize/test_bounds.py",),
      "the energy bound from the turns without the speed one window reaches at u_a = 0"),
    M("windows-split-share-large", "wormsym/optimize/bounds.py",
      "    return float(s0[keep[0]]) if len(keep) else 0.5",
      "    return 1.05 * float(s0[keep[0]]) if len(keep) else 0.5",
      ("tests/optimize/test_bounds.py::test_windows_split_share_against_an_independent_scan",),
      "the least impulse share of a stretch 5 % too large (the split bound too strong)"),
    M("windows-split-slack-each", "wormsym/optimize/bounds.py",
      "    first_misses = area(Q1 / alpha + np.maximum(cT - lo, 0.0), Q1) < reach",
      "    first_misses = area(Q1 / alpha + np.maximum(cT / 2 - lo, 0.0), Q1) < reach",
      ("tests/optimize/test_bounds.py::test_windows_split_share_against_an_independent_scan",),
      "the rise stretch given half the slack budget, not all that the fall stretch leaves"),
    M("windows-split-at-most-upper", "wormsym/optimize/bounds.py",
      "            E = edges[k]\n",
      "            E = edges[min(k + 1, n)]\n",
      ("tests/optimize/test_bounds.py",),
      "E <= L: the split bound of a cell taken at its upper end (too strong below it)"),
    M("energy-turns-head-tight", "wormsym/optimize/bounds.py",
      "    kt = (f_u + f_fw) / (f_u * (f_u - f_fw))",
      "    kt = 1.05 * (f_u + f_fw) / (f_u * (f_u - f_fw))",
      ("tests/optimize/test_bounds.py",),
      "the energy bound's area per turn 5 % too large (too strong)"),
    M("energy-turns-second-everywhere", "wormsym/optimize/bounds.py",
      "    best = least(1, 0.0, min(X_one, X_max)) if X_one > 0 else math.inf",
      "    best = least(2, 0.0, min(X_one, X_max)) if X_one > 0 else math.inf",
      ("tests/optimize/test_bounds.py",),
      "the energy bound's second turn charged below the one-window speed (too strong)"),
    M("windows-tight-0.5", "wormsym/optimize/bounds.py",
      "lead = T * beta * (f_u * f_u + f_fw * f_fw) / (4 * alpha * f_u)",
      "lead = 0.995 * T * beta * (f_u * f_u + f_fw * f_fw) / (4 * alpha * f_u)",
      ("tests/optimize/test_bounds.py",),
      "the impulse-windows bound V_W 0.5 % too tight"),
    M("windows-sign", "wormsym/optimize/bounds.py",
      "lead = T * beta * (f_u * f_u + f_fw * f_fw) / (4 * alpha * f_u)",
      "lead = T * beta * (f_u * f_u - f_fw * f_fw) / (4 * alpha * f_u)",
      ("tests/optimize/test_bounds.py",),
      "V_W's correction 1 + (f_fw/f_u)^2 with the wrong sign (below the relay gait)"),
    M("windows-one-root", "wormsym/optimize/bounds.py",
      "    return f_u * G - w + b * f_fw * T",
      "    return f_u * G - 1.05 * w + b * f_fw * T",
      ("tests/optimize/test_bounds.py",),
      "V_W's one-window case off its meeting point"),
    M("speed-bound-period-tight-0.5", "wormsym/optimize/bounds.py",
      "T / (2 * (1 + rho) ** 2)", "0.995 * T / (2 * (1 + rho) ** 2)",
      ("tests/optimize",),
      "the period bound V_T 0.5 % too tight"),
    M("speed-bound-turns-tight-0.5", "wormsym/optimize/bounds.py",
      "    return min(first, spread)",
      "    return 0.995 * min(first, spread)",
      ("tests/optimize/test_bounds.py",),
      "the turns bound 0.5 % too tight"),
    M("speed-bound-turns-case-2", "wormsym/optimize/bounds.py",
      "(b * f_u + math.sqrt(max(b * b * f_u * f_u - 4 * E * f_u, 0.0))) / 4",
      "(b * f_u - math.sqrt(max(b * b * f_u * f_u - 4 * E * f_u, 0.0))) / 4",
      ("tests/optimize/test_bounds.py",),
      "the turns bound's small-excursion case on the wrong root"),
    M("speed-bound-turns-spread", "wormsym/optimize/bounds.py",
      "(c * S + c * c - b * c + b * b / 2)", "(c * S * 1.02 + c * c - b * c + b * b / 2)",
      ("tests/optimize/test_bounds.py",),
      "the turns bound's spread of the turns 2 % too strong"),
    M("speed-bound-turns-at-most-one-side", "wormsym/optimize/bounds.py",
      "level = max(falls(lo) if lo < n else 0.0, grows(lo - 1) if lo > 0 else 0.0)",
      "level = falls(lo) if lo < n else 0.0",
      ("tests/optimize/test_bounds.py",),
      "E <= L: the cell below the crossing left out"),
    M("speed-bound-layer-tight", "wormsym/optimize/bounds.py",
      "return v_max(L, f_bw, f_fw, f_u) * (s1 +", "return 0.85 * v_max(L, f_bw, f_fw, f_u) * (s1 +",
      ("tests/optimize/test_core.py::test_several_strokes_per_period_are_searched",
       "tests/optimize/test_bounds.py"),
      "over-tight layer-cake bound V_B (15 % too small)"),
    M("vertex", "wormsym/derive/optimal.py",
      "vertex = tidy(-a1 / (2 * a2))", "vertex = tidy(-a1 / a2)",
      ("tests/derive/test_optimal.py::test_Tmin_opt_interior_vertex",
       "tests/test_design.py::test_Tmin_opt_minimises_simulated_P_u"),
      "Tmin_opt = -b/a instead of -b/(2a)"),
    M("no-Tmin-check", "wormsym/model/params.py",
      "ok = (lo < x < hi) if open_ else (lo <= x <= hi)",
      'ok = (lo < x < hi) if open_ else (lo <= x <= hi) or var == "Tmin"',
      ("tests/derive/test_bounds.py", "tests/model/test_params.py",
       "tests/export/test_exact.py::test_infeasible_gait_names_bound"),
      "check_feasible skips the Tmin bounds"),
    M("T1-closed", "wormsym/model/params.py",
      "ok = (lo < x < hi) if open_ else (lo <= x <= hi)",
      "ok = (lo < x <= hi) if open_ else (lo <= x <= hi)",
      ("tests/derive/test_bounds.py", "tests/model/test_params.py",
       "tests/export/test_exact.py::test_infeasible_gait_names_bound"),
      "off by one: T1 = T1_max (T3 = 0) accepted"),
    M("period-not-half", "wormsym/derive/gait.py",
      "linear_root(u_end.subs(T3, T / 2 - T1 - T2) - u1, T2)",
      "linear_root(u_end.subs(T3, T - T1 - T2) - u1, T2)",
      ("tests/derive/test_gait.py",),
      "T1 + T2 + T3 = T instead of T/2"),
    M("v-t4-sign", "wormsym/derive/boundary.py",
      "linear_root(v_t4.subs({H1: H_e, G_end: G_e}) + v1, I3)",
      "linear_root(v_t4.subs({H1: H_e, G_end: G_e}) - v1, I3)",
      ("tests/derive/test_boundary.py",),
      "boundary condition v(t4) = +v1 (sign flip)"),
    M("G-mid-factor", "wormsym/derive/boundary.py",
      "G_mid=sp.expand(G_m),", "G_mid=sp.expand(2 * G_m),",
      ("tests/derive/test_boundary.py",),
      "G(t2 + Tmin) off by a factor 2"),
    M("excursion-split", "wormsym/derive/excursion.py",
      "    tm = p2.start + Tmin\n", "    tm = p2.start + Tmin / 2\n",
      ("tests/derive/test_excursion.py",),
      "case 2 split at t2 + Tmin/2 in E(T)"),
    M("sigma-H", "wormsym/derive/optimal.py",
      "sH = tidy((b.H_end - f_bw * T1) / (f_u - f_bw))", "sH = tidy((b.H_end - f_bw * T1) / f_u)",
      ("tests/test_design.py::test_complete_optimal_force_exact_route",),
      "length of the f_u arc of H divided by f_u, not f_u - f_bw"),
    M("E-min-end", "wormsym/derive/optimal.py",
      "D_min = tidy(JIp.subs(p_arc, T3e - sI) - JHp.subs(p_arc, 0))",
      "D_min = tidy(JIp.subs(p_arc, T3e - sI) - JHp.subs(p_arc, T1 - sH))",
      ("tests/test_design.py::test_attainable_ends_by_simulation",),
      "E_min from the wrong placement of the f_u arc of H"),
    M("X-factor", "wormsym/derive/performance.py",
      "X = 2 * sum(", "X = sum(",
      ("tests/derive/test_performance.py::test_X_by_direct_integration",),
      "X over half a period"),
    M("dissipation-swap", "wormsym/derive/performance.py",
      "power = -(fr1 * (p.u - p.v) + fr2 * (p.u + p.v))",
      "power = -(fr1 * (p.u + p.v) + fr2 * (p.u - p.v))",
      ("tests/derive/test_performance.py::test_energy_balance",),
      "x1' and x2' swapped in the friction power"),
    M("G-last-arc", "wormsym/derive/optimal.py",
      "g4 = b.G_mid + f_u * tau2_e + f_bw * (s - Tmin - tau2_e)",
      "g4 = b.G_mid + f_u * tau2_e + f_u * (s - Tmin - tau2_e)",
      ("tests/derive/test_optimal.py::test_tau_by_direct_integration",),
      "last arc of the bang-bang G at f_u instead of f_bw"),
    M("friction-swap", "wormsym/model/modes.py",
      "return sp.Piecewise((-fw, xdot > 0), (bw, xdot < 0), (static, True))",
      "return sp.Piecewise((-bw, xdot > 0), (fw, xdot < 0), (static, True))",
      ("tests/model/test_modes.py",),
      "f_fw and f_bw swapped in the friction law"),
    M("sim-accel-swap", "wormsym/simulate/chain.py",
      "acc = (F - ff) / m if s > 0 else (F + fb) / m",
      "acc = (F - fb) / m if s > 0 else (F + fb) / m",
      ("tests/test_design.py::test_complete_optimal_force_simulated",
       "tests/simulate/test_run.py", "tests/simulate/test_exact.py",
       "tests/simulate/test_ivp.py", "tests/simulate/test_periodic.py",
       "tests/simulate/test_chain.py"),
      "simulator: forward sliding decelerated by f_bw"),
    M("sim-threshold", "wormsym/simulate/chain.py",
      "if F > ff:", "if F >= ff:",
      ("tests/simulate/test_exact.py::test_static_friction_band",),
      "simulator: a push exactly at f_fw breaks away (off by one)"),
    M("t-dmax", "wormsym/export/catalog.py",
      '("t_dmax", T1 + Tmin + T / 2,', '("t_dmax", T1 + Tmin + T,',
      ("tests/test_design.py::test_complete_optimal_force_exact_route",
       "tests/test_design.py::test_complete_optimal_force_simulated"),
      "t_dmax a full period after t_dmin"),
)  # fmt: skip


def _copy(dst: Path, head: bool) -> None:
    if not head:
        shutil.copytree(ROOT, dst, ignore=IGNORE, symlinks=True)
        return
    dst.mkdir(parents=True)
    archive = subprocess.run(["git", "archive", "HEAD"], cwd=ROOT, capture_output=True, check=True)
    subprocess.run(["tar", "-x", "-C", str(dst)], input=archive.stdout, check=True)


def run_one(m: Mutation, tmp: Path, head: bool = False) -> tuple[str, str, float]:
    """Apply ``m`` to a fresh copy and run its tests: ``(status, detail, seconds)``."""
    t0 = time.perf_counter()
    work = tmp / m.id
    _copy(work, head)
    src = work / m.file
    text = src.read_text()
    if text.count(m.old) != 1:
        return "NOT APPLIED", f"{text.count(m.old)} occurrences of the text in {m.file}", 0.0
    src.write_text(text.replace(m.old, m.new))
    env = {**os.environ, "PYTHONPATH": str(work), "PYTHONDONTWRITEBYTECODE": "1"}
    where = subprocess.run(
        [sys.executable, "-c", "import wormsym; print(wormsym.__file__)"],
        cwd=work, env=env, capture_output=True, text=True, check=True,
    ).stdout.strip()  # fmt: skip
    if not Path(where).resolve().is_relative_to(work.resolve()):
        raise RuntimeError(f"wormsym imported from {where}, not from the copy {work}")
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", "-rfE",
           "--deselect", "tests/numeric/test_formulas.py::test_generated_module_is_up_to_date",
           *m.tests]  # fmt: skip
    r = subprocess.run(cmd, cwd=work, env=env, capture_output=True, text=True)
    out = r.stdout + r.stderr
    dt = time.perf_counter() - t0
    shutil.rmtree(work, ignore_errors=True)
    if r.returncode == 0:
        return "SURVIVED", "all selected tests pass", dt
    if r.returncode != 1:  # not a failing test: a usage error, a missing file, an interrupt
        tail = out.strip().splitlines()[-1:] or ["?"]
        return "BROKEN", f"pytest exit {r.returncode}: {tail[0][:80]}", dt
    hits = re.findall(r"^(FAILED|ERROR) (\S+)(?: - (.*))?$", out, re.M)
    if hits:
        kind, node, why = hits[0]
        why = f" [{why[:70]}]" if why else ""
        return "caught", (node if kind == "FAILED" else f"{node} (error)") + why, dt
    return "caught", "a test failed", dt


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("ids", nargs="*", help="mutation ids (default: all)")
    ap.add_argument("--list", action="store_true", help="print the mutations and exit")
    ap.add_argument(
        "--head", action="store_true", help="copy the last commit (git archive), not the work tree"
    )
    args = ap.parse_args(argv)
    chosen = [m for m in MUTATIONS if not args.ids or m.id in args.ids]
    unknown = set(args.ids) - {m.id for m in MUTATIONS}
    if unknown:
        print(f"unknown mutation id(s): {', '.join(sorted(unknown))}", file=sys.stderr)
        return 2
    if args.list:
        for m in chosen:
            print(f"{m.id:18} {m.file:28} {m.what}\n{'':18} {m.old!r} -> {m.new!r}")
        return 0
    bad = 0
    with tempfile.TemporaryDirectory(prefix="wormsym-mutation-") as d:
        print(f"{len(chosen)} mutations, each on a copy under {d}", flush=True)
        for i, m in enumerate(chosen, 1):
            status, detail, dt = run_one(m, Path(d), args.head)
            bad += status != "caught"
            print(f"[{i}/{len(chosen)}] {m.id:18} {status:11} {detail}  ({dt:.0f} s)", flush=True)
    print("all mutations caught" if not bad else f"{bad} mutation(s) not caught", flush=True)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
