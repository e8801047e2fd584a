"""Benchmark: the exact N-block simulator vs solve_ivp (rtol 1e-10) on N = 10 blocks.

The case (issue 11, item 7): N = 10 blocks (masses 1, 1.5, 2, ...; friction f_fw = 0.1,
f_bw = 1), 9 actuators, each with 10^4 piecewise-constant force segments per period
(random durations, so the actuators' breaks do not coincide; random levels in
[-3, 3], so blocks stick, slip both ways and stop inside segments), period T = 10.

* exact route (``wormsym.simulate.simulate_chain``, floats): one whole period, the
  median of ``--repeat`` runs; then the report quantities (work, positive work,
  dissipation, excursions) are timed separately.
* ODE route (``wormsym.simulate.ivp.integrate_chain``, DOP853, rtol 1e-10, atol 1e-12,
  mode switching at events): integrating every segment of the period takes minutes,
  so it runs on the first ``--ivp-fraction`` of the period and its time is scaled
  to the whole period by the number of force segments (its cost is per segment).
  Its final state over that window is compared with the exact route's.
* the rational route (Fractions) on the same chain with fewer segments, for scale.
* ``--model-file PATH``: write the model file of the same case instead (10 blocks, 9
  actuators of ``--segments`` segments, every number a fraction string such as
  ``"1/1000"``), the input of ``wormsym simulate --model PATH --periods 1 --json``;
  ``--time-cli`` then also times that whole command (wall, a fresh process) on the
  default route and, with ``--exact-too``, on ``--exact``.

Times are CPU times of this process (``time.process_time``; the machine is shared, so
wall times vary with the load); the wall time of the exact route is printed too.

Run: python bench/bench_crawler.py [--repeat 3] [--segments 10000] [--ivp-fraction 0.01]
     python bench/bench_crawler.py --model-file /tmp/big.toml [--time-cli [--exact-too]]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from fractions import Fraction

import numpy as np

from wormsym.model.crawler import Block
from wormsym.model.force import as_profile
from wormsym.simulate import PiecewiseConstant, simulate_chain
from wormsym.simulate.ivp import IvpOptions, integrate_chain

N, T = 10, 10.0


def make_case(segments: int, seed: int = 1, exact: bool = False):
    """The N = 10 chain and its 9 forces (see the module docstring)."""
    rng = np.random.default_rng(seed)
    blocks = [Block(1 + Fraction(i % 3, 2), Fraction(1, 10), 1) for i in range(N)]
    forces = []
    for _ in range(N - 1):
        d = rng.integers(1, 4, segments) if exact else rng.uniform(0.5, 1.5, segments)
        vals = rng.integers(-12, 13, segments) / 4  # quarters: exact as floats and Fractions
        if exact:
            br = [Fraction(0)]
            for x in d:
                br.append(br[-1] + int(x))
            br = [b * 10 / br[-1] for b in br]
            forces.append(
                PiecewiseConstant(tuple(br), tuple(Fraction(v) for v in vals), periodic=True)
            )
        else:
            br = np.concatenate([[0.0], np.cumsum(d)])
            br = br * T / br[-1]
            br[-1] = T
            forces.append(PiecewiseConstant(tuple(br), tuple(vals), periodic=True))
    return blocks, forces


def model_text(segments: int = 10_000, seed: int = 1) -> str:
    """The TOML model file of the big case, every number written as a fraction.

    10 blocks (masses 1, 3/2, 2, ...; ``f_fw = "1/10"``, ``f_bw = 1``), 9 actuators of
    ``segments`` segments each (an even number; period 10). The durations come in pairs
    summing to ``2/1000`` (``1/2000 + 3/2000``, ``3/2000 + 1/2000`` or ``1/1000 + 1/1000``,
    drawn at random), so every actuator fills the period exactly while the actuators'
    breaks do not coincide; the levels are quarters in [-3, 3] (``"-7/4"``).

    Parameters
    ----------
    segments : int
        Segments per actuator (even); the period is 10 whatever their number.
    seed : int
        The random seed.

    Returns
    -------
    str
        The file's text.
    """
    if segments % 2:
        raise ValueError("segments must be even (durations come in pairs)")
    rng = np.random.default_rng(seed)
    unit = Fraction(10, segments)  # the mean duration: 1/1000 for 10^4 segments
    pairs = ((unit / 2, 3 * unit / 2), (3 * unit / 2, unit / 2), (unit, unit))
    lines = [
        'name = "big-10"',
        f'description = "10 blocks, 9 actuators x {segments} segments (bench/bench_crawler.py)"',
        "period = 10",
    ]
    for i in range(N):
        lines += ["[[block]]", f'mass = "{1 + Fraction(i % 3, 2)}"', 'f_fw = "1/10"', "f_bw = 1"]
    for _ in range(N - 1):
        choice = rng.integers(0, 3, segments // 2)
        levels = rng.integers(-12, 13, segments)
        segs = []
        for j, c in enumerate(choice):
            for h, d in enumerate(pairs[c]):
                segs.append(f'["{d}", "{Fraction(int(levels[2 * j + h]), 4)}"]')
        lines += ["[[actuator]]", "segments = [" + ", ".join(segs) + "]"]
    return "\n".join(lines) + "\n"


def time_cli(path: str, extra: list[str]) -> float:
    """Wall seconds of ``wormsym simulate --model PATH --periods 1 --json`` (a fresh process)."""
    cmd = [sys.executable, "-m", "wormsym", "simulate", "--model", path, "--periods", "1"]
    t = time.perf_counter()
    subprocess.run([*cmd, "--json", *extra], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--segments", type=int, default=10_000)
    ap.add_argument("--ivp-fraction", type=float, default=0.01)
    ap.add_argument("--model-file", metavar="PATH", help="write the big model file and stop")
    ap.add_argument("--time-cli", action="store_true", help="with --model-file: time the CLI")
    ap.add_argument("--exact-too", action="store_true", help="with --time-cli: also --exact")
    args = ap.parse_args()
    S = args.segments
    if args.model_file:
        with open(args.model_file, "w", encoding="utf-8") as fh:
            fh.write(model_text(S))
        print(f"wrote {args.model_file}: {N} blocks, {N - 1} x {S} segments", flush=True)
        if args.time_cli:
            t = time_cli(args.model_file, [])
            print(f"simulate --model --periods 1 --json (default route): {t:.2f} s wall (< 3 s)")
            if args.exact_too:
                t = time_cli(args.model_file, ["--exact"])
                print(f"simulate --model --periods 1 --json --exact: {t:.2f} s wall")
        return
    print(f"N = {N} blocks, {N - 1} actuators x {S} segments per period, T = {T}", flush=True)
    blocks, forces = make_case(S)
    fblocks = [Block(float(b.mass), float(b.f_fw), float(b.f_bw)) for b in blocks]
    x0, v0 = [float(i) for i in range(N)], [0.0] * N

    times, walls = [], []
    for k in range(args.repeat):
        t, w = time.process_time(), time.perf_counter()
        r = simulate_chain(fblocks, forces, x0, v0, (0.0, T))
        times.append(time.process_time() - t)
        walls.append(time.perf_counter() - w)
        print(
            f"  exact route, run {k + 1}: {times[-1]:.3f} s CPU, {walls[-1]:.3f} s wall", flush=True
        )
    t_exact = statistics.median(times)
    pieces = sum(len(tr) for tr in r.tracks)
    t = time.process_time()
    W, D = r.actuator_work, r.dissipation
    _ = (r.actuator_work_positive, r.excursion)
    t_report = time.process_time() - t
    balance = abs(sum(W) - sum(D) - r.kinetic_energy_change)
    print(
        f"exact route: {t_exact:.3f} s CPU per period (median of {args.repeat}), "
        f"{pieces} block pieces; report quantities {t_report:.3f} s; "
        f"|sum W - sum D - dKE| = {balance:.2e}",
        flush=True,
    )

    tw = args.ivp_fraction * T
    n_win = sum(sum(1 for b in f.breaks if b < tw) for f in forces)
    print(f"ODE route on [0, {tw:g}] ({n_win} actuator segments) ...", flush=True)
    t = time.process_time()
    st = integrate_chain(
        fblocks, [as_profile(f) for f in forces], x0, v0, (0.0, tw), IvpOptions(1e-10, 1e-12)
    )
    t_ivp_win = time.process_time() - t
    n_all = sum(len(f.values) for f in forces)
    t_ivp = t_ivp_win * n_all / max(n_win, 1)
    rw = simulate_chain(fblocks, forces, x0, v0, (0.0, tw))
    xe, ve = rw.final_state
    err_x = max(abs(a - b) for a, b in zip(st[-1].x1, xe, strict=True))
    err_v = max(abs(a - b) for a, b in zip(st[-1].v1, ve, strict=True))
    print(
        f"ODE route: {t_ivp_win:.2f} s on the window ({len(st)} stretches) -> "
        f"{t_ivp:.1f} s per period scaled by segments ({n_all}/{n_win}); "
        f"max |x_ivp - x_exact| = {err_x:.1e}, |v| = {err_v:.1e} at t = {tw:g}",
        flush=True,
    )
    print(f"ratio ODE / exact (one period): {t_ivp / t_exact:.0f}x", flush=True)

    Sx = max(S // 100, 10)
    eb, ef = make_case(Sx, exact=True)
    t = time.process_time()
    rx = simulate_chain(eb, ef, list(range(N)), [0] * N, (0, 10))
    t_rat = time.process_time() - t
    ok = sum(rx.actuator_work) == sum(rx.dissipation) + rx.kinetic_energy_change
    print(
        f"rational route (Fractions), {N - 1} x {Sx} segments: {t_rat:.3f} s; "
        f"energy balance exact: {ok}",
        flush=True,
    )


if __name__ == "__main__":
    main()
