"""A second, independent method where wormsym's speed gap is largest (issue 17, item 5).

Usage: ``PYTHONPATH=$PWD nice -n 10 .venv/bin/python bench/bench_second_method.py
[--L 15,20,30] [--N 40] [--random 6] [--out bench/second_method_table.md]``

CasADi/IPOPT direct transcription (:func:`wormsym.peers.casadi_worm.solve`: ``N`` intervals
of constant force, implicit Euler, Stewart-Trinkle friction with relaxed complementarity
``eps = 1e-3 -> 1e-9``), ``E = L``, at the paper's constants. Starts:

* structural: wormsym's returned gait (``optimize``, full mode) resampled onto the grid (the
  force averaged over each interval, velocities and ``d`` from its exact orbit), for its
  stroke count ``m``; the best ``m - 1`` and ``m + 1`` stroke gaits (equal strokes, period
  ``T/m'`` tiled, where ``kappa (T/m')^2/4 >= L``; where ``m + 1`` equal strokes cannot reach
  ``L``, one long stroke reaching ``L`` and ``m`` short ones, which IPOPT must make fit);
  and two noisy copies of the returned gait;
* random (the peer's random guesses, seeds ``0 .. --random - 1``).

Every converged solution's force is simulated EXACTLY (wormsym's event simulator, the periodic
orbit of the velocities: its own ``V``, ``E`` and ``d`` drift). The transcription is periodic
in ``d`` on its grid, not exactly, so each force is also projected (smallest change of the
``N`` interval forces, Gauss-Newton on the exact simulator, ``|f| <= f_u`` kept) onto the
exact constraints ``d`` drift ``= 0`` and ``E = L``; only projected forces (``|E - L| <= 1e-6
L``, drift ``<= 1e-9``) are compared with wormsym's gait. Nothing may beat the proved bound
(checked at each force's own exact ``E``).
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

import numpy as np

from wormsym.model.params import Constants
from wormsym.optimize import bounds, optimize
from wormsym.optimize.core import _single, stroke_counts, tile
from wormsym.optimize.problem import Gait, Problem
from wormsym.peers.casadi_worm import InitialGuess, solve
from wormsym.simulate import PiecewiseConstant, periodic_orbit, simulate
from wormsym.simulate.result import summary

PT = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0)
FR = (PT["f_fw"], PT["f_bw"])
REL_E = 1e-6  # |E - L| <= REL_E L to compare with wormsym's gait
DRIFT = 1e-9  # |d drift| <= DRIFT max(1, E)


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


# -- exact evaluation ------------------------------------------------------------------------
def grid_force(forces: np.ndarray, T: float) -> PiecewiseConstant:
    br = tuple(np.linspace(0.0, T, len(forces) + 1))
    return PiecewiseConstant(br, tuple(float(x) for x in forces), periodic=True)


def exact(forces: np.ndarray, T: float, guess=(0.0, 0.0)) -> dict | None:
    """The grid force simulated exactly on its velocity-periodic orbit: V, E, drift, w0."""
    try:
        orb = periodic_orbit(FR, grid_force(forces, T), guess=tuple(float(x) for x in guess))
    except RuntimeError:
        return None
    s = summary(orb.result, T)
    return dict(V=s["V"], E=s["E"], drift=orb.d_drift, w0=orb.velocities, res=orb.residual)


def project(forces: np.ndarray, L: float, T: float, f_u: float, guess):
    """A nearby grid force with exact drift 0 and E = L (|f| <= f_u), and its evaluation.

    Gauss-Newton with min-norm steps first; where E is a max over several strokes (not
    smooth) and that stalls, a root in the amplitude of the unsaturated entries (brentq on
    E - L) with the drift removed at each amplitude (chord steps along its gradient).
    """
    ev, x = _project_gn(forces, L, T, f_u, guess)
    if admissible(ev, L):
        return ev, x
    ev2, x2 = _project_amplitude(forces, L, T, f_u, guess)
    return (ev2, x2) if admissible(ev2, L) or ev is None else (ev, x)


def _project_amplitude(forces, L, T, f_u, guess):
    from scipy.optimize import brentq

    x0 = np.clip(np.array(forces, dtype=float), -f_u, f_u)
    e0 = exact(x0, T, guess)
    if e0 is None:
        return None, x0
    free = np.abs(x0) < f_u - 1e-9
    u = np.where(free, x0, 0.0)
    h = 1e-7

    def grad(x, e):
        g = np.zeros(len(x))
        for k in np.flatnonzero(free):
            xp = x.copy()
            xp[k] += h if x[k] < f_u - 2 * h else -h
            ep = exact(xp, T, e["w0"])
            if ep is None:
                return None
            g[k] = (ep["drift"] - e["drift"]) / (xp[k] - x[k])
        return g

    g = grad(x0, e0)
    if g is None or not g @ g > 0:
        return e0, x0
    memo = {}

    def at(sc):
        x = np.clip(x0 + sc * u, -f_u, f_u)
        e = exact(x, T, e0["w0"])
        gg = g
        for i in range(12):
            if e is None:
                break
            if abs(e["drift"]) <= 0.1 * DRIFT * max(1.0, e["E"]):
                break
            if i == 6:
                gg = grad(x, e)  # a fresh chord
                if gg is None or not gg @ gg > 0:
                    break
            x = np.clip(x - gg * e["drift"] / (gg @ gg), -f_u, f_u)
            e = exact(x, T, e["w0"])
        memo[sc] = (e, x)
        return np.nan if e is None else e["E"] - L

    F0 = at(0.0)
    if not np.isfinite(F0):
        return e0, x0
    lo, flo = 0.0, F0
    hi = None
    for sgn in (-np.sign(F0), np.sign(F0)):
        for sc in (0.005, 0.01, 0.02, 0.04, 0.08, 0.16, 0.32):
            Fs = at(sgn * sc)
            if np.isfinite(Fs) and np.sign(Fs) != np.sign(flo):
                hi = sgn * sc
                break
        if hi is not None:
            break
    if hi is None:
        return memo[0.0]
    try:
        sc = brentq(at, lo, hi, xtol=1e-15, rtol=1e-15, maxiter=80)
    except ValueError:
        return memo[0.0]
    at(sc)
    return memo[sc]


def _project_gn(forces: np.ndarray, L: float, T: float, f_u: float, guess, iters: int = 10):
    """Gauss-Newton, min-norm steps, towards exact drift 0 and E = L."""
    x = np.clip(np.array(forces, dtype=float), -f_u, f_u)
    ev = exact(x, T, guess)
    if ev is None:
        return None, x
    J = None
    h = 1e-7

    def resid(e):
        return np.array([e["drift"], e["E"] - L])

    for _ in range(iters):
        r = resid(ev)
        if abs(r[0]) <= 0.1 * DRIFT * max(1.0, ev["E"]) and abs(r[1]) <= 1e-11 * L:
            return ev, x
        if J is None:
            J = np.zeros((2, len(x)))
            for k in range(len(x)):
                xp = x.copy()
                hk = -h if x[k] > f_u - 2 * h else h
                xp[k] += hk
                ep = exact(xp, T, ev["w0"])
                if ep is None:
                    return None, x
                J[:, k] = (resid(ep) - r) / hk
        free = np.ones(len(x), bool)
        for _pass in range(3):  # saturated entries pushed outward are held
            Jf = J[:, free]
            step = np.zeros(len(x))
            step[free] = -np.linalg.lstsq(Jf, r, rcond=None)[0]
            out = ((x >= f_u - 1e-12) & (step > 0)) | ((x <= -f_u + 1e-12) & (step < 0))
            if not np.any(out & free):
                break
            free &= ~out
        accepted = False
        for a in (1.0, 0.5, 0.25, 0.125):
            xn = np.clip(x + a * step, -f_u, f_u)
            en = exact(xn, T, ev["w0"])
            if en is not None and np.linalg.norm(resid(en)) < np.linalg.norm(r):
                accepted = True
                break
        if not accepted:
            if J is not None:
                J = None  # retry once with a fresh Jacobian
                continue
            return ev, x
        ratio = np.linalg.norm(resid(en)) / np.linalg.norm(r)
        x, ev = xn, en
        if ratio > 0.3:
            J = None
    return ev, x


def admissible(ev: dict | None, L: float) -> bool:
    return (
        ev is not None
        and abs(ev["E"] - L) <= REL_E * L
        and abs(ev["drift"]) <= DRIFT * max(1.0, ev["E"])
    )


def beats_bound(ev: dict | None) -> bool:
    """V above the proved bound at the force's own exact E (only d-periodic forces count)."""
    if ev is None or abs(ev["drift"]) > DRIFT * max(1.0, ev["E"]):
        return False
    b = bounds.speed_bound_all(PT["T"], ev["E"], PT["f_bw"], PT["f_fw"], PT["f_u"])
    return ev["V"] > b * (1 + 1e-9)


