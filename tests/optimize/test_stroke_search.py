"""The stroke search of models of length actuators (:mod:`wormsym.optimize.stroke_search`).

* the speed bound under a rate limit holds for random strokes (hypothesis, on the float
  orbit) and is met, exactly, by the n-tooth triangle stroke on two-anchor, whose speed
  ``n E / T`` (derived by hand below) grows without bound as the teeth get faster: the
  speed problem needs its rate limit;
* the energy floor holds for random strokes, for every cost;
* on every built-in model of length actuators both problems find a forward gait,
  verified on the exact route;
* a planted disagreement between the search and the exact route, and a planted excursion
  beyond ``L``, are refused;
* the CLI's one-line errors (no rate limit for speed; a force limit on corners).
"""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from fractions import Fraction

import jsonschema
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wormsym.model.crawler import Block, load_model
from wormsym.model.params import NoGaitFoundError, ParameterError
from wormsym.model.stroke import Stroke
from wormsym.optimize import stroke_search as ss
from wormsym.optimize.chain_search import CrawlerSettings
from wormsym.simulate.crawler import simulate_model
from wormsym.verbs import schemas

LENGTH_MODELS = ("two-anchor", "smooth-anchor", "isotropic-pair")


def teeth(n: int, E: Fraction, T: Fraction, base: Fraction = Fraction(1)) -> Stroke:
    """``n`` triangle teeth of excursion ``E`` in the period ``T`` (rate ``2 n E / T``)."""
    pts = []
    for j in range(n):
        pts += [(T * j / n, base), (T * (2 * j + 1) / (2 * n), base + E)]
    return Stroke.from_points([*pts, (T, base)])


def test_the_speed_bound_of_two_equal_blocks_is_half_the_rate():
    assert ss.speed_bound_strokes([Fraction(1), Fraction(1)], [Fraction(3)]) == Fraction(3, 2)
    # masses 1 and 2: cbar - c_0 = (2/3) d', the larger
    assert ss.speed_bound_strokes([Fraction(1), Fraction(2)], [Fraction(1)]) == Fraction(2, 3)


@pytest.mark.parametrize("n", [1, 2, 4, 8])
def test_n_teeth_on_two_anchor_move_n_E_per_period_exactly(n):
    """By hand: during an extension the rear holds (the front's friction 1/10 <= the
    rear's band 1) and the front slides E; at the corner the momentum m r of the rear
    becomes the front's (``w + (w + r) = r``: ``w = 0``), so no block slides back; the
    contraction moves the rear E. So X = n E per period and V = n E / T = r / 2, the
    bound: the speed grows without limit with the teeth's rate."""
    m = load_model("two-anchor")
    E, T = Fraction(1, 2), Fraction(m.period)
    rate = 2 * n * E / T
    # the orbit's momentum at t = 0: the rear contracting at the rate, the front held
    gm = ss.strokes_as_model(m, [teeth(n, E, T)], rate * 1)
    r = simulate_model(gm, route="rational", periods=1).result
    assert r.period_error == 0
    assert r.V == n * E / T
    assert r.V == ss.speed_bound_strokes([Fraction(1), Fraction(1)], [rate])


@st.composite
def random_strokes(draw):
    masses = [Fraction(draw(st.integers(1, 4))) for _ in range(2)]
    fw = [Fraction(draw(st.integers(1, 10)), 10) for _ in range(2)]
    bw = [a + Fraction(draw(st.integers(0, 10)), 10) for a in fw]  # f_fw <= f_bw
    blocks = tuple(Block(m, a, b) for m, a, b in zip(masses, fw, bw, strict=True))
    K = draw(st.integers(2, 5))
    cuts = sorted(set(draw(st.lists(st.integers(1, 99), min_size=K - 1, max_size=K - 1))))
    ts = [Fraction(0), *(Fraction(c, 10) for c in cuts), Fraction(10)]
    ds = [Fraction(1) + Fraction(draw(st.integers(0, 10)), 10) for _ in ts[:-1]]
    return blocks, Stroke.from_points(list(zip(ts, [*ds, ds[0]], strict=True)))


@settings(max_examples=60, deadline=None)
@given(random_strokes())
def test_no_random_stroke_beats_the_speed_bound_or_the_energy_floor(case):
    blocks, s = case
    r = ss.float_orbit(blocks, [s.converted(float)])
    if r is None:
        return
    rate = ss.rate_extreme(s)
    bound = ss.speed_bound_strokes([b.mass for b in blocks], [rate])
    assert r.V <= float(bound) * (1 + 1e-9) + 1e-12
    X = r.com_distance
    if X > 1e-6:  # the works carry round-off of about 1e-15: relative to X, small
        floor = float(sum(b.f_fw for b in blocks)) / 20
        for cost in ("net", "positive", "absolute"):
            _, P = ss.measure(r, cost)
            assert P >= floor * (1 - 1e-9)


def _settings(evaluations: int) -> CrawlerSettings:
    return CrawlerSettings(starts=1, evaluations=evaluations)


