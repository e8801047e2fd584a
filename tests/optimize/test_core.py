"""wormsym.optimize.core: gaits optimised and measured by the exact simulator."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wormsym.model.params import Constants, ParameterError
from wormsym.model.symbols import T as T_
from wormsym.model.symbols import f_bw as fb_
from wormsym.model.symbols import f_fw as ff_
from wormsym.optimize import Problem, optimize, symbolic
from wormsym.optimize.chain_search import CrawlerSettings
from wormsym.optimize.relay import relay as relay_gait
from wormsym.simulate import PiecewiseConstant, simulate
from wormsym.simulate.result import summary

PAPER = Constants(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=35.0)  # L: set per test
LS = (15.0, 25.0, 35.0, 45.0, 55.0)  # spanning the paper class's band [12.2, 62.4]


def resimulate(res):
    """An independent re-measurement of the returned gait from its JSON."""
    j = res.as_json()
    p = res.problem
    durs = [s[0] for s in j["segments"]]
    assert math.isclose(sum(durs), p.T, rel_tol=1e-12)
    br = np.concatenate([[0.0], np.cumsum(durs)])
    force = PiecewiseConstant(tuple(br), tuple(s[1] for s in j["segments"]), periodic=True)
    r = simulate((p.f_fw, p.f_bw), force, (0, 0, j["x1_dot0"], j["x2_dot0"]), periods=1)
    return j, r, summary(r, p.T)


def check_answer(res):
    j, r, s = resimulate(res)
    p = res.problem
    a, b = r.pieces[0].y0, r.final_state
    scale = max(1.0, abs(a[2]), abs(a[3]))
    assert abs(b[2] - a[2]) <= 1e-9 * scale and abs(b[3] - a[3]) <= 1e-9 * scale
    assert abs((b[1] - b[0]) - (a[1] - a[0])) <= 1e-9 * max(1.0, s["E"])
    if p.excursion == "equal":
        assert abs(s["E"] - p.L) <= 1e-9 * p.L
    else:
        assert s["E"] <= p.L * (1 + 1e-9)
    assert max(abs(x[1]) for x in j["segments"]) <= p.f_u
    P_u = s["W"] / (p.T * s["X"])
    val = P_u if p.problem == "energy" else s["V"]
    backward = any("-" in m["regime"] and m["end"] > m["start"] for m in s["modes"])
    if p.problem == "energy" and not backward:
        # eqn_P_U: no block slides backward, so P_u is the floor exactly; the measured W is
        # a small difference of large terms (about eps f_u/f_fw relative)
        assert j["value"] == j["bound"] and j["status"] == "optimal"
        assert math.isclose(val, j["value"], rel_tol=1e-9 + 1e-13 * p.f_u / p.f_fw)
    elif p.problem == "energy":
        # W = sum f_k Delta_k is a difference of work terms of size f_u X, and P_u = W/(T X)
        # is near f_fw/T: round-off of about eps (f_u / f_fw) (1 + E/X) relative in each of
        # two independent measurements (at rho = 3.6e-8 that is 6e-9, not 1e-9)
        eps = 2.220446049250313e-16
        rtol = 1e-9 + 64 * eps * (p.f_u / p.f_fw) * (1 + s["E"] / s["X"])
        assert math.isclose(val, j["value"], rel_tol=rtol)
    else:
        assert math.isclose(val, j["value"], rel_tol=1e-9)
    if p.problem == "energy":
        # the measured P_u may lie a round-off below the floor: about eps (f_u / f_fw)
        # (1 + E/X) relative (at f_fw/f_bw = 3.6e-8 a gait was measured 2.5e-8 below it)
        eps = 2.220446049250313e-16
        tol = 1e-9 + 64 * eps * (p.f_u / p.f_fw) * (1 + s["E"] / s["X"])
        assert j["value"] >= j["bound"] * (1 - tol)
    else:
        assert j["value"] <= j["bound"]
    signed = (j["value"] - j["bound"]) if p.problem == "energy" else (j["bound"] - j["value"])
    # a value a measurement error past the bound counts as on it (gap 0, never negative)
    assert j["gap"] >= 0 and math.isclose(
        j["gap"], max(0.0, signed) / j["bound"], rel_tol=1e-9, abs_tol=1e-12
    )
    assert j["status"] == ("optimal" if j["gap"] <= 1e-9 else "best_found")
    k, n = j["strokes"], len(j["segments"])
    if j["source"].startswith(f"{k} strokes per period, each:"):  # tiled: segments repeat
        assert n % k == 0
        block = j["segments"][: n // k]
        for i in range(k):
            seg = j["segments"][i * (n // k) : (i + 1) * (n // k)]
            for (d0, f0), (d1, f1) in zip(block, seg, strict=True):
                assert abs(d0 - d1) <= 1e-9 * p.T and abs(f0 - f1) <= 1e-9 * p.f_u
    return j


@pytest.mark.slow
@pytest.mark.parametrize("problem", ["energy", "speed"])
@pytest.mark.parametrize("excursion", ["equal", "at-most"])
@pytest.mark.parametrize("L", LS)
def test_paper_parameters(problem, excursion, L):
    res = optimize(Problem(problem, excursion, PAPER.replace(L=L)), fast=True, paper=False)
    j = check_answer(res)
    if problem == "energy" and L <= symbolic_relay_max():
        # the closed form: a relay gait meets E = L and P_u equals the floor f_fw / T
        assert j["gap"] <= 1e-12 and j["source"].startswith("relay")


def symbolic_relay_max():
    cf = symbolic.relay_closed_form()
    sub = {
        T_: PAPER.T,
        fb_: PAPER.f_bw,
        ff_: PAPER.f_fw,
        symbolic.c: PAPER.f_bw,
        symbolic.F: PAPER.f_u,
    }
    return float(cf.E.subs(sub))


def test_status_follows_the_gap():
    en = optimize(Problem("energy", "equal", PAPER), fast=True, paper=False).as_json()
    assert en["status"] == "optimal" and en["gap"] == 0.0  # the relay gait at the floor
    sp = optimize(Problem("speed", "equal", PAPER), fast=True, paper=False)
    assert sp.status == "best_found" and sp.gap > 1e-3
    assert "within" in sp.words and "optimal" not in sp.words


def _relay_tiled(T, fb, ff, fu, L, m):
    """The relay gait of period T/m with E = L (c by bisection), tiled m times, simulated."""
    lo, hi = ff * (1 + 1e-9), fb
    if relay_gait(T / m, fb, ff, fu, hi).E < L:
        return None
    for _ in range(200):
        c = (lo + hi) / 2
        lo, hi = (c, hi) if relay_gait(T / m, fb, ff, fu, c).E < L else (lo, c)
    rg = relay_gait(T / m, fb, ff, fu, (lo + hi) / 2)
    durs = [d for d, _ in rg.segments] * m
    br = np.concatenate([[0.0], np.cumsum(durs)])
    force = PiecewiseConstant(tuple(br), tuple(v for _, v in rg.segments) * m, periodic=True)
    r = simulate((ff, fb), force, (0, 0, *rg.state0), periods=1)
    return summary(r, T)


@pytest.mark.slow
@pytest.mark.parametrize("L", [5.0, 10.0, 15.0])
def test_several_strokes_per_period_are_searched(L):
    """The gaits of period T/2 the symmetric class missed: the answer beats them all."""
    res = optimize(Problem("speed", "equal", PAPER.replace(L=L)), fast=True, paper=False)
    check_answer(res)
    assert res.gait.strokes >= 2
    for m in (2, 3):
        s = _relay_tiled(PAPER.T, PAPER.f_bw, PAPER.f_fw, PAPER.f_u, L, m)
        if s is not None:
            assert abs(s["E"] - L) <= 1e-9 * L
            assert res.value >= s["V"] * (1 - 1e-12)


def test_the_square_wave_is_the_furthest_gait_known():
    """``square_wave_excursion`` at the paper's constants is the 62.434 that the exact
    rational re-simulation of tests/optimize/test_bounds.py measures (``optimize``'s message
    where no gait is found reports it: tests/app/test_optimize_verb.py)."""
    from wormsym.optimize.core import square_wave_excursion

    E = square_wave_excursion(Problem("speed", "equal", PAPER.replace(L=62.5)))
    assert E == pytest.approx(62.434090909, abs=1e-6)


def test_a_stroke_count_above_its_own_limit_is_skipped_not_the_problem():
    """Between the proved limit of period T/2 and ``kappa (T/2)^2/4`` the count m = 2 is
    listed but its stroke is infeasible: the search skips it and answers with m = 1 (it
    used to refuse the whole problem as infeasible, at L = 16.439573 of the gap map)."""
    from wormsym.optimize import bounds
    from wormsym.optimize.core import stroke_counts

    half = PAPER.T / 2
    lim = bounds.excursion_limit(half, PAPER.f_bw, PAPER.f_fw, PAPER.f_u)
    L = (lim + bounds.max_excursion(half, PAPER.f_bw, PAPER.f_fw, PAPER.f_u)) / 2
    prob = Problem("speed", "equal", PAPER.replace(L=L))
    assert 2 in stroke_counts(prob)
    with pytest.raises(ParameterError, match="infeasible"):
        prob.replace(T=half)  # the stroke's problem is refused: the skipped path runs
    res = optimize(prob, fast=True, paper=False)
    check_answer(res)
    assert abs(res.gait.E - L) <= 1e-9 * L and res.value <= res.bound


@pytest.mark.slow
def test_at_most_is_never_worse_than_equal_and_grows_with_L():
    am = {}
    for L in (10.0, 20.0):
        c = PAPER.replace(L=L)
        eq = optimize(Problem("speed", "equal", c), fast=True, paper=False)
        am[L] = optimize(Problem("speed", "at-most", c), fast=True, paper=False)
        check_answer(am[L])
        assert am[L].value >= eq.value
    assert am[20.0].value >= am[10.0].value


@pytest.mark.slow
@pytest.mark.parametrize("problem", ["speed", "energy"])
@pytest.mark.parametrize("excursion", ["equal", "at-most"])
def test_gliding_start_is_not_a_gait(problem, excursion):
    """Issue reproducer: f_fw = 1e-8 once returned V = 6.7e7 (bound 10.9), a gliding start."""
    c = Constants(T=10, f_bw=1, f_fw=1e-8, f_u=5, L=45)
    res = optimize(Problem(problem, excursion, c), fast=True, paper=False)
    j = check_answer(res)
    w = max(abs(j["x1_dot0"]), abs(j["x2_dot0"]))
    assert w <= 2 * math.sqrt(res.problem.L * 5) + 10


@pytest.mark.slow
@given(
    log_rho=st.floats(-9, math.log10(0.999)),
    log_T=st.floats(-6, 6),
    log_fb=st.floats(-6, 6),
    eta=st.floats(1.05, 20.0),
    frac=st.floats(0.02, 0.95),
    problem=st.sampled_from(["energy", "speed"]),
    excursion=st.sampled_from(["equal", "at-most"]),
)
@settings(max_examples=12, deadline=None)
def test_random_scales_give_a_checked_answer_or_a_clean_refusal(
    log_rho, log_T, log_fb, eta, frac, problem, excursion
):
    from wormsym.model.params import ParameterError
    from wormsym.optimize import bounds

    T, f_bw = 10.0**log_T, 10.0**log_fb
    f_fw, f_u = f_bw * 10.0**log_rho, f_bw * eta
    L = frac * bounds.max_excursion(T, f_bw, f_fw, f_u)
    try:
        res = optimize(
            Problem(problem, excursion, Constants(T, f_bw, f_fw, f_u, L)), fast=True, paper=False
        )
    except ParameterError as exc:
        msg = str(exc)
        assert "\n" not in msg and len(msg) < 400
        return
    check_answer(res)


@pytest.mark.slow
def test_local_search_improves_on_speed_and_keeps_the_bound():
    prob = Problem("speed", "equal", PAPER.replace(L=45.0))
    fast = optimize(prob, fast=True, paper=False)
    full = optimize(prob, paper=False)
    check_answer(full)
    # a lobe gait replaces the best only by more than 1e-9 relative (optimize.core), so the
    # full search may keep a gait that round-off puts 4e-16 below fast's (L = 45: it does)
    assert full.value >= fast.value * (1 - 1e-9)


def test_paper_class_value_is_measured_and_not_better_than_the_answer():
    res = optimize(Problem("speed", "equal", PAPER), fast=True)
    pc = res.paper_class
    assert pc is not None and res.value >= pc.V
    res = optimize(Problem("energy", "equal", PAPER), fast=True)
    assert res.paper_class is not None and res.value <= res.paper_class.P_u


@pytest.mark.slow
@given(
    T=st.floats(2.0, 20.0),
    f_fw=st.floats(0.05, 0.5),
    ratio=st.floats(1.5, 10.0),
    eta=st.floats(1.2, 8.0),
    frac=st.floats(0.05, 0.95),
    problem=st.sampled_from(["energy", "speed"]),
)
@settings(max_examples=8)
def test_random_parameter_points(T, f_fw, ratio, eta, frac, problem):
    f_bw = f_fw * ratio
    f_u = f_bw * eta
    Lr = relay_gait(T, f_bw, f_fw, f_u, f_bw).E
    c = Constants(T=T, f_bw=f_bw, f_fw=f_fw, f_u=f_u, L=frac * Lr)
    res = optimize(Problem(problem, "equal", c), fast=True, paper=False)
    check_answer(res)


def test_numeric_optimize_imports_no_sympy():
    import subprocess
    import sys

    code = (
        "import sys; from wormsym.optimize import Constants, Problem, optimize; "
        "optimize(Problem('speed', 'equal', Constants(10, 1, 0.1, 5, 35.0)), fast=True); "
        "assert 'sympy' not in sys.modules, 'sympy imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.mark.parametrize("fb", [2.0**-660, 2.0**500])
def test_extreme_force_scales_scale_the_answer_exactly(fb):
    """Forces near 1e-200 once gave a bound of 0 (underflow) and 'V exceeds the bound'.

    A power of two keeps every scaled input exact, so the search is the same one.
    """
    ref = optimize(Problem("speed", "equal", PAPER.replace(L=30.0)), fast=True, paper=False)
    c = Constants(T=10.0, f_bw=fb, f_fw=0.1 * fb, f_u=5 * fb, L=30.0 * fb)
    res = optimize(Problem("speed", "equal", c), fast=True, paper=False)
    assert math.isclose(res.value, ref.value * fb, rel_tol=1e-12)
    assert math.isclose(res.bound, ref.bound * fb, rel_tol=1e-12)
    assert res.status == ref.status and math.isclose(res.gap, ref.gap, rel_tol=1e-9)


def test_optimize_takes_a_problem_and_keywords_only():
    """The old loose-argument call is refused with a TypeError, not run on garbage."""
    with pytest.raises(TypeError, match="positional"):
        optimize("speed", 10, 1, 0.1, 5, 35.0)  # type: ignore[call-arg]
    with pytest.raises(TypeError, match="Problem"):
        optimize("speed")  # type: ignore[arg-type]


# -- determinism: the answer is a function of the inputs, never of the clock ---------------
def _answer(res) -> str:
    """The ``--json`` object of an answer, less the wall time (``seconds``), as text."""
    return json.dumps({k: v for k, v in res.as_json().items() if k != "seconds"})


def test_the_answer_and_its_verdict_do_not_read_the_clock(monkeypatch):
    """A clock that jumps an hour at every reading changes nothing of either search."""
    from wormsym.model.crawler import load_model
    from wormsym.optimize.chain_search import solve_crawler

    def run():
        sp = optimize(Problem("speed", "equal", PAPER.replace(L=30.0)), fast=True, paper=False)
        cr = solve_crawler(
            load_model("inchworm"), "energy", 1.0, 1.0, settings=CrawlerSettings(starts=0)
        )
        return _answer(sp), _answer(cr)

    want = run()
    now = [0.0]

    def jumpy() -> float:
        now[0] += 3600.0
        return now[0]

    monkeypatch.setattr(time, "perf_counter", jumpy)
    monkeypatch.setattr(time, "monotonic", jumpy)
    monkeypatch.setattr(time, "time", jumpy)
    assert run() == want
    assert now[0] > 0  # the clock was read (for the reported seconds) and ignored


def test_the_verdict_is_the_answers_and_the_gaits_are_shown():
    res = optimize(Problem("speed", "equal", PAPER.replace(L=30.0)), fast=True)
    v = res.verdict
    assert (res.value, res.bound, res.gap, res.status) == (v.value, v.bound, v.gap, v.status)
    j = res.as_json()
    assert [j[k] for k in ("status", "value", "bound", "gap")] == [
        v.status, v.value, v.bound, v.gap
    ]  # fmt: skip
    shown = res.shown(2)
    assert [s.head.split(":")[0] for s in shown] == [
        f"returned gait ({v.status})", "paper's class gait"
    ]  # fmt: skip
    assert all(s.period == 10.0 and s.run.t1 - s.run.t0 == pytest.approx(20.0) for s in shown)


_DETERMINISM = """
import json
from wormsym.model.crawler import load_model
from wormsym.model.params import Constants
from wormsym.optimize.chain_search import CrawlerSettings, solve_crawler
from wormsym.optimize.core import optimize
from wormsym.optimize.problem import Problem