# -- seeds -----------------------------------------------------------------------------------
def resample(g: Gait, N: int, T: float):
    """``g``'s force averaged over the N intervals; velocities and d of its exact orbit."""
    grid = np.linspace(0.0, T, N + 1)
    f = g.force()
    fa = np.zeros(N)
    for a, b, v in f.segments(0.0, T):
        for k in range(N):
            lo, hi = max(a, grid[k]), min(b, grid[k + 1])
            if hi > lo:
                fa[k] += float(v) * (hi - lo)
    fa /= T / N
    try:
        w0 = periodic_orbit(FR, f, guess=g.state0).velocities
    except RuntimeError:
        w0 = g.state0
    r = simulate(FR, f, (0.0, 0.0, *w0), periods=1, route="double")
    s = r.sample(np.minimum(grid + r.t0, r.t1))
    return fa, np.vstack([s["x1dot"], s["x2dot"]]), s["d"] - s["d"][0]


def best_stroke(T: float, L: float) -> Gait | None:
    """wormsym's best one-stroke gait of period T with E = L (fast), or None."""
    try:
        sub = Problem("speed", "equal", Constants(T, PT["f_bw"], PT["f_fw"], PT["f_u"], L))
        g, *_ = _single(sub, True, False, False, 5.0)
    except Exception:  # noqa: BLE001 (an infeasible sub-problem is simply no seed)
        return None
    return g


