"""MuJoCo's two-piece worm (:mod:`wormsym.peers.mujoco_worm`) against the exact simulator.

MuJoCo is approximate (soft friction constraint, one-step lag of the asymmetric bound), so
the checks are what it does get right at its default setting, with stated tolerances, and
the measurement code's invariants against the exact route (independent of MuJoCo).
"""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.slow  # a peer (CasADi/MuJoCo): pytest -m "not slow" skips it

mujoco = pytest.importorskip("mujoco", reason="MuJoCo is an optional peer (pip install '.[peers]')")

from wormsym.peers.mujoco_worm import DEFAULT, Setting, compare, model_xml, reference, run  # noqa: E402


@pytest.fixture(scope="module")
def ref():
    return reference(2)


def test_reference_is_periodic_and_has_stuck_phases(ref):
    # the exact route: the same X and work every period, one stuck phase per block
    assert np.allclose(ref.X, ref.X[0], rtol=1e-12)
    assert np.allclose(ref.W, ref.W[0], rtol=1e-12)
    assert all(len(s) == 1 and s[0][1] > s[0][0] for s in ref.stuck)


def test_model_is_two_unit_masses_without_gravity():
    m = mujoco.MjModel.from_xml_string(model_xml(DEFAULT))
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    assert np.allclose(M, np.eye(2))
    assert np.allclose(m.opt.gravity, 0) and m.opt.timestep == 0.002


def test_default_setting_against_exact(ref):
    r = run(DEFAULT, 2, ref.stuck)
    c = compare(r, ref)
    # what MuJoCo gets right at its defaults: X (and V = X/T) within 1 %, work within 3 %
    assert c["X_rel"] < 1e-2
    assert c["W_rel"] < 3e-2
    # the soft friction constraint creeps where the exact route is stuck (measured: ~3e-4)
    assert c["creep"] > 1e-6
    # the measurement's invariants: X is the mean of the block displacements over a period
    assert r.X.shape == (2,) and r.creep.shape == (2, 2)
    assert np.isclose(r.X[-1] * 2, r.y_end[-1][0] + r.y_end[-1][1] - r.y_end[0][0] - r.y_end[0][1])


def test_stiff_friction_creeps_less(ref):
    stiff = Setting("stiff", 1e-3, solreffriction="0.002 1", solimpfriction="0.9999 0.9999 0.001")
    c0 = compare(run(DEFAULT, 1, ref.stuck), ref)
    c1 = compare(run(stiff, 1, ref.stuck), ref)
    assert c1["creep"] < c0["creep"] and c1["X_rel"] < c0["X_rel"]


def test_timestep_must_divide_period(ref):
    with pytest.raises(ValueError, match="divide the period"):
        run(Setting("bad", 0.003), 1, ref.stuck)


# -- export-model --mjcf: crawler models in MuJoCo -------------------------------------------


@pytest.mark.parametrize("name", ["inchworm", "paper", "wave-5"])
def test_exported_model_loads_and_runs_one_period(name, tmp_path, capsys):
    from wormsym.app.cli import main
    from wormsym.model import crawler
    from wormsym.peers.mujoco_worm import drive_chain
    from wormsym.simulate import crawler as runner

    out = tmp_path / f"{name}.xml"
    assert main(["export-model", "--model", name, "--mjcf", str(out)]) == 0
    assert capsys.readouterr().out.strip() == str(out)
    m = crawler.load_model(name)
    mj = mujoco.MjModel.from_xml_path(str(out))
    assert mj.nbody == m.n + 1 and mj.nv == m.n and np.allclose(mj.opt.gravity, 0)
    assert np.allclose(mj.body_mass[1:], [float(b.mass) for b in m.blocks])
    assert np.allclose(mj.dof_frictionloss, [float(b.f_bw) for b in m.blocks])
    d = mujoco.MjData(mj)
    mujoco.mj_resetDataKeyframe(mj, d, mj.key("initial").id)
    assert np.allclose(d.qpos, [float(x) for x in m.x0])
    assert np.allclose(d.qvel, [float(v) for v in m.v0])
    q = drive_chain(mj, d, m, periods=1)
    assert q.shape == (int(round(float(m.period) / mj.opt.timestep)) + 1, m.n)
    # one period against the exact simulator: MuJoCo's soft, symmetric-bound friction
    # (rewritten each step) lands within 1 % of every block's displacement and of X
    exact = runner.simulate_model(m, periods=1).result
    disp = q[-1] - q[0]
    want = np.array([float(c) for c in exact.block_displacement])
    np.testing.assert_allclose(disp, want, rtol=1e-2, atol=1e-2 * np.abs(want).max())
    w = np.array([float(b.mass) for b in m.blocks])
    X = float(w @ disp / w.sum())
    assert X == pytest.approx(float(exact.com_distance), rel=1e-2)


