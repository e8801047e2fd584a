"""Wave gaits as model data (wormsym.model.waves): forces, periodicity, energy floor.

Expected values come from the gait's statement and the friction law, not from the
code under test: the force on block ``b`` is ``f_{b-1} - f_b`` (computed here from the
levels), and a gait in which no block slides backward dissipates ``f_fw`` per unit of
forward sliding, so its work per distance is ``N f_fw`` for unit masses.
"""

from fractions import Fraction

import pytest
from hypothesis import given
from hypothesis import strategies as st

from wormsym.model import crawler, waves
from wormsym.model.params import ParameterError
from wormsym.simulate import crawler as runner

F = Fraction


def block_forces(levels, n, s):
    """Force on every block in slot ``s``: ``f_{b-1} - f_b`` (the chain's sign)."""
    return [
        (levels[b - 1][s] if b >= 1 else 0) - (levels[b][s] if b <= n - 2 else 0) for b in range(n)
    ]


@pytest.mark.parametrize("n", range(2, 9))
def test_block_forces_are_one_profile_shifted(n):
    A = F(7, 10)
    lv = waves.block_wave_levels(n, A)
    assert len(lv) == n - 1 and all(len(r) == n for r in lv)
    for s in range(n):
        fb = block_forces(lv, n, s)
        assert fb == [A if b == s else -A / (n - 1) for b in range(n)]
        assert sum(fb) == 0


@pytest.mark.parametrize("n", range(2, 7))
def test_block_wave_is_periodic_with_equal_excursions(n):
    run = runner.simulate_model(waves.block_wave(n))
    r = run.result
    assert run.periodic and r.period_error == 0  # exact arithmetic
    disp = r.block_displacement
    assert all(d == disp[0] for d in disp) and disp[0] > 0
    E = [e["d_max"] - e["d_min"] for e in map(r.excursion_extrema, range(n - 1))]
    assert all(e == E[0] for e in E) and E[0] > 0
    # no backward sliding: dissipation = f_fw * X per block
    assert sum(r.actuator_work) == n * F(1, 10) * r.com_distance
    assert all(m["state"] != "backward" for i in range(n) for m in r.modes(i))


@given(
    n=st.integers(2, 5),
    ff=st.fractions(F(1, 20), F(1, 2), max_denominator=20),
    ratio=st.fractions(F(1), F(5), max_denominator=10),
    push_rel=st.fractions(F(11, 10), F(4), max_denominator=10),
    slot=st.fractions(F(1, 4), F(3), max_denominator=8),
    mass=st.fractions(F(1, 2), F(3), max_denominator=8),
)
def test_block_wave_energy_floor_on_random_points(n, ff, ratio, push_rel, slot, mass):
    fb = ff * ratio
    push = min(ff * push_rel, (n - 1) * fb)  # A > f_fw moves a block; A/(N-1) <= f_bw holds
    if push <= ff:
        push = ff * F(11, 10)
        fb = max(fb, push / (n - 1))
    run = runner.simulate_model(waves.block_wave(n, push, slot, mass, ff, fb))
    r = run.result
    assert run.periodic and r.period_error == 0
    assert r.com_distance > 0
    assert sum(r.actuator_work) == n * ff * r.com_distance


def test_push_below_forward_friction_moves_nothing():
    r = runner.simulate_model(waves.block_wave(3, push=F(1, 10))).result
    assert r.com_distance == 0 and all(w == 0 for w in r.actuator_work)


def test_builtin_wave_5_is_the_block_wave():
    assert crawler.load_model("wave-5").actuators == waves.block_wave(5).actuators
    assert crawler.load_model("wave-5").blocks == waves.block_wave(5).blocks


@pytest.mark.parametrize("n", (3, 4, 5))
def test_actuator_wave_moves_blocks_unequally(n):
    """The contrast: the same profile on every actuator lets the end excursions drift."""
    m = waves.actuator_wave(n)
    prof = [v for _, v in m.actuators[0].segments]
    for k, a in enumerate(m.actuators):
        assert [v for _, v in a.segments] == [prof[(s - k) % 4] for s in range(4)]
    r = runner.simulate_model(m, periods=3).result
    disp = r.block_displacement
    assert len(set(disp)) > 1  # unequal distances
    assert r.period_error > 0


@pytest.mark.parametrize(
    ("call", "msg"),
    [
        (lambda: waves.block_wave(1), "N >= 2"),
        (lambda: waves.block_wave(True), "N >= 2"),
        (lambda: waves.block_wave(3, push=0), "push must be > 0"),
        (lambda: waves.block_wave(3, slot=-1), "slot must be > 0"),
        (lambda: waves.block_wave(3, f_fw=2, f_bw=1), "0 < f_fw <= f_bw"),
        (lambda: waves.block_wave(3, mass=0), "mass must be > 0"),
        (lambda: waves.block_wave(3, push="x"), "push must be a number"),
        (lambda: waves.actuator_wave(3, profile=()), "at least one slot"),
        (lambda: waves.actuator_wave(3, profile=(1, "inf")), "finite"),
    ],
)
def test_bad_wave_parameters(call, msg):
    with pytest.raises(ParameterError, match=msg):
        call()
