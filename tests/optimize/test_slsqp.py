"""wormsym.optimize.slsqp: the shared SLSQP / polish / multi-start helper, on toy problems
whose optima are known by hand."""

from __future__ import annotations

import numpy as np
import pytest

from wormsym.optimize.slsqp import (
    Budget,
    Evaluator,
    Layout,
    LocalProblem,
    PolishOptions,
    SlsqpOptions,
    minimize_slsqp,
    multi_start,
    polish,
)

#: two durations summing to 1, one force |f| <= 2, one velocity
LAYOUT = Layout(n_dur=2, n_force=1, n_vel=1, total=1.0, f_u=2.0)


def _toy(value=None, slack=None, calls=None) -> LocalProblem:
    """Minimise (d1 - 1/4)^2 + (f - 1)^2 subject to v = 2 d1 (and d1 + d2 = 1).

    By hand: d = (1/4, 3/4), f = 1, v = 1/2.
    """

    def run(d, f, v):
        if calls is not None:
            calls.append(1)
        return {"X": 1.0, "d1": d[0], "f": f[0], "v": v[0]}

    return LocalProblem(
        layout=LAYOUT,
        run=run,
        value=value or (lambda r: (r["d1"] - 0.25) ** 2 + (r["f"] - 1.0) ** 2),
        residuals=lambda r: [r["v"] - 2 * r["d1"]],
        n_eq=1,
        polish_residuals=lambda r: [r["v"] - 2 * r["d1"]],
        slsqp=SlsqpOptions(100),
        polish=PolishOptions("hybr", 1e-15),
        slack=slack,
    )


X0 = np.array([0.5, 0.5, 0.0, 0.0])


def test_layout_splits_bounds_and_projects():
    x = np.array([0.2, 0.6, 3.0, 7.0])
    d, f, v = LAYOUT.split(x)
    assert d.tolist() == [0.2, 0.6] and f.tolist() == [3.0] and v.tolist() == [7.0]
    assert (LAYOUT.force_start, LAYOUT.vel_start) == (2, 3)
    assert LAYOUT.bounds() == [(1e-6, 1.0), (1e-6, 1.0), (-2.0, 2.0), (None, None)]
    y = LAYOUT.project(x)
    assert y.tolist() == [0.25, 0.75, 2.0, 7.0] and x[2] == 3.0  # a copy
    assert not LAYOUT.forces_within(x) and LAYOUT.forces_within(y)


def test_evaluator_caches_and_refuses():
    calls: list = []
    ev = Evaluator(_toy(calls=calls))
    x = np.array([0.3, 0.7, 1.0, 0.0])
    assert ev(x)["d1"] == 0.3 and ev(x.copy())["d1"] == 0.3
    assert len(calls) == 1 and len(ev) == 1
    assert ev(np.array([0.0, 1.0, 1.0, 0.0])) is None  # a duration <= 0
    assert len(calls) == 1  # not simulated

    def boom(d, f, v):
        raise RuntimeError("cannot simulate")

    p = _toy()
    bad = Evaluator(LocalProblem(**{**p.__dict__, "run": boom}))
    assert bad(x) is None


def test_minimize_slsqp_reaches_the_hand_optimum():
    ev = Evaluator(_toy())
    x = minimize_slsqp(ev, X0)
    assert x is not None
    assert np.allclose(x, [0.25, 0.75, 1.0, 0.5], atol=1e-5)


def test_minimize_slsqp_keeps_the_force_bound_and_the_inequality():
    # maximise f: the bound |f| <= 2 is active
    x = minimize_slsqp(Evaluator(_toy(value=lambda r: -r["f"])), X0)
    assert x[2] == pytest.approx(2.0, abs=1e-8)
    # ... and with the inequality f <= 3/2 it is the inequality
    x = minimize_slsqp(Evaluator(_toy(value=lambda r: -r["f"], slack=lambda r: 1.5 - r["f"])), X0)
    assert x[2] == pytest.approx(1.5, abs=1e-8)
    assert x[0] + x[1] == pytest.approx(1.0, abs=1e-10)


def test_minimize_slsqp_out_of_budget_is_none():
    assert minimize_slsqp(Evaluator(_toy(), Budget(0)), X0) is None


def test_budget_counts_distinct_simulations_and_stops_slsqp_at_its_limit():
    calls: list = []
    free = Budget()
    ev = Evaluator(_toy(calls=calls), free)
    assert minimize_slsqp(ev, X0) is not None
    assert free.used == len(ev) == len(calls) > 5 and not free.spent
    ev(X0)  # cached: not counted again
    assert free.used == len(calls)
    # a limit below what SLSQP needs stops it, after the same count every time
    spent = []
    for _ in range(2):
        b = Budget(5)
        assert minimize_slsqp(Evaluator(_toy(), b), X0) is None
        spent.append(b.used)
    assert spent[0] == spent[1] >= 5 and b.spent


def test_polish_solves_the_equalities_in_the_free_unknowns():
    ev = Evaluator(_toy())
    x = np.array([0.25, 0.75, 1.0, 0.3])
    z = polish(ev, x, [3])
    assert z.shape == (1,) and abs(z[0] - 0.5) <= 1e-15
    assert x[3] == 0.3  # the point itself is left alone


def test_polish_options_map_to_root():
    assert PolishOptions("hybr", 1e-14).options() == {"xtol": 1e-14}
    assert PolishOptions("lm", 1e-15, 1e-15).options() == {"xtol": 1e-15, "ftol": 1e-15}
    assert SlsqpOptions(7).options() == {"maxiter": 7, "ftol": 1e-12, "eps": 1e-7}


def test_multi_start_runs_every_start_in_order_within_the_budget():
    seen: list = []

    def setup(s):
        seen.append(s)
        return _toy(), np.array([s, 1 - s, 0.0, 0.0])

    trials = list(multi_start([0.1, 0.5, 0.9], setup))
    assert [t.index for t in trials] == [0, 1, 2] and seen == [0.1, 0.5, 0.9]
    for t in trials:
        assert np.allclose(t.x, [0.25, 0.75, 1.0, 0.5], atol=1e-5)
        assert len(t.ev) > 0
    seen.clear()
    assert list(multi_start([0.1, 0.5], setup, Budget(0))) == [] and seen == []
    # one start's worth: the first runs, the next is not begun
    one = Budget(len(trials[0].ev))
    assert [t.index for t in multi_start([0.1, 0.5], setup, one)] == [0] and seen == [0.1]