def test_exported_model_keeps_the_chapter_11_worm(tmp_path):
    from wormsym.model import crawler
    from wormsym.peers.mujoco_worm import EXPORT_NOTE, crawler_xml

    xml = crawler_xml(crawler.load_model("paper"), DEFAULT)
    assert xml.startswith(f"<!-- {EXPORT_NOTE} -->") and "symmetric" in EXPORT_NOTE
    # the same bodies and options as the comparison's worm (model_xml), plus a keyframe
    body = model_xml(DEFAULT).split("<worldbody>")[1].split("</worldbody>")[0]
    assert body in xml and '<key name="initial"' in xml


def test_export_model_errors_are_one_line(tmp_path, capsys):
    from wormsym.app.cli import main

    target = tmp_path / "t.xml"
    target.write_text("keep")
    (tmp_path / "l.xml").symlink_to(target)
    for args, needle in (
        (["--model", "inchworm", "--mjcf", str(tmp_path / "m.json")], ".xml"),
        (["--model", "inchworm", "--mjcf", str(tmp_path / "no" / "m.xml")], "does not exist"),
        (["--model", "inchworm", "--mjcf", str(tmp_path / "l.xml")], "symbolic link"),
        (["--model", "nosuch", "--mjcf", str(tmp_path / "m.xml")], "no built-in model"),
    ):
        rc = main(["export-model", *args])
        out, err = capsys.readouterr()
        assert rc == 2 and out == "" and err.count("\n") == 1 and needle in err, err
        assert err.startswith("wormsym export-model: error: ")
    assert target.read_text() == "keep"


def test_spring_pair_in_mujoco_against_wormsym():
    """A spring and a damper as fixed tendons: MuJoCo's motion against the ivp route.

    Two frictionless blocks (masses 1 and 3) on a spring (k = 4, rest length 1) and a
    damper (c = 1/5), released stretched by 1/2: no friction, so MuJoCo's soft friction
    constraint plays no part, and what is compared is its integration of the tendons'
    passive forces (semi-implicit Euler, timestep 1e-4) over two periods.
    """
    from fractions import Fraction as R

    from wormsym.model.crawler import Actuator, Block, Crawler, Link
    from wormsym.peers.mujoco_worm import LINKS_NOTE, crawler_xml, drive_chain
    from wormsym.simulate.crawler import simulate_model

    T = R(2) * R(27207, 10000)  # about two periods 2 pi sqrt(mu / k) = 2.7207
    m = Crawler(
        "spring pair",
        T,
        (Block(1, 0, 0), Block(3, 0, 0)),
        (Actuator(((T, R(0)),)),),
        (R(0), R(3, 2)),
        (R(0), R(0)),
        links=(Link("spring", (0, 1), R(4), R(1)), Link("damper", (0, 1), damping=R(1, 5))),
    )
    setting = Setting("fine", 1e-4)
    xml = crawler_xml(m, setting)
    assert LINKS_NOTE in xml and '<fixed name="spring0" stiffness="4" springlength="1">' in xml
    mj = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(mj)
    mujoco.mj_resetDataKeyframe(mj, data, 0)
    q = drive_chain(mj, data, m)
    ref = simulate_model(m, periods=1, route="ivp", rtol=1e-12).result
    (x_end, _) = ref.final_state
    # first order in the timestep: measured 1.3e-7 at 1e-4 (2.5e-7 at 2e-4, 6.2e-8 at 5e-5)
    np.testing.assert_allclose(q[-1], x_end, atol=1e-5)
    # the motion is not trivial: the damper took a share of the spring's energy
    assert ref.spring_energy_change + ref.kinetic_energy_change < -0.05
    d = q[:, 1] - q[:, 0]
    assert d.min() < 1.0 < d.max()


def test_length_actuators_export_as_position_servos_on_tendons():
    from wormsym.model import crawler
    from wormsym.peers.mujoco_worm import STROKES_NOTE, crawler_xml, drive_strokes
    from wormsym.simulate.crawler import simulate_model

    m = crawler.load_model("two-anchor")
    xml = crawler_xml(m, Setting("fine", 1e-3))
    assert STROKES_NOTE in xml and '<position name="stroke0" tendon="len0"' in xml
    mj = mujoco.MjModel.from_xml_string(xml)
    assert (mj.nu, mj.ntendon) == (1, 1)
    data = mujoco.MjData(mj)
    mujoco.mj_resetDataKeyframe(mj, data, 0)
    q = drive_strokes(mj, data, m, periods=3)
    n = round(float(m.period) / 1e-3)
    ref = simulate_model(m, periods=3).result
    # the servo tracks the stroke (a stiff spring: measured max |d - stroke| = 9.5e-3, at
    # the corners, where the rate jumps and the servo lags) ...
    u = (np.arange(len(q)) * 1e-3) % 2
    stroke = np.where(u < 1, 1 + u / 2, 1.5 - (u - 1) / 2)
    assert np.max(np.abs(q[:, 1] - q[:, 0] - stroke)) < 2e-2
    # ... and the crawler advances a per period: measured 0.49875 against the exact 1/2
    # (the soft friction constraint creeps, as for the force-driven worm)
    assert abs((q[3 * n, 0] - q[2 * n, 0]) - float(ref.block_displacement[0])) < 5e-3
