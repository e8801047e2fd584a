"""CasADi peer: no local IPOPT solution of the transcribed problem beats wormsym's bound."""

from __future__ import annotations

import pytest

from wormsym.optimize import bounds

casadi = pytest.importorskip("casadi", reason="casadi is missing (install the peers extra)")

from wormsym.peers.casadi_worm import solve  # noqa: E402

P = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0)


@pytest.mark.parametrize("seed", [0, 1])
def test_speed_solutions_respect_the_certified_bound(seed):
    r = solve("speed", L=45.0, N=30, seed=seed, **P)
    if r.success:
        assert r.value <= bounds.speed_bound_all(P["T"], r.E, P["f_bw"], P["f_fw"], P["f_u"])
        assert abs(r.E - 45.0) <= 1e-6 * 45.0


def test_energy_solution_respects_the_floor():
    r = solve("energy", L=25.0, N=20, seed=0, **P)
    if r.success:
        # the transcription's dissipation is f_fw h sum w+ + f_bw h sum w-, >= 2 f_fw X
        assert r.value >= bounds.energy_floor(P["T"], P["f_fw"]) * (1 - 1e-6)