def concat(gaits: list[Gait]) -> Gait:
    segs = [list(s) for g in gaits for s in g.segments]
    return Gait(segs, gaits[0].state0, "concatenated strokes")


def structural_seeds(res, L: float) -> list[tuple[str, Gait]]:
    T = PT["T"]
    prob = Problem("speed", "equal", Constants(T, PT["f_bw"], PT["f_fw"], PT["f_u"], L))
    ms = stroke_counts(prob)
    m = res.gait.strokes
    out = [(f"wormsym's gait (m = {m})", res.gait)]
    for mm in (m - 1, m + 1):
        if mm < 1:
            continue
        if mm in ms:
            g = best_stroke(T / mm, L)
            if g is not None:
                out.append((f"m = {mm} equal strokes (tiled)", tile(g, mm)))
        else:
            E1 = bounds.max_excursion(T, PT["f_bw"], PT["f_fw"], PT["f_u"])
            tau1 = 1.08 * T * np.sqrt(L / E1)  # the long stroke reaches L
            taus = (T - tau1) / (mm - 1)
            Ls = 0.5 * E1 * (taus / T) ** 2
            long_, short = best_stroke(tau1, L), best_stroke(taus, Ls)
            if long_ is not None and short is not None:
                out.append(
                    (
                        f"m = {mm} unequal: 1 x {tau1:.3g} (E = L) + {mm - 1} x {taus:.3g} "
                        f"(E = {Ls:.3g})",
                        concat([long_] + [short] * (mm - 1)),
                    )
                )
    return out


# -- the run ---------------------------------------------------------------------------------
def fmt(e: dict | None) -> str:
    if e is None:
        return "no periodic orbit"
    return f"V = {e['V']:.6g}, E = {e['E']:.6g}, drift = {e['drift']:.2g}"


