"""wormsym.optimize: gaits measured by the exact simulator, bounds against random forces."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from wormsym.app.cli import main
from wormsym.model.params import ParameterError
from wormsym.model.symbols import L as L_
from wormsym.model.symbols import T as T_
from wormsym.model.symbols import f_bw as fb_
from wormsym.model.symbols import f_fw as ff_
from wormsym.model.symbols import f_u as fu_
from wormsym.optimize import bounds, optimize, symbolic
from wormsym.optimize.relay import relay as relay_gait
from wormsym.simulate import PiecewiseConstant, periodic_orbit, simulate
from wormsym.simulate.result import summary

PAPER = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0)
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
    assert math.isclose(val, j["value"], rel_tol=1e-9)
    if p.problem == "energy":
        assert j["value"] >= j["bound"] * (1 - 1e-9)
    else:
        assert j["value"] <= j["bound"]
    assert j["gap"] >= 0 and math.isclose(
        j["gap"], abs(j["value"] - j["bound"]) / j["bound"], rel_tol=1e-9, abs_tol=1e-12
    )
    return j


@pytest.mark.parametrize("problem", ["energy", "speed"])
@pytest.mark.parametrize("excursion", ["equal", "at-most"])
@pytest.mark.parametrize("L", LS)
def test_paper_parameters(problem, excursion, L):
    res = optimize(problem, L=L, excursion=excursion, fast=True, paper=False, **PAPER)
    j = check_answer(res)
    if problem == "energy" and L <= symbolic_relay_max():
        # the closed form: a relay gait meets E = L and P_u equals the floor f_fw / T
        assert j["gap"] <= 1e-12 and j["source"].startswith("relay")


def symbolic_relay_max():
    cf = symbolic.relay_closed_form()
    sub = {
        T_: PAPER["T"],
        fb_: PAPER["f_bw"],
        ff_: PAPER["f_fw"],
        symbolic.c: PAPER["f_bw"],
        symbolic.F: PAPER["f_u"],
    }
    return float(cf.E.subs(sub))


def test_local_search_improves_on_speed_and_keeps_the_certificate():
    fast = optimize("speed", L=45.0, fast=True, paper=False, **PAPER)
    full = optimize("speed", L=45.0, paper=False, budget=8.0, **PAPER)
    check_answer(full)
    assert full.value >= fast.value


def test_paper_class_value_is_measured_and_not_better_than_the_answer():
    res = optimize("speed", L=35.0, fast=True, **PAPER)
    pc = res.paper_class
    assert pc is not None and res.value >= pc.V
    res = optimize("energy", L=35.0, fast=True, **PAPER)
    assert res.paper_class is not None and res.value <= res.paper_class.P_u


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
    res = optimize(problem, T=T, f_bw=f_bw, f_fw=f_fw, f_u=f_u, L=frac * Lr, fast=True, paper=False)
    check_answer(res)


def test_closed_forms_equal_the_numeric_code():
    cf = symbolic.relay_closed_form()
    rng = np.random.default_rng(1)
    for _ in range(20):
        T, ff = rng.uniform(1, 20), rng.uniform(0.05, 1)
        fb = ff * rng.uniform(1.1, 10)
        fu = fb * rng.uniform(1.05, 8)
        c, F = rng.uniform(ff * 1.01, fb), rng.uniform(ff * 1.01, fu)
        L = rng.uniform(0.1, 100)
        sub = {T_: T, fb_: fb, ff_: ff, fu_: fu, L_: L, symbolic.c: c, symbolic.F: F}
        g = relay_gait(T, fb, ff, F, c)
        for num, sym in ((g.E, cf.E), (g.X, cf.X), (g.S, cf.S), (g.p, cf.p), (g.q, cf.q)):
            assert math.isclose(num, float(sym.subs(sub)), rel_tol=1e-12)
        assert cf.P_u == ff_ / T_
        assert math.isclose(
            bounds.speed_bound(L, fb, ff, fu),
            float(symbolic.speed_bound().subs(sub)),
            rel_tol=1e-12,
        )
        assert math.isclose(
            bounds.max_excursion(T, fb, ff, fu),
            float(symbolic.max_excursion().subs(sub)),
            rel_tol=1e-12,
        )
    # at c = f_bw, F = f_u the relay's V is T beta f_u / (4 alpha), the paper's V_max
    V = sp.factor((cf.X / T_).subs({symbolic.c: fb_, symbolic.F: fu_}))
    assert sp.simplify(V - T_ * (fb_ - ff_) * fu_ / (4 * (fb_ + ff_))) == 0


def test_relay_gait_is_exactly_the_closed_form_in_the_simulator():
    T, fb, ff = 10.0, 1.0, 0.1
    for c, F in ((0.3, 2.0), (1.0, 5.0), (0.6, 4.0)):
        g = relay_gait(T, fb, ff, F, c)
        br = np.concatenate([[0.0], np.cumsum([s[0] for s in g.segments])])
        f = PiecewiseConstant(tuple(br), tuple(s[1] for s in g.segments), periodic=True)
        r = simulate((ff, fb), f, (0, 0, *g.state0), periods=1)
        s = summary(r, T)
        assert math.isclose(s["E"], g.E, rel_tol=1e-12)
        assert math.isclose(s["X"], g.X, rel_tol=1e-12)
        assert math.isclose(s["W"] / (T * s["X"]), ff / T, rel_tol=1e-12)
        assert all(reg >= 0 for p in r.pieces for reg in p.regime)  # never backward


# -- the bounds against random admissible periodic forces -----------------------------------
def random_force_verdict(T, ff, fb, fu, values, fracs):
    """A random symmetric force ``f(t + T/2) = -f(t)`` (so ``d`` returns), its periodic
    orbit, and its value against the bounds at its *own* excursion. None if no orbit."""
    d = np.array(fracs) / np.sum(fracs) * T / 2
    br = np.concatenate([[0.0], np.cumsum(d), T / 2 + np.cumsum(d)])
    vals = tuple(values) + tuple(-v for v in values)
    force = PiecewiseConstant(tuple(br), vals, periodic=True)
    try:
        orb = periodic_orbit((ff, fb), force, tol=1e-12)
    except RuntimeError:
        return None
    s = summary(orb.result, T)
    if abs(orb.d_drift) > 1e-9 * max(1.0, s["E"]):
        return None
    E = s["E"]
    assert E <= bounds.max_excursion(T, fb, ff, fu) * (1 + 1e-9)
    if E > 0:
        assert s["V"] <= bounds.speed_bound(E, fb, ff, fu) * (1 + 1e-9)
        assert s["V"] <= bounds.speed_bound_period(T, fb, ff, fu) * (1 + 1e-9)
    if s["X"] > 1e-9:
        assert s["W"] / (T * s["X"]) >= bounds.energy_floor(T, ff) * (1 - 1e-9)
    return s


@given(
    data=st.data(),
    n=st.integers(1, 6),
)
@settings(max_examples=300)
def test_bounds_hold_for_random_periodic_forces(data, n):
    """300 random forces in the suite; ``bench/bench_optimize.py`` runs 1000."""
    fu = 5.0
    values = data.draw(st.lists(st.floats(-fu, fu), min_size=n, max_size=n))
    fracs = data.draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n))
    random_force_verdict(10.0, 0.1, 1.0, fu, values, fracs)


def test_cli_json_and_errors(capsys):
    rc = main(
        [
            "optimize",
            "--problem",
            "energy",
            "--T",
            "10",
            "--f-bw",
            "1",
            "--f-fw",
            "1/10",
            "--f-u",
            "5",
            "--L",
            "30",
            "--json",
            "--fast",
        ]
    )
    assert rc == 0
    j = json.loads(capsys.readouterr().out)
    for k in (
        "problem",
        "value",
        "bound",
        "gap",
        "segments",
        "x1_dot0",
        "x2_dot0",
        "E",
        "X",
        "V",
        "P_u",
        "paper_class_value",
        "method",
    ):
        assert k in j
    for bad in (
        ["--L", "100"],
        ["--L", "-1"],
        ["--f-fw", "2"],
        ["--f-u", "1/2"],
        ["--L", "1e400"],
        ["--T", "abc"],
        ["--L", "64"],
    ):
        args = {"--T": "10", "--f-bw": "1", "--f-fw": "1/10", "--f-u": "5", "--L": "30"}
        args[bad[0]] = bad[1]
        argv = ["optimize", "--problem", "speed", "--fast"] + [x for kv in args.items() for x in kv]
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        errors = [e for e in err if "error" in e]  # progress lines may precede a search failure
        assert len(errors) == 1 and errors[0] == err[-1] and "Traceback" not in "".join(err)
    with pytest.raises(ParameterError):
        optimize("speed", T=10, f_bw=1, f_fw=0.1, f_u=5, L=1e3)


def test_random_forces_are_mostly_admissible():
    """The random-force test is not vacuous: most symmetric forces have a d-periodic orbit."""
    rng = np.random.default_rng(11)
    n_ok = 0
    for _ in range(40):
        n = int(rng.integers(1, 7))
        s = random_force_verdict(
            10.0, 0.1, 1.0, 5.0, rng.uniform(-5, 5, n), rng.uniform(0.05, 1, n)
        )
        n_ok += s is not None
    assert n_ok >= 30


def test_lean_period_map_equals_the_exact_simulator():
    from wormsym.optimize.search import lean_period

    rng = np.random.default_rng(3)
    for k in range(100):
        n = int(rng.integers(1, 8))
        d, v, w = rng.uniform(0.1, 2, n), rng.uniform(-5, 5, n), rng.uniform(-3, 8, 2)
        if k % 3 == 0:
            v[rng.integers(n)] = 1.0  # exactly at the static threshold f_bw
        br = np.concatenate([[0.0], np.cumsum(d)])
        r = simulate(
            (0.1, 1.0), PiecewiseConstant(tuple(br), tuple(v)), (0, 0, *w), t_span=(0, br[-1])
        )
        s = summary(r)
        ref = (*r.final_state[2:], *r.final_state[:2], s["d_min"], s["d_max"], r.actuator_work)
        got = lean_period(0.1, 1.0, list(d), list(v), *w)
        for a, b in zip(got, ref, strict=True):
            assert abs(a - b) <= 1e-12 * max(1.0, abs(b))


def test_three_block_crawler_energy_reaches_its_floor():
    """Stretch: on the three-piece model the search finds a gait at the N-block floor."""
    from wormsym.model.crawler import load_model
    from wormsym.optimize.chain_search import energy_floor_chain, optimize_crawler

    m = load_model("three-piece")
    g = optimize_crawler(m, "energy", f_u=5.0, L=4.0, n_random=0, budget=20, progress=False)
    assert g is not None
    assert all(abs(e - 4.0) <= 1e-9 * 4.0 for e in g.excursions)
    assert g.period_error <= 1e-9 and g.d_drift <= 1e-9
    assert abs(g.P_u - energy_floor_chain(m)) <= 1e-12


def test_numeric_optimize_imports_no_sympy():
    import subprocess
    import sys

    code = (
        "import sys; from wormsym.optimize import optimize; "
        "optimize('speed', 10, 1, 0.1, 5, 35.0, fast=True); "
        "assert 'sympy' not in sys.modules, 'sympy imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
