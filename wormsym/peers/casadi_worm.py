"""The energy and speed problems in CasADi: direct transcription with complementarity friction.

What a control engineer would write instead of :mod:`wormsym.optimize`: ``N`` intervals of
length ``h = T/N`` with a constant force each, implicit (backward) Euler, i.e. one-stage
Radau collocation, for the block velocities, and the friction as a complementarity
problem (Stewart-Trinkle time stepping): ``w_i = w_i^+ - w_i^-`` with ``w^+, w^- >= 0``,
friction force ``F_i`` in ``[-f_bw, f_fw]``, ``(f_fw - F_i) w_i^+ <= eps`` and
``(F_i + f_bw) w_i^- <= eps`` (relaxed complementarity, ``eps`` driven to ``1e-9`` by a
short homotopy). Periodic velocities, periodic ``d``, ``max d - min d = L`` (or ``<= L``),
``|f| <= f_u``. IPOPT (bundled with CasADi) from random initial guesses, or from a given one
(:class:`InitialGuess`: e.g. a known gait resampled onto the grid): a local method.

The returned force is also simulated exactly (:func:`wormsym.simulate.periodic_orbit`) and
judged at its own excursion.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from wormsym.model.params import EXCURSIONS, OBJECTIVES, Constants, Excursion, Objective

__all__ = ["CasadiSolve", "InitialGuess", "solve"]


@dataclass(frozen=True)
class InitialGuess:
    """A given initial guess of :func:`solve` (each part instead of the random one).

    Attributes
    ----------
    f : numpy.ndarray, optional
        The ``N`` interval forces (clipped to ``[-f_u, f_u]``).
    w : numpy.ndarray, optional
        The ``(2, N + 1)`` grid velocities.
    d : numpy.ndarray, optional
        The ``N + 1`` grid values of ``d`` (instead of zeros); its range also sets the
        guesses of ``min d`` and ``max d``.
    """

    f: np.ndarray | None = None
    w: np.ndarray | None = None
    d: np.ndarray | None = None


@dataclass(frozen=True)
class CasadiSolve:
    """One IPOPT solve.

    Attributes
    ----------
    success : bool
        IPOPT converged (``Solve_Succeeded`` or ``Solved_To_Acceptable_Level``).
    value : float
        The transcription's objective (``P_u`` or ``V``).
    forces : numpy.ndarray
        The ``N`` interval forces.
    E : float
        The transcription's excursion.
    seconds : float
        Wall time of the solve.
    status : str
        IPOPT's return status.
    velocities : numpy.ndarray or None
        The ``(2, N + 1)`` block velocities at the grid points (None if IPOPT failed).
    """

    success: bool
    value: float
    forces: np.ndarray
    E: float
    seconds: float
    status: str
    velocities: np.ndarray | None = None


def solve(
    problem: Objective,
    constants: Constants,
    excursion: Excursion = "equal",
    N: int = 40,
    seed: int = 0,
    max_iter: int = 600,
    guess: InitialGuess | None = None,
) -> CasadiSolve:
    """Solve one instance from a random initial guess (``seed``) or a given one.

    Parameters
    ----------
    problem : {"energy", "speed"}
        Minimise ``P_u`` or maximise ``V``.
    constants : Constants
        ``T, f_bw, f_fw, f_u, L`` (:class:`wormsym.model.params.Constants`; used as floats).
    excursion : {"equal", "at-most"}
        ``E = L`` or ``E <= L``.
    N : int
        Intervals.
    seed : int
        Seed of the random initial guess (forces uniform in ``[-f_u, f_u]``, velocities
        uniform in ``[-2, 8]``).
    max_iter : int
        IPOPT iterations per homotopy step.
    guess : InitialGuess, optional
        A given initial guess (its parts instead of the random ones).

    Raises
    ------
    ValueError
        If a given guess has the wrong shape, or ``problem``/``excursion`` is unknown.
    """
    import casadi as ca

    if problem not in OBJECTIVES or excursion not in EXCURSIONS:
        raise ValueError(
            f"problem must be one of {OBJECTIVES} and excursion one of {EXCURSIONS}, "
            f"got {problem!r}, {excursion!r}"
        )
    c = constants.as_floats()
    T, f_bw, f_fw, f_u, L = c.T, c.f_bw, c.f_fw, c.f_u, c.L

    rng = np.random.default_rng(seed)
    given = InitialGuess() if guess is None else guess
    guess_of = {}
    for name, shape in (("f", (N,)), ("w", (2, N + 1)), ("d", (N + 1,))):
        x = getattr(given, name)
        if x is not None:
            x = np.asarray(x, dtype=float)
            if x.shape != shape:
                raise ValueError(f"guess.{name} must have shape {shape}, got {x.shape}")
            guess_of[name] = x
    h = T / N
    opti = ca.Opti()
    f = opti.variable(N)
    wp = opti.variable(2, N + 1)
    wm = opti.variable(2, N + 1)
    Fr = opti.variable(2, N)
    d = opti.variable(N + 1)
    dmin, dmax = opti.variable(), opti.variable()
    eps = opti.parameter()
    w = wp - wm
    opti.subject_to(opti.bounded(-f_u, f, f_u))
    opti.subject_to(ca.vec(wp) >= 0)
    opti.subject_to(ca.vec(wm) >= 0)
    opti.subject_to(opti.bounded(-f_bw, ca.vec(Fr), f_fw))
    for k in range(N):
        push = ca.vertcat(-f[k], f[k])
        opti.subject_to(w[:, k + 1] == w[:, k] + h * (push - Fr[:, k]))
        opti.subject_to(d[k + 1] == d[k] + h * (w[1, k + 1] - w[0, k + 1]))
        for i in range(2):  # friction at the end velocity (implicit), relaxed complementarity
            opti.subject_to((f_fw - Fr[i, k]) * wp[i, k + 1] <= eps)
            opti.subject_to((Fr[i, k] + f_bw) * wm[i, k + 1] <= eps)
            opti.subject_to(wp[i, k + 1] * wm[i, k + 1] <= eps)
    opti.subject_to(w[:, 0] == w[:, N])
    opti.subject_to(d[0] == 0)
    opti.subject_to(d[N] == 0)
    opti.subject_to(d >= dmin)
    opti.subject_to(d <= dmax)
    if excursion == "equal":
        opti.subject_to(dmax - dmin == L)
    else:
        opti.subject_to(dmax - dmin <= L)
    X = h * ca.sum2(wp[0, 1:] - wm[0, 1:])  # block 1's distance (= block 2's: d periodic)
    D = h * ca.sum1(ca.sum2(f_fw * wp[:, 1:] + f_bw * wm[:, 1:]))
    if problem == "speed":
        obj = -X / T
    else:
        opti.subject_to(X >= 1e-3)
        obj = D / (2 * T * X)
    opti.minimize(obj)
    fg = rng.uniform(-f_u, f_u, N)  # drawn always: a seed's random guess does not change
    wg = rng.uniform(-2, 8, (2, N + 1))
    fg = np.clip(guess_of.get("f", fg), -f_u, f_u)
    wg = guess_of.get("w", wg)
    dg = guess_of.get("d", np.zeros(N + 1))
    opti.set_initial(f, fg)
    opti.set_initial(wp, np.maximum(wg, 0))
    opti.set_initial(wm, np.maximum(-wg, 0))
    opti.set_initial(Fr, np.where(wg[:, 1:] > 0, f_fw, -f_bw))
    opti.set_initial(d, dg)
    if "d" in guess_of:
        opti.set_initial(dmin, float(dg.min()))
        opti.set_initial(dmax, float(dg.max()))
    else:
        opti.set_initial(dmin, -L / 2)
        opti.set_initial(dmax, L / 2)
    opti.solver(
        "ipopt",
        {"print_time": False},
        {"print_level": 0, "max_iter": max_iter, "tol": 1e-8, "sb": "yes"},
    )
    t0 = time.perf_counter()
    status, ok, sol = "", False, None
    for e in (1e-3, 1e-9):
        opti.set_value(eps, e)
        try:
            sol = opti.solve()
            status = sol.stats()["return_status"]
            ok = True
        except RuntimeError:
            status = opti.stats()["return_status"]
            ok = False
            break
        opti.set_initial(sol.value_variables())
    dt = time.perf_counter() - t0
    if not ok:
        return CasadiSolve(False, float("nan"), np.full(N, np.nan), float("nan"), dt, status)
    val = float(sol.value(obj))
    val = -val if problem == "speed" else val
    return CasadiSolve(
        status in ("Solve_Succeeded", "Solved_To_Acceptable_Level"),
        val,
        np.asarray(sol.value(f)).ravel(),
        float(sol.value(dmax - dmin)),
        dt,
        status,
        np.asarray(sol.value(w)),
    )
