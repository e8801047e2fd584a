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

Times are CPU times of this process (``time.process_time``; the machine is shared, so
wall times vary with the load); the wall time of the exact route is printed too.

Run: python bench/bench_crawler.py [--repeat 3] [--segments 10000] [--ivp-fraction 0.01]
"""

from __future__ import annotations

import argparse
import statistics
import time
from fractions import Fraction

import numpy as np

from wormsym.model.crawler import Block
from wormsym.model.force import as_profile
from wormsym.simulate import PiecewiseConstant, simulate_chain
from wormsym.simulate.ivp import integrate_chain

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


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--segments", type=int, default=10_000)
    ap.add_argument("--ivp-fraction", type=float, default=0.01)
    args = ap.parse_args()
    S = args.segments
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
        [float(b.mass) for b in blocks],
        [float(b.f_fw) for b in blocks],
        [float(b.f_bw) for b in blocks],
        [as_profile(f) for f in forces],
        x0,
        v0,
        0.0,
        tw,
        rtol=1e-10,
        atol=1e-12,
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