def attempt(L, N, label, f0, w0, d0, seed, details) -> dict:
    """One IPOPT solve, its force simulated exactly, raw and projected onto E = L."""
    T, f_u = PT["T"], PT["f_u"]
    guess = InitialGuess(f=f0, w=w0, d=d0)
    r = solve("speed", Constants(**PT, L=L), excursion="equal", N=N, seed=seed, guess=guess)
    rec = dict(label=label, N=N, sol=r, raw=None, pr=None, fpr=None, loud=[])
    if r.success:
        rec["raw"] = raw = exact(r.forces, T, r.velocities[:, 0])
        rec["pr"], rec["fpr"] = project(
            r.forces, L, T, f_u, raw["w0"] if raw else r.velocities[:, 0]
        )
        for name, ev, fz in (("raw", raw, r.forces), ("projected", rec["pr"], rec["fpr"])):
            if beats_bound(ev):
                rec["loud"].append((L, label, name, ev, fz))
                log(f"  !!! BUG: {label} {name} beats the bound: {ev}")
    dfn = (
        f"{np.max(np.abs(rec['fpr'] - np.clip(r.forces, -f_u, f_u))):.3g}"
        if r.success and rec["fpr"] is not None
        else "-"
    )
    details.append(
        f"| {L:g} | {N} | {label} | {r.status} | {r.value:.6g} | {r.E:.6g} | "
        f"{fmt(rec['raw']) if r.success else '-'} | {fmt(rec['pr']) if r.success else '-'} | "
        f"{dfn} | {r.seconds:.1f} |"
    )
    log(details[-1])
    return rec


def upsample(r, N: int):
    """A grid solution of N intervals on the grid of 2N: forces repeated, states interpolated."""
    f2 = np.repeat(r.forces, 2)
    w = r.velocities
    t, t2 = np.arange(N + 1), np.arange(2 * N + 1) / 2
    w2 = np.vstack([np.interp(t2, t, w[i]) for i in range(2)])
    d = np.concatenate([[0.0], np.cumsum(w[1, 1:] - w[0, 1:]) * PT["T"] / N])
    return f2, w2, np.interp(t2, t, d)


def run_L(L: float, N: int, n_random: int, n_refine: int, rows: list, details: list) -> None:
    T, f_u = PT["T"], PT["f_u"]
    c0 = time.process_time()
    res = optimize(Problem("speed", "equal", Constants(**PT, L=L)), fast=False, paper=False)
    log(f"L = {L:g}: wormsym V = {res.value:.10g}, bound {res.bound:.10g}, m = {res.gait.strokes}")
    starts = []  # (label, f0, w0, d0, seed)
    calib = {}
    for label, g in structural_seeds(res, L):
        f0, w0, d0 = resample(g, N, T)
        starts.append((label, f0, w0, d0, 0))
        if label.startswith("wormsym"):
            for n in (N, 2 * N, 4 * N) if n_refine else (N,):
                calib[n] = project(resample(g, n, T)[0], L, T, f_u, g.state0)[0]
                log(f"  wormsym's gait on the grid of {n}, projected: {calib[n]}")
            rng = np.random.default_rng(int(L))
            for j in (1, 2):
                fn = np.clip(f0 + rng.normal(0.0, 0.3 * f_u, N), -f_u, f_u)
                starts.append((f"wormsym's gait + noise {j}", fn, w0, d0, j))
    for s in range(n_random):
        starts.append((f"random (seed {s})", None, None, None, s))
    recs = [attempt(L, N, *st, details) for st in starts]
    # refine: the best distinct projected solutions re-solved on the grid of 2N
    ok = sorted(
        (r for r in recs if admissible(r["pr"], L)), key=lambda r: r["pr"]["V"], reverse=True
    )
    chosen, seen = [], []
    for r in ok:
        if all(abs(r["pr"]["V"] - v) > 1e-6 * v for v in seen):
            chosen.append(r)
            seen.append(r["pr"]["V"])
        if len(chosen) >= n_refine:
            break
    refined = []
    for r in chosen:
        f2, w2, d2 = upsample(r["sol"], N)
        refined.append(attempt(L, 2 * N, f"refined: {r['label']}", f2, w2, d2, 0, details))
    ok2 = [r for r in refined if admissible(r["pr"], L)]
    if ok2:  # the best once more, on the grid of 4N
        r = max(ok2, key=lambda r: r["pr"]["V"])
        f4, w4, d4 = upsample(r["sol"], 2 * N)
        refined.append(
            attempt(L, 4 * N, f"refined twice: {r['label'][9:]}", f4, w4, d4, 0, details)
        )
    conv = [r for r in recs if r["sol"].success]
    best_tr = max(conv, key=lambda r: r["sol"].value, default=None)
    best_raw = max((r for r in conv if r["raw"]), key=lambda r: r["raw"]["V"], default=None)
    best_pr = max(
        (r for r in conv if admissible(r["pr"], L)), key=lambda r: r["pr"]["V"], default=None
    )
    best_ref = {
        n: max(
            (r for r in refined if r["N"] == n and admissible(r["pr"], L)),
            key=lambda r: r["pr"]["V"],
            default=None,
        )
        for n in (2 * N, 4 * N)
    }
    top = max(
        [x for x in (best_pr, *best_ref.values()) if x], key=lambda r: r["pr"]["V"], default=None
    )
    rows.append(
        dict(
            L=L,
            N=N,
            starts=len(starts),
            ok=len(conv),
            tr=best_tr,
            raw=best_raw,
            pr=best_pr,
            ref=best_ref,
            n_ref=len(refined),
            calib=calib,
            top=top,
            value=res.value,
            bound=res.bound,
            m=res.gait.strokes,
            beats=top is not None and top["pr"]["V"] > res.value * (1 + 1e-9),
            loud=[x for r in recs + refined for x in r["loud"]],
            cpu=time.process_time() - c0,
        )
    )


