from fractions import Fraction

import pytest

from wormsym.model.params import ParameterError
from wormsym.verbs.optimize import CrawlerSettings, OptimizeRequest, per_actuator


def test_settings_are_checked():
    assert CrawlerSettings().segments == 4
    with pytest.raises(ParameterError, match="--segments must be in"):
        CrawlerSettings(segments=1)
    with pytest.raises(ParameterError, match="--starts must be an integer"):
        CrawlerSettings(starts=2.5)


def test_per_actuator_values():
    assert per_actuator("--L", [2], 3) == [2.0, 2.0, 2.0]
    with pytest.raises(ParameterError, match="one value or 2"):
        per_actuator("--L", [1, 2, 3], 2)
    with pytest.raises(ParameterError, match="--f-u must be > 0"):
        per_actuator("--f-u", [-1], 2)


def test_requests_name_what_is_missing_or_does_not_belong():
    with pytest.raises(ParameterError, match="--f-u --L are required"):
        OptimizeRequest("energy", T=10, f_bw=1, f_fw=0.1).run()
    with pytest.raises(ParameterError, match="--seed needs --model"):
        OptimizeRequest("energy", settings={"seed": 1}).run()
    with pytest.raises(ParameterError, match="drop --T"):
        OptimizeRequest("energy", T=10, model="inchworm", L=(1,)).run()


def test_a_fast_search_at_the_papers_constants_reports_a_bound():
    res = OptimizeRequest("speed", T=10, f_bw=1, f_fw=0.1, f_u=5, L=45, fast=True).run()
    out = res.as_json()
    assert out["bound"] is not None and out["value"] <= out["bound"] * (1 + 1e-9)


def test_the_crawler_search_takes_links_and_says_how_it_verified():
    """A crawler with springs is searched (no refusal): with a budget too small to end a
    start, the answer is the one-line no-gait error naming the budget, not a link error."""
    from wormsym.model.crawler import load_model
    from wormsym.model.params import NoGaitFoundError
    from wormsym.optimize.chain_search import CrawlerSettings
    from wormsym.verbs.optimize import optimize_crawler_point

    settings = CrawlerSettings(starts=0, evaluations=3)
    with pytest.raises(NoGaitFoundError, match="in 3 simulations"):
        optimize_crawler_point(load_model("spring-pair"), "energy", [0.25], settings=settings)


def test_the_force_search_sends_length_actuators_to_the_stroke_search():
    from wormsym.model.crawler import load_model
    from wormsym.verbs.optimize import OptimizeRequest, optimize_crawler_point

    with pytest.raises(ParameterError, match="prescribes lengths.*optimize_strokes_point"):
        optimize_crawler_point(load_model("two-anchor"), "energy", [1])
    res = OptimizeRequest("energy", L=(Fraction(1, 2),), model="two-anchor", fast=True).run()
    assert res.as_json()["stroke_pieces"] >= 2 and res.status == "optimal"
    with pytest.raises(ParameterError, match="--rate-max needs a model of length actuators"):
        OptimizeRequest("energy", L=(1,), model="inchworm", rate_max=(1,)).run()
    with pytest.raises(ParameterError, match="--rate-max needs --model"):
        OptimizeRequest("energy", rate_max=(1,)).run()