@pytest.mark.parametrize("name", LENGTH_MODELS)
@pytest.mark.parametrize("problem", ["speed", "energy"])
def test_every_length_model_gets_a_forward_gait_verified_exactly(name, problem):
    m = load_model(name)
    own = m.strokes[0]
    E, _ = ss.stroke_excursion(own)
    limits = ss.StrokeLimits((float(E),), (2 * float(ss.rate_extreme(own)),))
    res = ss.solve_strokes(m, problem, limits, _settings(1500))
    r = res.run.result
    assert r.com_distance > 0
    assert res.run.route == "rational"
    err = max(abs(b - a) for a, b in zip(r.initial_state[1], r.final_state[1], strict=True))
    assert float(err) <= 1e-9
    for s in res.gait_model.strokes:
        assert ss.stroke_excursion(s)[0] <= Fraction(float(E))
        assert ss.rate_extreme(s) <= Fraction(limits.rate[0])
    # the model's own stroke is admissible: the answer is no worse than it
    base = ss.float_orbit(m.blocks, [own.converted(float)])
    V0, P0 = ss.measure(base)
    if problem == "speed":
        assert res.value >= V0 * (1 - 1e-9)
        assert res.bound is not None and res.value <= res.bound
    else:
        assert res.value <= P0 * (1 + 1e-9)
        assert res.bound is not None and res.value >= res.bound
    jsonschema.validate(res.as_json(), schemas.schema("optimize"))


def test_two_anchor_energy_meets_the_floor_and_the_json_follows_the_schema():
    res = ss.solve_strokes(
        load_model("two-anchor"), "energy", ss.StrokeLimits((0.5,)), _settings(300)
    )
    assert res.status == "optimal"  # the own stroke slides no block backward
    assert res.bound == pytest.approx(0.05, rel=0)
    out = res.as_json()
    jsonschema.validate(out, schemas.schema("optimize"))
    assert out["excursion"] == "at-most" and out["exact"] is True


def test_the_search_is_deterministic():
    m = load_model("isotropic-pair")
    lim = ss.StrokeLimits((0.5,), (0.5,))
    a = ss.optimize_strokes(m, "speed", lim, _settings(200), progress=False)
    b = ss.optimize_strokes(m, "speed", lim, _settings(200), progress=False)
    assert a[0] is not None and a[0].V == b[0].V and a[1] == b[1] == 200


def _found(name: str, limits: ss.StrokeLimits, evaluations: int = 200):
    m = load_model(name)
    g, used, starts = ss.optimize_strokes(m, "speed", limits, _settings(evaluations), False)
    assert g is not None
    shape = ss._shape(m, limits, None)
    sts = [ss._rational(shape, s, limits.L[k], shape.base[k]) for k, s in enumerate(g.strokes)]
    return m, g, ss.strokes_as_model(m, sts, Fraction(g.momentum)), (used, starts, 0.0)


def test_a_planted_disagreement_with_the_exact_route_is_refused():
    lim = ss.StrokeLimits((0.5,), (1.0,))
    m, g, gm, tally = _found("two-anchor", lim)
    ss.verify_strokes(m, gm, "speed", lim, g, tally)  # the honest one passes
    planted = replace(g, V=g.V * (1 + 1e-4))
    with pytest.raises(NoGaitFoundError, match="disagrees"):
        ss.verify_strokes(m, gm, "speed", lim, planted, tally)


def test_a_planted_excursion_beyond_L_is_refused():
    lim = ss.StrokeLimits((0.5,), (1.0,))
    m, g, gm, tally = _found("two-anchor", lim)
    tight = replace(lim, L=(0.4,))
    with pytest.raises(NoGaitFoundError, match="E_0 = .* > L"):
        ss.verify_strokes(m, gm, "speed", tight, g, tally)
    slow = replace(lim, rate=(0.5,))
    with pytest.raises(NoGaitFoundError, match="limit exceeded"):
        ss.verify_strokes(m, gm, "speed", slow, g, tally)


def test_the_speed_problem_needs_a_rate_limit_and_corners_no_force_limit():
    m = load_model("two-anchor")
    with pytest.raises(ParameterError, match="needs --rate-max"):
        ss.solve_strokes(m, "speed", ss.StrokeLimits((0.5,)))
    with pytest.raises(ParameterError, match="--f-u needs strokes of the rates form"):
        ss.solve_strokes(m, "energy", ss.StrokeLimits((0.5,), None, (1.0,)))


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ([], "needs --rate-max"),
        (["--rate-max", "0"], "--rate-max must be > 0"),
        (["--rate-max", "1,2"], "--rate-max takes one value or 1"),
    ],
)
def test_cli_errors_are_one_line_exit_2(extra, message):
    cmd = [sys.executable, "-m", "wormsym", "optimize", "--model", "two-anchor", "--problem",
           "speed", "--L", "1/2", "--fast", "--quiet", *extra]  # fmt: skip
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0]


def test_cli_json_of_a_length_model():
    cmd = [sys.executable, "-m", "wormsym", "optimize", "--model", "two-anchor", "--problem",
           "speed", "--L", "1/2", "--rate-max", "1", "--fast", "--quiet", "--json"]  # fmt: skip
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    jsonschema.validate(out, schemas.schema("optimize"))
    assert out["bound"] == 0.5 and out["value"] <= 0.5 and out["V"] > 0


def test_a_force_limit_holds_exactly_on_a_rates_stroke():
    """The own stroke of smooth-anchor needs |f| up to 0.6 (the front's mass 1 times the
    stroke's acceleration 1/2, plus its friction 1/10, while the rear holds); under
    f_u = 1/5 the answer stays within it, exactly, without impulses."""
    m = load_model("smooth-anchor")
    own = ss.float_orbit(m.blocks, [m.strokes[0].converted(float)])
    assert max(-own.force_extrema(0)[0], own.force_extrema(0)[1]) > 0.5
    res = ss.solve_strokes(m, "energy", ss.StrokeLimits((0.5,), None, (0.2,)), _settings(400))
    r = res.run.result
    lo, hi = r.force_extrema(0)
    assert Fraction(-1, 5) <= lo and hi <= Fraction(1, 5)
    assert not r.impulses and r.com_distance > 0
