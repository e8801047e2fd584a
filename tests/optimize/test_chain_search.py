"""wormsym.optimize.chain_search: N-block crawler optimisation."""

from __future__ import annotations

import pytest

from wormsym.optimize import bounds
from wormsym.optimize.chain_search import CrawlerSettings


def test_three_block_crawler_energy_reaches_its_floor():
    """Stretch: on the three-piece model the search finds a gait at the N-block floor."""
    from wormsym.model.crawler import load_model
    from wormsym.optimize.chain_search import energy_floor_chain, optimize_crawler

    m = load_model("three-piece")
    g = optimize_crawler(
        m, "energy", f_u=5.0, L=4.0, settings=CrawlerSettings(starts=0), progress=False
    )
    assert g is not None
    assert all(abs(e - 4.0) <= 1e-9 * 4.0 for e in g.excursions)
    assert g.period_error <= 1e-9 and g.d_drift <= 1e-9
    assert abs(g.P_u - energy_floor_chain(m)) <= 1e-12
    # measured over the period itself (SLSQP alone meets the sum only to about 1e-8)
    assert abs(sum(g.durations) - 6) <= 1e-13


@pytest.mark.slow
def test_a_speed_gait_with_sticking_blocks_verifies_exactly():
    """The inchworm's speed gait (each block sticks in turn) passes the exact checks."""
    from wormsym.model.crawler import load_model
    from wormsym.optimize.chain_search import solve_crawler

    res = solve_crawler(load_model("inchworm"), "speed", 0.8, 4, settings=CrawlerSettings(starts=0))
    j = res.as_json()
    assert j["period_error"] <= 1e-9 and j["d_drift"] <= 1e-9 * 4
    assert abs(j["actuators"][0]["E"] - 4) <= 4e-9 and j["V"] > 0
    # f_u < f_bw: the paper-kind bound does not apply; the N-block bound does
    want = bounds.speed_bound_chain(20.0, [1.0, 1.0], [0.1, 0.1], [1.0, 1.0], [0.8])
    assert j["bound"] == want and j["bound_reason"] is None and j["V"] <= want


def _backward_distance(r, i):
    """How far block i slides backward over the period (from its modes and exact states)."""
    total = 0
    for m in r.modes(i):
        if m["state"] == "backward":
            (xa, _), (xb, _) = r.state_at(m["start"]), r.state_at(m["end"])
            total += xa[i] - xb[i]
    return total


def test_the_energy_floors_identity_holds_exactly_on_a_periodic_model():
    """The proof's step 4: sum_k A_k = X sum f_fw + sum (f_fw + f_bw) b_i, in exact arithmetic.

    wave-5 is periodic in every excursion; inchworm too. No tolerance: Fractions.
    """
    from fractions import Fraction

    from wormsym.model.crawler import load_model
    from wormsym.simulate.crawler import simulate_model

    for name in ("wave-5", "inchworm"):
        m = load_model(name)
        run = simulate_model(m)
        r = run.result
        assert run.periodic and r.period_error == 0
        X = r.com_distance
        assert all(d == X for d in r.block_displacement)  # step 1
        b = [_backward_distance(r, i) for i in range(r.n)]
        assert all(x >= 0 for x in b)
        rhs = X * sum(Fraction(bl.f_fw) for bl in m.blocks) + sum(
            (Fraction(bl.f_fw) + Fraction(bl.f_bw)) * bi for bl, bi in zip(m.blocks, b, strict=True)
        )
        assert sum(r.actuator_work) == rhs
        T = Fraction(m.period)
        floor = sum(Fraction(bl.f_fw) for bl in m.blocks) / (2 * T)
        assert sum(r.actuator_work) / (2 * T * X) >= floor


def test_the_floor_is_the_sum_of_forward_frictions_over_2T():
    from wormsym.model.crawler import load_model
    from wormsym.optimize.chain_search import energy_floor_chain

    # three-piece: f_fw = 1/10, 1/10, 1/5 and T = 6 -> (2/5) / 12 = 1/30
    assert energy_floor_chain(load_model("three-piece")) == 1 / 30
    # the paper's worm: two blocks of f_fw = 1/10, T = 10 -> the paper's f_fw / T = 1/100
    assert energy_floor_chain(load_model("paper")) == 0.01


