"""MuJoCo's spring models (:mod:`wormsym.peers.mujoco_springs`) against the verified route.

MuJoCo is approximate (soft friction constraint, one-step lag of the asymmetric bound, time
stepping), so the checks are what it gets right at its default setting and that a finer,
stiffer setting gets closer, with stated tolerances; the reference's enclosures are far
narrower than any of them.
"""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.slow  # a peer (MuJoCo): pytest -m "not slow" skips it

mujoco = pytest.importorskip("mujoco", reason="MuJoCo is an optional peer (pip install '.[peers]')")
pytest.importorskip("flint", reason="python-flint (the verified extra) is not installed")

from wormsym.model.crawler import load_model  # noqa: E402
from wormsym.peers.mujoco_springs import (  # noqa: E402
    compare_springs,
    run_springs,
    spring_reference,
)
from wormsym.peers.mujoco_worm import DEFAULT, Setting  # noqa: E402


@pytest.fixture(scope="module", params=["spring-pair", "capsule"])
def case(request):
    model = load_model(request.param)
    return model, spring_reference(model, 2)


def test_the_reference_is_far_narrower_than_mujocos_error(case):
    model, ref = case
    assert ref.radius < 1e-18
    # X is the mass-weighted mean of the displacements over a period
    masses = np.array([float(b.mass) for b in model.blocks])
    x0 = np.array([float(c) for c in model.x0])
    assert np.isclose(ref.X[0], masses @ (ref.x_end[0] - x0) / masses.sum(), rtol=1e-12)


def test_default_setting_and_a_finer_one_against_the_verified_route(case):
    model, ref = case
    c0 = compare_springs(run_springs(model, DEFAULT, 2), ref)
    # at MuJoCo's defaults the state is right to a few 1e-2 (measured: 2e-3 on
    # spring-pair, 5e-2 on capsule, whose first-period X is small)
    assert c0["x_err"] < 0.1 and c0["v_err"] < 0.1
    fine = Setting("fine", 1e-3, solreffriction="0.002 1", solimpfriction="0.9999 0.9999 0.001")
    c1 = compare_springs(run_springs(model, fine, 2), ref)
    assert c1["x_err"] < c0["x_err"] and c1["X_rel"] < c0["X_rel"]
    assert c0["steps_per_period"] == 2000 and c1["steps_per_period"] == 4000