c = Constants(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=30.0)
answers = [
    optimize(Problem("speed", "equal", c), fast=True),
    optimize(Problem("energy", "equal", c.replace(L=45.0)), fast=True),
    solve_crawler(load_model("inchworm"), "speed", 0.8, 4.0, settings=CrawlerSettings(starts=0)),
]
for a in answers:
    print(json.dumps({k: v for k, v in a.as_json().items() if k != "seconds"}))
"""


@pytest.mark.slow
def test_searches_give_the_same_bytes_alone_and_under_load():
    """The two-block search (speed L = 30, energy L = 45) and a ``--model`` search print the
    same JSON (less ``seconds``) alone and beside two busy processes. The searches are the
    ``--fast`` ones: the full search runs the same code with larger counts, and the clock is
    read only for progress lines and ``seconds`` (the jumping-clock test above)."""

    def run() -> str:
        out = subprocess.run(
            [sys.executable, "-c", _DETERMINISM], capture_output=True, text=True, check=True
        )
        return out.stdout

    alone = run()
    busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
    try:
        loaded = run()
    finally:
        for p in busy:
            p.kill()
            p.wait()
    assert len(alone.splitlines()) == 3
    assert loaded == alone


def test_at_most_beyond_the_excursion_limit_is_searched_not_refused():
    """``E <= L`` with ``L`` above the proved largest excursion (64.528 at the paper's
    constants) but below ``kappa T^2/4``: every gait with ``E`` up to the limit is admissible,
    so the search answers (it once asked ``E = L`` at that ``L`` first and was refused); the
    gait found has ``E`` below the limit."""
    from wormsym.optimize import bounds

    c = Constants(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=65.0)
    assert bounds.excursion_limit(10.0, 1.0, 0.1, 5.0) < 65.0 < bounds.max_excursion(10, 1, 0.1, 5)
    r = optimize(Problem("speed", "at-most", c), fast=True)
    assert r.value > 10 and r.value <= r.bound
    assert r.as_json()["E"] <= bounds.excursion_limit(10.0, 1.0, 0.1, 5.0)