def test_solve_crawler_meets_the_floor_and_is_verified_exactly():
    from fractions import Fraction

    from wormsym.model.crawler import load_model
    from wormsym.optimize.chain_search import solve_crawler
    from wormsym.simulate.chain import simulate_chain

    m = load_model("three-piece")
    res = solve_crawler(m, "energy", [3, 2.5], 4, settings=CrawlerSettings(starts=0))
    j = res.as_json()
    assert j["status"] == "optimal" and j["bound"] == 1 / 30 and j["bound_reason"] is None
    assert abs(j["value"] - 1 / 30) <= 1e-9 / 30 and j["gap"] <= 1e-9
    assert [a["f_u"] for a in j["actuators"]] == [3, 2.5]
    for a in j["actuators"]:
        assert max(abs(f) for _, f in a["segments"]) <= a["f_u"]
        assert set(a) >= {"segments", "E", "L", "f_u", "W", "blocks"}
    # re-simulate the printed gait independently, in Fractions, from the JSON alone
    T = Fraction(6)
    forces = []
    for a in j["actuators"]:
        durs = [Fraction(d) for d, _ in a["segments"]]
        br = [Fraction(0)]
        for d in durs:
            br.append(br[-1] + d)
        assert br[-1] == T  # the durations sum to the period exactly
        from wormsym.model.force import PiecewiseConstant

        forces.append(
            PiecewiseConstant(tuple(br), tuple(Fraction(f) for _, f in a["segments"]), True)
        )
    x0 = [Fraction(x) for x in j["x0"]]
    v0 = [Fraction(v) for v in j["v0"]]
    r = simulate_chain(m.blocks, forces, x0, v0, (Fraction(0), T), exact=True)
    for k in range(2):
        e = r.excursion_extrema(k)
        assert abs(float(e["d_max"] - e["d_min"]) - 4) <= 4e-9
        assert e["d_min"] > 0  # spaced: no blocks pass through each other
    assert float(sum(r.actuator_work) / (2 * T * r.com_distance)) == j["P_u"]
    assert j["crossing"] == []


@pytest.mark.slow
def test_speed_is_bounded_for_three_blocks_and_for_two_by_the_least_bound():
    from wormsym.model.crawler import load_model
    from wormsym.optimize.bounds import speed_bound_all, speed_bound_chain
    from wormsym.optimize.chain_search import solve_crawler
    from wormsym.optimize.lobe_bound import speed_bound_problem

    model = load_model("three-piece")
    res = solve_crawler(model, "speed", 3, 4, settings=CrawlerSettings(starts=0))
    b = model.blocks
    want = speed_bound_chain(
        float(model.period), [float(x.mass) for x in b], [float(x.f_fw) for x in b],
        [float(x.f_bw) for x in b], [3.0, 3.0],
    )  # fmt: skip
    assert res.bound == want and res.bound_reason is None
    assert 0 < res.value <= res.bound and res.status == "best_found"
    res = solve_crawler(load_model("paper"), "speed", 5, 30, settings=CrawlerSettings(starts=0))
    assert res.bound == min(
        speed_bound_problem(10, 30, 1, 0.1, 5),
        speed_bound_chain(10, [1, 1], [0.1] * 2, [1] * 2, [5]),
    )  # the two-block verdicts' bound (the per-lobe bound included), below speed_bound_all
    assert res.bound < speed_bound_all(10, 30, 1, 0.1, 5)
    assert res.bound_reason is None and res.value <= res.bound
    assert res.status == ("optimal" if res.gap <= 1e-9 else "best_found")


def test_progress_says_infeasible_instead_of_numbers(capsys):
    """A start that fails is 'infeasible', never 'V = -96053.3, P_u = inf'."""
    from wormsym.model.crawler import load_model
    from wormsym.optimize.chain_search import optimize_crawler

    # L far beyond what f_u = 0.8 reaches in T = 20: every start fails
    g = optimize_crawler(
        load_model("inchworm"), "energy", 0.8, 1e4, settings=CrawlerSettings(starts=0)
    )
    assert g is None
    err = capsys.readouterr().err.strip().splitlines()
    assert err and all("infeasible" in line for line in err), err
    assert not any("V =" in line or "P_u =" in line or "inf," in line for line in err), err


def test_bounds_per_actuator_are_checked():
    from wormsym.model.crawler import load_model
    from wormsym.model.params import ParameterError
    from wormsym.optimize.chain_search import solve_crawler

    m = load_model("three-piece")
    with pytest.raises(ParameterError, match="one per actuator"):
        solve_crawler(m, "energy", [1, 2, 3], 4)
    with pytest.raises(ParameterError, match="> 0"):
        solve_crawler(m, "energy", 3, [4, -1])


