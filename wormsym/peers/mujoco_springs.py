"""A crawler with springs and dampers in MuJoCo, measured against the verified route.

The model is exported as ``wormsym export-model --mjcf`` writes it
(:func:`wormsym.peers.mujoco_worm.crawler_xml`: bodies on x-slide joints, each link a
fixed tendon with MuJoCo's passive spring or damper, the dry friction as the joints'
``frictionloss``) and stepped by :func:`wormsym.peers.mujoco_worm.drive_chain` (the
asymmetric friction as a bound rewritten before every step from the block's velocity).
The reference is wormsym's ``verified`` route (:mod:`wormsym.simulate.verified`): every
state at a period's end is an enclosure far narrower than any error measured here, so the
errors below are MuJoCo's own, not a difference of two approximations.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from wormsym.model.crawler import Crawler
from wormsym.peers.mujoco_worm import Setting, crawler_xml, drive_chain
from wormsym.simulate.crawler import simulate_model

__all__ = ["SpringReference", "SpringRun", "spring_reference", "run_springs", "compare_springs"]


@dataclass(frozen=True)
class SpringReference:
    """The verified route's values over ``periods`` periods from the model's initial state.

    Attributes
    ----------
    X : numpy.ndarray
        Per period, the centre of mass's displacement (the enclosures' midpoints).
    x_end, v_end : numpy.ndarray
        ``(periods, N)``: positions and velocities at each period's end (midpoints).
    radius : float
        The largest radius of any of those enclosures (they hold the true values).
    seconds_per_period : float
        Wall time of the verified route per period.
    """

    X: np.ndarray
    x_end: np.ndarray
    v_end: np.ndarray
    radius: float
    seconds_per_period: float


def spring_reference(model: Crawler, periods: int, digits: int = 20) -> SpringReference:
    """Simulate ``model`` on the verified route for ``periods`` periods (``digits`` digits)."""
    t = time.perf_counter()
    run = simulate_model(model, periods=periods, route="verified", digits=digits)
    seconds = (time.perf_counter() - t) / periods
    X, xs, vs, rad = [], [], [], 0.0
    for res in run.history:
        enc = res.enclosed
        X.append(float(enc["X"].mid()))
        xs.append([float(b.mid()) for b in enc["x_end"]])
        vs.append([float(b.mid()) for b in enc["v_end"]])
        balls = [enc["X"], *enc["x_end"], *enc["v_end"]]
        rad = max(rad, *(float(b.rad()) for b in balls))
    return SpringReference(np.array(X), np.array(xs), np.array(vs), rad, seconds)


@dataclass(frozen=True)
class SpringRun:
    """MuJoCo over ``periods`` periods of a crawler with links, at one setting.

    Attributes
    ----------
    setting : wormsym.peers.mujoco_worm.Setting
        The options.
    X : numpy.ndarray
        Per period, the centre of mass's displacement.
    x_end, v_end : numpy.ndarray
        ``(periods, N)``: positions and velocities at each period's end.
    seconds_per_period : float
        Wall time of the stepping loop per period.
    steps_per_period : int
        ``T / timestep``.
    """

    setting: Setting
    X: np.ndarray
    x_end: np.ndarray
    v_end: np.ndarray
    seconds_per_period: float
    steps_per_period: int


def run_springs(model: Crawler, setting: Setting, periods: int) -> SpringRun:
    """Step MuJoCo through ``periods`` periods of ``model`` from its keyframe ``initial``."""
    import mujoco

    mj = mujoco.MjModel.from_xml_string(crawler_xml(model, setting))
    data = mujoco.MjData(mj)
    mujoco.mj_resetDataKeyframe(mj, data, 0)
    mujoco.mj_forward(mj, data)
    masses = np.array([float(b.mass) for b in model.blocks])
    X, xs, vs = [], [], []
    t = time.perf_counter()
    for _ in range(periods):
        q = drive_chain(mj, data, model, periods=1)
        X.append(float(masses @ (q[-1] - q[0]) / masses.sum()))
        xs.append(list(data.qpos))
        vs.append(list(data.qvel))
    seconds = (time.perf_counter() - t) / periods
    steps = int(round(float(model.period) / setting.timestep))
    return SpringRun(setting, np.array(X), np.array(xs), np.array(vs), seconds, steps)


def compare_springs(run: SpringRun, ref: SpringReference) -> dict[str, float]:
    """MuJoCo's errors against the verified route, worst period.

    Returns ``X_rel`` (relative error of ``X``, also that of ``V = X / T``), ``x_err`` and
    ``v_err`` (the largest ``|x_i - x_i^verified|``, ``|v_i - v_i^verified|`` at a period
    end; they accumulate), ``seconds_per_period`` and ``steps_per_period``.
    """
    K = len(run.X)
    return {
        "X_rel": float(np.max(np.abs(run.X - ref.X[:K]) / np.abs(ref.X[:K]))),
        "x_err": float(np.max(np.abs(run.x_end - ref.x_end[:K]))),
        "v_err": float(np.max(np.abs(run.v_end - ref.v_end[:K]))),
        "seconds_per_period": run.seconds_per_period,
        "steps_per_period": float(run.steps_per_period),
    }
