"""CasADi peer: no local IPOPT solution of the transcribed problem beats wormsym's bound."""

from __future__ import annotations

import numpy as np
import pytest

from wormsym.model.params import Constants
from wormsym.optimize import bounds

pytestmark = pytest.mark.slow  # a peer (CasADi/MuJoCo): pytest -m "not slow" skips it

casadi = pytest.importorskip("casadi", reason="casadi is missing (install the peers extra)")

from wormsym.peers.casadi_worm import InitialGuess, solve  # noqa: E402

P = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0)


@pytest.mark.parametrize("seed", [0, 1])
def test_speed_solutions_respect_the_proved_bound(seed):
    r = solve("speed", Constants(**P, L=45.0), N=30, seed=seed)
    if r.success:
        assert r.value <= bounds.speed_bound_all(P["T"], r.E, P["f_bw"], P["f_fw"], P["f_u"])
        assert abs(r.E - 45.0) <= 1e-6 * 45.0


def test_energy_solution_respects_the_floor():
    r = solve("energy", Constants(**P, L=25.0), N=20, seed=0)
    if r.success:
        # the transcription's dissipation is f_fw h sum w+ + f_bw h sum w-, >= 2 f_fw X
        assert r.value >= bounds.energy_floor(P["T"], P["f_fw"]) * (1 - 1e-6)


def test_a_given_guess_is_used_and_its_shape_checked():
    r = solve("speed", Constants(**P, L=45.0), N=20, seed=0)
    assert r.velocities is None or r.velocities.shape == (2, 21)
    if r.success:
        # restarted from its own solution (another seed's random guess ignored), IPOPT stays
        d = np.concatenate([[0.0], np.cumsum(r.velocities[1, 1:] - r.velocities[0, 1:]) * 0.5])
        guess = InitialGuess(f=r.forces, w=r.velocities, d=d)
        again = solve("speed", Constants(**P, L=45.0), N=20, seed=7, guess=guess)
        assert again.success
        assert again.value == pytest.approx(r.value, rel=1e-3)
        assert again.value <= bounds.speed_bound_all(
            P["T"], again.E, P["f_bw"], P["f_fw"], P["f_u"]
        )
    with pytest.raises(ValueError, match="guess.f must have shape"):
        solve("speed", Constants(**P, L=45.0), N=20, guess=InitialGuess(f=np.zeros(19)))


def test_an_unknown_problem_or_excursion_is_refused():
    with pytest.raises(ValueError, match="problem must be one of"):
        solve("sped", Constants(**P, L=45.0), N=10)
    with pytest.raises(ValueError, match="excursion one of"):
        solve("speed", Constants(**P, L=45.0), excursion="atmost", N=10)