def machine() -> str:
    cpu = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import os

    return (
        f"{platform.node()}, {platform.system()} {platform.release()}, {cpu}, "
        f"{os.cpu_count()} cores"
    )


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--L", default="15,20,30")
    ap.add_argument("--N", type=int, default=40)
    ap.add_argument("--random", type=int, default=7)
    ap.add_argument("--refine", type=int, default=2, help="best solutions re-solved at 2N")
    ap.add_argument("--out", default="bench/second_method_table.md")
    a = ap.parse_args()
    import casadi

    c0 = time.process_time()
    rows: list = []
    details: list = []
    for L in (float(x) for x in a.L.split(",")):
        run_L(L, a.N, a.random, a.refine, rows, details)
    cpu = time.process_time() - c0

    def ev_s(e):
        return f"{e['V']:.6g} (E = {e['E']:.6g}, drift {e['drift']:.1g})"

    N2 = 2 * a.N
    lines = [
        "# A second method where the gap is largest: CasADi/IPOPT multistarts, exactly simulated",
        "",
        f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; {machine()}; shared with other "
        f"jobs, run under `nice -n 10`; CPU {cpu:.0f} s in all. Paper's constants T = 10, "
        "f_bw = 1, f_fw = 0.1, f_u = 5, `--excursion equal`. "
        "`PYTHONPATH=$PWD nice -n 10 .venv/bin/python bench/bench_second_method.py`",
        "",
        f"Resolution: CasADi {casadi.__version__} + IPOPT, N = {a.N} intervals of constant force "
        f"(h = T/N = {PT['T'] / a.N:g}), implicit Euler (one-stage Radau), Stewart-Trinkle "
        "friction with relaxed complementarity (eps = 1e-3, then 1e-9; "
        "`wormsym.peers.casadi_worm.solve`); the best "
        f"{a.refine} distinct solutions per L re-solved at N = {N2} from their own force, the "
        f"best of those once more at N = {2 * N2}. "
        "Starts: wormsym's returned gait (full mode) resampled onto the grid, the m - 1 / m + 1 "
        f"stroke gaits, two noisy copies (sigma = 0.3 f_u), {a.random} random guesses. Every "
        "converged force is simulated exactly (event simulator, its velocity-periodic orbit): "
        "`raw`. `projected`: the nearest grid force (Gauss-Newton on the exact simulator, "
        "|f| <= f_u) with exact d drift 0 and E = L; only these are compared with wormsym "
        f"(|E - L| <= {REL_E:g} L, drift <= {DRIFT:g}). `wormsym on grid`: wormsym's own gait "
        "averaged onto the N-interval grid and projected the same way, the cost of the "
        "resolution alone. The bound is checked at each d-periodic force's own exact E.",
        "",
        "| L | starts | converged | best transcription V (its E) | best exact V, raw "
        f"| best exact V, projected (N = {a.N}) | refined, projected (N = {N2}) "
        f"| refined, projected (N = {2 * N2}) | wormsym on grid N = {a.N} / {N2} / {2 * N2} "
        "| wormsym V (m) | bound | beats wormsym | beats bound | CPU s |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        tr = f"{r['tr']['sol'].value:.6g} ({r['tr']['sol'].E:.6g})" if r["tr"] else "-"
        raw = ev_s(r["raw"]["raw"]) if r["raw"] else "-"
        pr = ev_s(r["pr"]["pr"]) if r["pr"] else "-"
        ref = " | ".join(ev_s(r["ref"][n]["pr"]) if r["ref"].get(n) else "-" for n in (N2, 2 * N2))
        cal = " / ".join(
            f"{r['calib'][n]['V']:.6g}" if r["calib"].get(n) else "-" for n in sorted(r["calib"])
        )
        lines.append(
            f"| {r['L']:g} | {r['starts']} (+{r['n_ref']}) | {r['ok']} | {tr} | {raw} | {pr} | "
            f"{ref} | {cal} | {r['value']:.6g} ({r['m']}) | {r['bound']:.6g} | "
            f"{'**YES**' if r['beats'] else 'no'} | "
            f"{'**YES: BUG**' if r['loud'] else 'no'} | {r['cpu']:.0f} |"
        )
    lines += ["", "Where the best came from:", ""]
    for r in rows:
        if r["tr"]:
            lines.append(
                f"* L = {r['L']:g}: best transcription from {r['tr']['label']}; best raw exact "
                f"from {r['raw']['label'] if r['raw'] else '-'}; best projected from "
                f"{r['pr']['label'] if r['pr'] else '-'}; best of all from "
                f"{r['top']['label']} (N = {r['top']['N']}); gap of the best projected to "
                f"wormsym {100 * (r['value'] - r['top']['pr']['V']) / r['value']:.2f} %, "
                f"to the bound {100 * (r['bound'] - r['top']['pr']['V']) / r['bound']:.2f} %"
                if r["top"]
                else f"* L = {r['L']:g}: no admissible projected solution"
            )
    for r in rows:
        if r["beats"]:
            t = r["top"]
            pr, f = t["pr"], t["fpr"]
            lines += [
                "",
                f"**L = {r['L']:g}: a projected transcription beats wormsym's gait** "
                f"(V = {pr['V']:.12g} > {r['value']:.12g}, E = {pr['E']:.12g}, drift "
                f"{pr['drift']:.2g}), from {t['label']}. Reproducer: `periodic_orbit((0.1, 1.0), "
                f"PiecewiseConstant(tuple(np.linspace(0, 10, {len(f) + 1})), f, periodic=True), "
                f"guess={tuple(pr['w0'])!r})` with f = {[float(x) for x in f]!r}",
            ]
    for r in rows:
        for L, label, name, ev, f in r["loud"]:
            lines += [
                "",
                f"**BUG: L = {L:g}, {label}, {name}: V = {ev['V']:.12g} beats the bound at its "
                f"own E = {ev['E']:.12g}.** f = {[float(x) for x in f]!r}, "
                f"x'(0) = {tuple(ev['w0'])!r}",
            ]
    lines += [
        "",
        "## Every start",
        "",
        "| L | N | start | IPOPT status | transcription V | transcription E | exact (raw) "
        "| exact (projected) | max change of f | s |",
        "|---|---|---|---|---|---|---|---|---|---|",
        *details,
        "",
    ]
    text = "\n".join(lines)
    Path(a.out).write_text(text)
    print(text)
    return 1 if any(r["loud"] for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
