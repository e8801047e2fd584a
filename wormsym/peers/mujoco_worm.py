"""The paper's two-piece worm in MuJoCo, measured against the exact simulator.

What a roboticist would build instead of :mod:`wormsym.simulate`: two bodies of unit mass
on slide joints along ``x`` (no gravity, no contact geometry), the dry friction as the
joints' ``frictionloss``, the actuator force as ``data.qfrc_applied`` (``+f`` on block 2,
``-f`` on block 1, the paper's sign of ``eqn_dyn``).

The asymmetry. MuJoCo's ``frictionloss`` is symmetric: one bound ``|F| <= f`` in both
directions. The paper's law ``eqn_friction`` resists forward sliding with ``f_fw`` and
backward sliding with ``f_bw``. It is represented here by rewriting
``model.dof_frictionloss[i]`` before every step from block ``i``'s velocity at the start of
the step: ``f_fw`` if the block moves forward, ``f_bw`` if it moves backward, and, at rest
(``|v| <= v_eps``), the bound on the side the net applied force pushes toward (``f_fw`` for
a forward push, ``f_bw`` for a backward one: the static threshold in that direction). The
trade-off: the bound lags by one step (a block whose velocity changes sign inside a step
gets the other side's bound for that step), and the choice at rest rests on the sign of
a soft constraint's small residual velocity; the bound itself is still MuJoCo's soft
(regularised) friction constraint, so a block that should be stuck creeps.

The force is piecewise constant with breaks that do not fall on the time grid; each step
applies the force's mean over the step (so every step receives the exact impulse of the
force; sampling ``f(t)`` at the step start would add a first-order error at each break).
Work per period is ``sum_steps f_step * (dx2 - dx1)`` over the discrete trajectory.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from wormsym.design import EXAMPLE_POINT, EvaluationOptions, build_gait
from wormsym.simulate import simulate

__all__ = [
    "DEFAULT",
    "EXPORT_NOTE",
    "LINKS_NOTE",
    "STROKES_NOTE",
    "TIGHT",
    "MujocoRun",
    "Reference",
    "Setting",
    "compare",
    "crawler_xml",
    "drive_chain",
    "drive_strokes",
    "model_xml",
    "step_mean_force",
    "reference",
    "run",
    "tendons_xml",
    "strokes_xml",
]


@dataclass(frozen=True)
class Setting:
    """MuJoCo options for one run (``None`` keeps MuJoCo's default).

    Attributes
    ----------
    name : str
        Label in the table.
    timestep : float
        ``option/timestep`` (MuJoCo's default 0.002).
    solver : str or None
        ``"Newton"``, ``"CG"`` or ``"PGS"`` (default Newton).
    iterations : int or None
        ``option/iterations`` (default 100).
    tolerance : float or None
        ``option/tolerance`` (default 1e-8).
    noslip_iterations : int or None
        ``option/noslip_iterations`` (default 0).
    solreffriction, solimpfriction : str or None
        The joints' friction-loss constraint softness (defaults ``"0.02 1"`` and
        ``"0.9 0.95 0.001 0.5 2"``): a stiffer constraint creeps less.
    """

    name: str
    timestep: float = 0.002
    solver: str | None = None
    iterations: int | None = None
    tolerance: float | None = None
    noslip_iterations: int | None = None
    solreffriction: str | None = None
    solimpfriction: str | None = None

    def option_attributes(self) -> str:
        """The ``<option>`` attributes of this setting."""
        parts = [f'timestep="{self.timestep!r}"', 'gravity="0 0 0"']
        if self.solver is not None:
            parts.append(f'solver="{self.solver}"')
        if self.iterations is not None:
            parts.append(f'iterations="{self.iterations}"')
        if self.tolerance is not None:
            parts.append(f'tolerance="{self.tolerance!r}"')
        if self.noslip_iterations is not None:
            parts.append(f'noslip_iterations="{self.noslip_iterations}"')
        return " ".join(parts)


#: MuJoCo's defaults (timestep 0.002, Newton, 100 iterations, tolerance 1e-8, no noslip).
DEFAULT = Setting("default")
#: The tightest setting run here: timestep 1e-5, Newton, tolerance 1e-12, 1000 iterations,
#: and a stiff friction-loss constraint (``solreffriction`` time constant 2 timesteps,
#: ``solimpfriction`` 0.9999). (``noslip_iterations`` at MuJoCo's default softness makes
#: X worse, not better: bench/mujoco_table.md.)
TIGHT = Setting("tight", 1e-5, "Newton", 1000, 1e-12, None, "0.00002 1", "0.9999 0.9999 0.001")


def _xml_number(x: float) -> str:
    x = float(x)
    return str(int(x)) if x.is_integer() and abs(x) < 1e15 else repr(x)


def model_xml(
    setting: Setting,
    f_bw: float | Sequence[float] = 1.0,
    masses: Sequence[float] = (1.0, 1.0),
    name: str = "two-piece worm",
    initial: tuple[Sequence[float], Sequence[float]] | None = None,
) -> str:
    """MJCF of the worm: masses on x-slide joints, no gravity, no contacts.

    Parameters
    ----------
    setting : Setting
        The ``<option>`` and the friction constraint's softness.
    f_bw : float or sequence of float
        Each joint's ``frictionloss`` (one value for all blocks, or one per block): the
        larger, backward, bound; :func:`run` and :func:`drive_chain` rewrite it every step.
    masses : sequence of float
        One body per block, rear to front (default the paper's two unit masses).
    name : str
        The ``<mujoco model>`` name.
    initial : (x, v), optional
        A keyframe ``initial`` with these positions and velocities.
    """
    n = len(masses)
    bounds = [float(f_bw)] * n if isinstance(f_bw, int | float) else [float(b) for b in f_bw]
    if len(bounds) != n:
        raise ValueError(f"f_bw needs one value per block ({n}), got {len(bounds)}")
    soft = ""
    if setting.solreffriction is not None:
        soft += f' solreffriction="{setting.solreffriction}"'
    if setting.solimpfriction is not None:
        soft += f' solimpfriction="{setting.solimpfriction}"'
    bodies = []
    for i, (m, fb) in enumerate(zip(masses, bounds, strict=True), start=1):
        bodies.append(
            f'<body name="block{i}">'
            f'<joint name="x{i}" type="slide" axis="1 0 0" frictionloss="{fb!r}"{soft}/>'
            f'<inertial pos="0 0 0" mass="{_xml_number(m)}" diaginertia="1 1 1"/>'
            '<geom type="sphere" size="0.1" contype="0" conaffinity="0"/>'
            "</body>"
        )
    key = ""
    if initial is not None:
        x, v = initial
        key = (
            f'<keyframe><key name="initial" qpos="{" ".join(repr(float(c)) for c in x)}" '
            f'qvel="{" ".join(repr(float(c)) for c in v)}"/></keyframe>'
        )
    return (
        f'<mujoco model="{name}"><option {setting.option_attributes()}/>'
        f"<worldbody>{''.join(bodies)}</worldbody>{key}</mujoco>"
    )


#: what an exported model says about itself (an XML comment at its top)
EXPORT_NOTE = (
    "Exported by wormsym export-model: one body per block on an x-slide joint, no gravity, "
    "no contacts. Dry friction is the joints' frictionloss, which MuJoCo makes symmetric "
    "(one bound |F| <= frictionloss both ways) and soft (a regularised constraint: a block "
    "that should be stuck creeps). frictionloss here is each block's backward bound f_bw; "
    "the asymmetric law (f_fw forward, f_bw backward) needs the bound rewritten every step "
    "from the block's velocity (wormsym.peers.mujoco_worm.drive_chain). The actuators are "
    "not MJCF actuators: actuator k applies +f_k to block k+1 and -f_k to block k through "
    "qfrc_applied, each step the force's mean over the step."
)


#: what an exported model with springs or dampers adds to :data:`EXPORT_NOTE`
LINKS_NOTE = (
    "Each spring and damper between blocks i and j is a fixed tendon of length "
    "x_j - x_i (joint x{j+1} with coef 1, joint x{i+1} with coef -1: the bodies sit at the "
    "origin, so a slide joint's qpos is the block's position) with MuJoCo's passive tendon "
    "spring and damper: stiffness k with springlength the rest length, or damping c."
)


def tendons_xml(model) -> str:
    """The ``<tendon>`` element of a crawler's springs and dampers ('' without links).

    A link between blocks ``i`` and ``j`` is a ``<fixed>`` tendon whose length is
    ``x_j - x_i`` (the joints ``x{j+1}`` with ``coef = 1`` and ``x{i+1}`` with ``coef =
    -1``); MuJoCo's passive tendon force ``-stiffness (length - springlength) - damping
    length'`` then acts on ``x_j`` and its opposite on ``x_i``: the model's
    ``k (d - rest_length)`` on block ``i`` and ``c d'`` (:class:`wormsym.model.crawler.Link`).
    """
    if not model.links:
        return ""
    out = []
    for k, lk in enumerate(model.links):
        i, j = lk.blocks
        if lk.kind == "spring":
            attrs = (
                f'stiffness="{_xml_number(lk.stiffness)}" '
                f'springlength="{_xml_number(lk.rest_length)}"'
            )
        else:
            attrs = f'damping="{_xml_number(lk.damping)}"'
        out.append(
            f'<fixed name="{lk.kind}{k}" {attrs}>'
            f'<joint joint="x{j + 1}" coef="1"/><joint joint="x{i + 1}" coef="-1"/></fixed>'
        )
    return f"<tendon>{''.join(out)}</tendon>"


#: what an exported model with length actuators says instead of the actuator sentence
STROKES_NOTE = (
    "The actuators prescribe lengths (wormsym kind = 'length'): length actuator k is a "
    "fixed tendon len{k} of length x_{k+1} - x_k (the bodies sit at the origin) driven by "
    "a MuJoCo position servo (actuator stroke{k}, kp and kv below) whose ctrl is to be set "
    "each step to the stroke d_k(t); a stiff servo approximates the prescribed length, "
    "and its force approximates the actuator force that wormsym reports."
)
#: the position servo's gains of an exported length actuator (per unit of the blocks'
#: total mass: a time constant of about 0.01 and critical damping)
STROKE_KP, STROKE_KV = 1e4, 2e2


def strokes_xml(model) -> str:
    """The ``<tendon>`` and ``<actuator>`` elements of a model's length actuators.

    Length actuator ``k`` is a ``<fixed>`` tendon ``len{k}`` (``x_{k+1} - x_k``) with a
    ``<position>`` servo ``stroke{k}`` on it (``kp``, ``kv`` scaled by the total mass).
    """
    M = float(sum(b.mass for b in model.blocks))
    tendons, servos = [], []
    for k in range(model.n - 1):
        tendons.append(
            f'<fixed name="len{k}"><joint joint="x{k + 2}" coef="1"/>'
            f'<joint joint="x{k + 1}" coef="-1"/></fixed>'
        )
        servos.append(
            f'<position name="stroke{k}" tendon="len{k}" kp="{_xml_number(STROKE_KP * M)}" '
            f'kv="{_xml_number(STROKE_KV * M)}"/>'
        )
    return f"<tendon>{''.join(tendons)}</tendon><actuator>{''.join(servos)}</actuator>"


def crawler_xml(model, setting: Setting = DEFAULT) -> str:
    """MJCF of an N-block crawler model (:class:`wormsym.model.crawler.Crawler`).

    The chapter-11 worm's builder (:func:`model_xml`) with the model's masses, each
    block's ``f_bw`` as its ``frictionloss`` (0 for a frictionless block), its springs
    and dampers as fixed tendons (:func:`tendons_xml`) and its initial state as the
    keyframe ``initial``; an XML comment (:data:`EXPORT_NOTE`, with :data:`LINKS_NOTE`
    for a model with links) says how to drive it.
    """
    xml = model_xml(
        setting,
        [float(b.f_bw) for b in model.blocks],
        [float(b.mass) for b in model.blocks],
        name=model.name.replace('"', "'").replace("<", "(").replace("&", "and"),
        initial=(model.x0, model.v0),
    )
    note = EXPORT_NOTE
    if model.prescribed:
        at = xml.index("</worldbody>") + len("</worldbody>")
        xml = xml[:at] + strokes_xml(model) + xml[at:]
        note = EXPORT_NOTE.split(" The actuators are not MJCF actuators")[0] + " " + STROKES_NOTE
    if model.links:
        tendons = tendons_xml(model)
        at = xml.index("</worldbody>") + len("</worldbody>")
        xml = xml[:at] + tendons + xml[at:]
        note = f"{EXPORT_NOTE} {LINKS_NOTE}"
    return f"<!-- {note} -->\n{xml}\n"


def step_mean_force(force, h: float, n: int) -> np.ndarray:
    """The mean of a piecewise-constant ``force`` over each of ``n`` steps of length ``h``.

    Every step then receives the force's exact impulse (sampling ``f`` at the step start
    would add a first-order error at each break that falls inside a step).
    """
    br = np.array(force.breaks, dtype=float)
    vals = np.array(force.values, dtype=float)
    cum = np.concatenate([[0.0], np.cumsum(vals * np.diff(br))])
    grid = br[0] + h * np.arange(n + 1)
    return np.diff(np.interp(grid, br, cum)) / h


def drive_chain(mj_model, data, model, periods: int = 1, v_eps: float = 1e-12) -> np.ndarray:
    """Step an exported crawler (:func:`crawler_xml`) through ``periods`` periods.

    As :func:`run` drives the worm: each step applies ``F_i = f_{i-1} - f_i`` (the
    actuators' mean forces over the step) through ``qfrc_applied``, and sets each block's
    ``frictionloss`` to ``f_fw`` while it moves forward, ``f_bw`` backward, and at rest
    the bound on the side its push points to. ``data`` starts where it is (reset it to
    the keyframe ``initial`` first). Returns ``qpos`` at every step, ``(steps + 1, N)``.
    """
    import mujoco

    h = float(mj_model.opt.timestep)
    T = float(model.period)
    n = int(round(T / h))
    if abs(n * h - T) > 1e-9 * T:
        raise ValueError(f"the timestep must divide the period T = {T}, got {h}")
    N = model.n
    f = np.array([step_mean_force(a.force(exact=False), h, n) for a in model.actuators])
    applied = np.zeros((N, n))
    applied[1:] += f
    applied[:-1] -= f
    ff = [float(b.f_fw) for b in model.blocks]
    fb = [float(b.f_bw) for b in model.blocks]
    fr, qfrc, vel = mj_model.dof_frictionloss, data.qfrc_applied, data.qvel
    out = np.empty((periods * n + 1, N))
    out[0] = data.qpos
    for k in range(periods):
        for j in range(n):
            for i in range(N):
                push = applied[i, j]
                v = vel[i]
                fr[i] = (
                    ff[i] if v > v_eps else fb[i] if v < -v_eps else (ff[i] if push > 0 else fb[i])
                )
                qfrc[i] = push
            mujoco.mj_step(mj_model, data)
            out[k * n + j + 1] = data.qpos
    return out


def drive_strokes(mj_model, data, model, periods: int = 1, v_eps: float = 1e-12) -> np.ndarray:
    """Step an exported model of length actuators (:func:`strokes_xml`) through periods.

    Each step sets servo ``k``'s ``ctrl`` to the stroke ``d_k`` at the step's end and each
    block's ``frictionloss`` to ``f_fw`` while it moves forward, ``f_bw`` backward, and at
    rest the bound on the side its servo force pushes it (as :func:`drive_chain` does).
    Returns ``qpos`` at every step, ``(steps + 1, N)``.
    """
    import mujoco

    h = float(mj_model.opt.timestep)
    T = float(model.period)
    n = int(round(T / h))
    if abs(n * h - T) > 1e-9 * T:
        raise ValueError(f"the timestep must divide the period T = {T}, got {h}")
    N = model.n
    strokes = [s.converted(float) for s in model.strokes]

    def d_at(st, t):
        u = t - math.floor(t / T) * T
        j = max(i for i in range(len(st.rates)) if st.times[i] <= u)
        s = u - st.times[j]
        return st.values[j] + st.rates[j] * s + st.curvatures[j] * s * s / 2

    ff = [float(b.f_fw) for b in model.blocks]
    fb = [float(b.f_bw) for b in model.blocks]
    fr, vel, push = mj_model.dof_frictionloss, data.qvel, data.qfrc_actuator
    out = np.empty((periods * n + 1, N))
    out[0] = data.qpos
    for k in range(periods):
        for j in range(n):
            t1 = (k * n + j + 1) * h
            for a, st in enumerate(strokes):
                data.ctrl[a] = d_at(st, t1)
            for i in range(N):
                v = vel[i]
                fr[i] = (
                    ff[i]
                    if v > v_eps
                    else fb[i]
                    if v < -v_eps
                    else (ff[i] if push[i] > 0 else fb[i])
                )
            mujoco.mj_step(mj_model, data)
            out[k * n + j + 1] = data.qpos
    return out


@dataclass(frozen=True)
class Reference:
    """The exact simulator's values over ``periods`` periods of the gait.

    Attributes
    ----------
    T : float
        The period.
    X, W : numpy.ndarray
        Per period: centre-of-mass displacement and actuator work.
    y_end : numpy.ndarray
        ``(x1, x2, x1', x2')`` at the end of each period.
    stuck : tuple
        Per block, the ``(start, end)`` intervals of the first period where it is stuck.
    """

    T: float
    X: np.ndarray
    W: np.ndarray
    y_end: np.ndarray
    stuck: tuple[tuple[tuple[float, float], ...], tuple[tuple[float, float], ...]]


def _gait(params=None):
    p = EXAMPLE_POINT if params is None else params
    return build_gait(p, "optimal", evaluation=EvaluationOptions("float"))


def reference(periods: int, params=None) -> Reference:
    """Simulate the optimal gait exactly (event to event) over ``periods`` periods."""
    g = _gait(params)
    p = g.params
    T = float(p.T)
    X, W, ends = [], [], []
    y = g.y0
    stuck: tuple = ((), ())
    for k in range(periods):
        r = simulate((p.f_fw, p.f_bw), g.force, y, t_span=(k * T, (k + 1) * T))
        y1 = r.final_state
        X.append(((y1[0] + y1[1]) - (y[0] + y[1])) / 2)
        W.append(r.actuator_work)
        ends.append(y1)
        if k == 0:
            stuck = tuple(_stuck_intervals(r.pieces, i) for i in (0, 1))
        y = tuple(float(v) for v in y1)
    return Reference(T, np.array(X), np.array(W), np.array(ends, dtype=float), stuck)


def _stuck_intervals(pieces, i: int) -> tuple[tuple[float, float], ...]:
    out: list[list[float]] = []
    for pc in pieces:
        if pc.regime[i] == 0:  # stuck (also at a static threshold, ``edge``)
            if out and abs(out[-1][1] - pc.t0) < 1e-12:
                out[-1][1] = float(pc.t1)
            elif pc.t1 > pc.t0:
                out.append([float(pc.t0), float(pc.t1)])
    return tuple((a, b) for a, b in out)


@dataclass(frozen=True)
class MujocoRun:
    """MuJoCo over ``periods`` periods at one setting.

    Attributes
    ----------
    setting : Setting
        The options.
    X, W : numpy.ndarray
        Per period: centre-of-mass displacement and actuator work.
    creep : numpy.ndarray
        ``(periods, 2)``: per period and block, ``|x_i(b) - x_i(a)|`` summed over the
        intervals ``[a, b]`` where the exact route has block ``i`` stuck.
    y_end : numpy.ndarray
        ``(x1, x2, x1', x2')`` at the end of each period.
    seconds_per_period : float
        Wall time of the stepping loop per period.
    steps_per_period : int
        ``T / timestep``.
    """

    setting: Setting
    X: np.ndarray
    W: np.ndarray
    creep: np.ndarray
    y_end: np.ndarray
    seconds_per_period: float
    steps_per_period: int
    extra: dict = field(default_factory=dict)


def run(
    setting: Setting,
    periods: int,
    stuck: tuple,
    params=None,
    v_eps: float = 1e-12,
    progress: bool = False,
) -> MujocoRun:
    """Step MuJoCo through ``periods`` periods of the optimal gait.

    Parameters
    ----------
    setting : Setting
        MuJoCo options.
    periods : int
        Number of periods (from the periodic initial state ``(0, 0, u1 - v1, u1 + v1)``).
    stuck : tuple
        :attr:`Reference.stuck` (the intervals where the creep is measured).
    params : GaitParameters, optional
        The point (default :data:`wormsym.design.EXAMPLE_POINT`).
    v_eps : float
        ``|v| <= v_eps`` counts as at rest (the bound then follows the push).
    progress : bool
        Print one line per period.
    """
    import mujoco

    g = _gait(params)
    p = g.params
    T, f_fw, f_bw = float(p.T), float(p.f_fw), float(p.f_bw)
    h = setting.timestep
    n = int(round(T / h))
    if abs(n * h - T) > 1e-9 * T:
        raise ValueError(f"the timestep must divide the period T = {T}, got {h}")
    model = mujoco.MjModel.from_xml_string(model_xml(setting, f_bw))
    data = mujoco.MjData(model)
    # the per-step mean force: cumulative integral of f, piecewise linear in t
    fstep = step_mean_force(g.force, h, n)
    data.qpos[:] = g.y0[:2]
    data.qvel[:] = g.y0[2:]
    mujoco.mj_forward(model, data)
    qpos = np.empty((periods * n + 1, 2))
    qpos[0] = data.qpos
    fr = model.dof_frictionloss
    qfrc = data.qfrc_applied
    vel = data.qvel
    work = np.zeros(periods)
    ends = []
    t_start = time.perf_counter()
    for k in range(periods):
        for j in range(n):
            f = fstep[j]
            for i, push in ((0, -f), (1, f)):
                v = vel[i]
                if v > v_eps:
                    fr[i] = f_fw
                elif v < -v_eps:
                    fr[i] = f_bw
                else:
                    fr[i] = f_fw if push > 0 else f_bw
            qfrc[0] = -f
            qfrc[1] = f
            mujoco.mj_step(model, data)
            qpos[k * n + j + 1] = data.qpos
        seg = qpos[k * n : (k + 1) * n + 1]
        work[k] = float(np.dot(fstep, np.diff(seg[:, 1]) - np.diff(seg[:, 0])))
        ends.append((data.qpos[0], data.qpos[1], data.qvel[0], data.qvel[1]))
        if progress:
            print(f"  {setting.name}: period {k + 1}/{periods}", flush=True)
    seconds = (time.perf_counter() - t_start) / periods
    X = np.array([(qpos[(k + 1) * n].sum() - qpos[k * n].sum()) / 2 for k in range(periods)])
    creep = np.zeros((periods, 2))
    for k in range(periods):
        for i in (0, 1):
            for a, b in stuck[i]:
                ia, ib = k * n + int(round(a / h)), k * n + int(round(b / h))
                creep[k, i] += abs(qpos[ib, i] - qpos[ia, i])
    return MujocoRun(setting, X, work, creep, np.array(ends), seconds, n)


def compare(run_: MujocoRun, ref: Reference) -> dict:
    """Per-period errors of a MuJoCo run against the exact reference (worst period).

    Returns ``X_rel`` (relative error of X, equal to that of ``V = X/T``), ``V_abs``,
    ``W_rel``, ``creep`` (worst per-period creep over both blocks), ``state_err``
    (largest ``|y - y_exact|`` at a period end; it accumulates), ``seconds_per_period``.
    """
    K = len(run_.X)
    X_ref, W_ref = ref.X[:K], ref.W[:K]
    return {
        "X_rel": float(np.max(np.abs(run_.X - X_ref) / np.abs(X_ref))),
        "V_abs": float(np.max(np.abs(run_.X - X_ref)) / ref.T),
        "W_rel": float(np.max(np.abs(run_.W - W_ref) / np.abs(W_ref))),
        "creep": float(np.max(run_.creep)),
        "creep_per_block": [float(v) for v in run_.creep.max(axis=0)],
        "state_err": float(np.max(np.abs(run_.y_end - ref.y_end[:K]))),
        "seconds_per_period": run_.seconds_per_period,
        "steps_per_period": run_.steps_per_period,
    }
