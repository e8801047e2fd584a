"""wormsym.optimize.verdict: the one rule for a value beside its bound, and the protocol."""

from __future__ import annotations

from fractions import Fraction

import pytest

from wormsym.optimize.verdict import OPTIMAL_GAP, GaitAnswer, Verdict, verdict


def test_energy_gap_is_above_the_floor_and_speed_gap_below_the_bound():
    en = verdict("energy", 0.011, 0.01)
    assert en == Verdict(0.011, 0.01, (0.011 - 0.01) / 0.01, "best_found")
    sp = verdict("speed", 9.0, 10.0)
    assert sp == Verdict(9.0, 10.0, (10.0 - 9.0) / 10.0, "best_found")
    assert "within 10 %" in sp.words and "optimal" not in sp.words


def test_status_is_optimal_exactly_up_to_the_gap_and_round_off_never_gives_a_negative_gap():
    at = verdict("speed", 10.0 * (1 - OPTIMAL_GAP), 10.0)
    assert at.status == "optimal" and 0 < at.gap <= OPTIMAL_GAP
    beyond = verdict("speed", 10.0 * (1 - 3 * OPTIMAL_GAP), 10.0)
    assert beyond.status == "best_found"
    over = verdict("speed", 10.0 * (1 + 1e-12), 10.0)  # round-off past the bound
    assert over.gap == 0.0 and over.status == "optimal"
    under = verdict("energy", 0.01 * (1 - 1e-12), 0.01)
    assert under.gap == 0.0 and under.status == "optimal"
    assert under.words == "optimal: the value meets the proved bound (gap <= 1e-9)"


def test_a_value_beyond_its_bound_is_a_bug():
    with pytest.raises(RuntimeError, match="exceeds the proved bound"):
        verdict("speed", 10.0 * (1 + 1e-6), 10.0)
    with pytest.raises(RuntimeError, match="below the proved floor"):
        verdict("energy", 0.0099, 0.01)
    # the tolerance is the caller's (an exact measurement allows less, a float one more)
    assert verdict("energy", 0.0099999, 0.01, rtol=1e-4).gap == 0.0


def test_exact_values_give_the_gap_rounded_once():
    P, floor = Fraction(10**12 + 1, 10**14), Fraction(1, 100)
    v = verdict("energy", P, floor)
    assert v.gap == float((P - floor) / floor) == 1e-12
    assert isinstance(v.value, float) and isinstance(v.bound, float)
    assert v.value == float(P) and v.bound == 0.01


def test_no_bound_gives_no_gap_and_best_found():
    v = verdict("speed", 3.0, None)
    assert v == Verdict(3.0, None, None, "best_found")
    assert v.words == "best gait found (no proved bound)"


def test_both_answers_are_gait_answers():
    from wormsym.optimize.chain_search import CrawlerOptimum
    from wormsym.optimize.core import OptimizeResult

    members = [m for m in dir(GaitAnswer) if not m.startswith("_")]
    assert members == ["as_json", "objective", "shown", "verdict"]
    for cls in (OptimizeResult, CrawlerOptimum):
        for name in members:
            assert hasattr(cls, name) or name in cls.__dataclass_fields__, (cls, name)