def test_the_budget_is_a_count_that_stops_the_same_start_and_is_reported():
    """A budget of one start's simulations: that start runs as it would alone, the next
    is not begun, and the answer says the budget ran out."""
    from wormsym.model.crawler import load_model
    from wormsym.optimize.chain_search import optimize_crawler, solve_crawler
    from wormsym.optimize.slsqp import Budget

    m = load_model("three-piece")
    free = Budget()
    alone = optimize_crawler(
        m, "energy", 5.0, 4.0, settings=CrawlerSettings(starts=0), budget=free, progress=False
    )
    assert alone is not None and free.used > 0 and not free.spent
    one = Budget(free.used)
    cut = optimize_crawler(
        m, "energy", 5.0, 4.0, settings=CrawlerSettings(starts=2), budget=one, progress=False
    )
    assert cut == alone and one.spent and one.used == free.used
    res = solve_crawler(
        m, "energy", 5.0, 4.0, settings=CrawlerSettings(starts=2, evaluations=free.used)
    )
    assert "the evaluation budget" in res.as_json()["method"]
    full = solve_crawler(m, "energy", 5.0, 4.0, settings=CrawlerSettings(starts=0))
    assert full.budget_note is None and "budget" not in full.as_json()["method"]
    assert res.budget_note is not None and res.value == full.value  # the same gait


def test_a_linked_crawler_is_run_on_the_closed_form_route_from_its_own_positions():
    """Springs: the search's simulation starts at the model's positions (a spring's force
    depends on them) and is the closed-form route's; without links, at x_i = i."""
    from fractions import Fraction

    from wormsym.model.crawler import load_model
    from wormsym.optimize.chain_search import _run, linked, start_positions
    from wormsym.simulate import PiecewiseConstant
    from wormsym.simulate.closed import simulate_chain_closed_form

    m = load_model("spring-pair")
    assert linked(m) and start_positions(m) == [Fraction(x) for x in m.x0]
    assert start_positions(load_model("paper")) == [0, 1]
    durs, F, v0 = [1.0, 1.0, 2.0], [[1.0, -0.5, 0.0]], [0.0, 0.1]
    got = _run(m, durs, F, v0)
    force = PiecewiseConstant((0.0, 1.0, 2.0, 4.0), (1.0, -0.5, 0.0), periodic=True)
    x0 = [float(x) for x in m.x0]
    r = simulate_chain_closed_form(m.blocks, [force], m.links, (x0, v0), (0.0, 4.0))
    assert got["X"] == float(r.com_distance)
    assert got["dv"] == [b - a for a, b in zip(v0, r.final_state[1], strict=True)]


@pytest.mark.parametrize("planted", [None, "ivp", "verified"])
def test_a_linked_gait_is_confirmed_by_solve_ivp_and_the_verified_route_or_refused(
    monkeypatch, planted
):
    """``cross_check``: the closed-form run against solve_ivp and the verified route's
    enclosures; a disagreement planted in either refuses the gait with one line."""
    import dataclasses

    pytest.importorskip("flint", reason="the verified route needs python-flint")
    from wormsym.model.crawler import load_model
    from wormsym.model.params import NoGaitFoundError
    from wormsym.optimize import chain_search
    from wormsym.simulate.crawler import simulate_model

    m = load_model("capsule")
    run = simulate_model(m, periods=2, route="closed-form")
    real = chain_search.simulate_model

    def shifted(model, periods=None, route="rational", **kw):
        if route == planted:  # every block moved by 1: the same motion, other positions
            model = dataclasses.replace(model, x0=tuple(x + 1 for x in model.x0))
        return real(model, periods=periods, route=route, **kw)

    monkeypatch.setattr(chain_search, "simulate_model", shifted)
    if planted is None:
        how = chain_search.cross_check(m, run, 2)
        assert "solve_ivp" in how and "verified route's enclosures" in how
    else:
        who = "solve_ivp" if planted == "ivp" else "the verified route"
        with pytest.raises(NoGaitFoundError, match=f"not confirmed by {who}"):
            chain_search.cross_check(m, run, 2)


def test_the_default_budget_falls_with_the_blocks_and_a_given_one_is_kept():
    from wormsym.model.crawler import load_model
    from wormsym.optimize.chain_search import (
        EVALUATIONS,
        LINKED_EVALUATIONS,
        CrawlerSettings,
        search_budget,
    )

    default = CrawlerSettings()
    assert search_budget(load_model("paper"), default) == EVALUATIONS
    assert search_budget(load_model("three-piece"), default) == round(EVALUATIONS * 8 / 27)
    assert search_budget(load_model("wave-5"), default) == 12_800
    assert search_budget(load_model("spring-pair"), default) == LINKED_EVALUATIONS
    given = CrawlerSettings(evaluations=EVALUATIONS + 1)
    assert search_budget(load_model("wave-5"), given) == EVALUATIONS + 1
