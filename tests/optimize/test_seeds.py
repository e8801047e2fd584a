"""wormsym.optimize.seeds: structured starts, and an isotropic crawler that moves."""

from __future__ import annotations

from fractions import Fraction as R

import numpy as np
import pytest

from wormsym.model import crawler
from wormsym.optimize import seeds
from wormsym.optimize.chain_search import CrawlerSettings, solve_crawler
from wormsym.simulate.crawler import simulate_model

#: block 1 light and grippy, block 2 heavy and slippery, friction the same both ways
ISOTROPIC = {
    "name": "isotropic",
    "period": 100,
    "block": [
        {"mass": 1, "f_fw": "1/2", "f_bw": "1/2"},
        {"mass": 23, "f_fw": "1/10", "f_bw": "1/10"},
    ],
    "actuator": [{"segments": [[4, "1/2"], [16, 0], [1, -1], [79, 0]]}],
}


def test_the_isotropic_crawler_has_a_forward_gait_exactly():
    """By hand: f = 1/2 for 4 (block 1 held at its threshold 1/2; block 2 accelerates at
    (1/2 - 1/10)/23 to 8/115), f = 0 for 16 (block 2 coasts to rest at 1/230: it moved
    16/23), f = -1 for 1 (block 1 accelerates at 1/2, block 2 backward at 9/230), f = 0
    (block 1 stops at t = 22 after 1/2, block 2 at t = 30 after 9/46). So d falls by
    1/2 + 9/46 = 16/23 and both blocks move 1/2: E = 16/23, V = 1/200, at rest at T = 100.
    The rational route must give exactly that."""
    m = crawler.parse_model(ISOTROPIC)
    run = simulate_model(m, periods=2, route="rational")
    r = run.history[-1]
    assert r.excursion == [R(16, 23)]
    assert r.V == R(1, 200)
    assert r.block_displacement == [R(1, 2), R(1, 2)]
    assert run.periodic and r.final_state[1] == [0, 0]


def test_the_asymmetric_stroke_of_the_isotropic_crawler_is_that_gait():
    """The fitted slow and quick swings of L = 16/23 are the gait by hand above."""
    m = crawler.parse_model(ISOTROPIC)
    starts = seeds.asymmetric_strokes(m, 1.0, 16 / 23, 4)
    durs, u, v0 = starts[0]
    np.testing.assert_allclose(durs, [4, 16, 1, 79], rtol=1e-9)
    np.testing.assert_allclose(u, [[0.5, 0, -1, 0]], atol=1e-12)
    assert not np.any(v0)
    # with room for two strokes (K = 8) the stroke is also tiled twice in T
    assert len(seeds.asymmetric_strokes(m, 1.0, 16 / 23, 8)) > len(starts)


@pytest.mark.slow
def test_the_search_finds_the_isotropic_forward_gait_fast():
    """``optimize --model isotropic --problem speed --L 16/23 --f-u 1 --fast``: a forward gait
    at least as fast as the one by hand, verified exactly (without the structured starts the
    search found none)."""
    m = crawler.parse_model(ISOTROPIC)
    res = solve_crawler(m, "speed", 1.0, R(16, 23), settings=CrawlerSettings(starts=0))
    r = res.run.history[0]
    assert r.V >= R(1, 200)
    assert abs(r.excursion[0] - R(16, 23)) <= R(1, 10**9)


@pytest.mark.slow
def test_the_search_finds_an_isotropic_forward_gait_at_a_smaller_excursion():
    """``--L 1/2 --fast`` answered that no admissible gait was found before the structured
    starts; it now finds a forward one (the full search, the same code from more starts,
    is timed in ``bench/bench_optimize.py``)."""
    m = crawler.parse_model(ISOTROPIC)
    res = solve_crawler(m, "speed", 1.0, R(1, 2), settings=CrawlerSettings(starts=0))  # --fast
    assert res.value > 0


def test_relay_strokes_only_for_the_papers_worm():
    """The paper's worm gets its relay strokes of E = L (periodic from their start velocities);
    a crawler of other masses or friction gets none."""
    paper = crawler.load_model("paper")
    starts = seeds.relay_strokes(paper, 5.0, 28.0, 4)
    assert starts
    for durs, u, _v0 in starts:
        assert durs.shape == (4,) and u.shape == (1, 4) and np.all(np.abs(u) <= 1 + 1e-12)
        assert sum(durs) == pytest.approx(float(paper.period), rel=1e-12)
    assert seeds.relay_strokes(crawler.parse_model(ISOTROPIC), 1.0, 0.5, 4) == []
    assert seeds.structured_starts(crawler.load_model("wave-5"), [1.0] * 4, [0.5] * 4, 4) == []
