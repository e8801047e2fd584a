"""The results beyond the paper checked against the exact simulator.

The derive layer derives the closed forms of the unequal two-block gait
(:mod:`wormsym.derive.extensions`) and of the block wave (:mod:`wormsym.derive.wave`)
without simulating anything; this module, above both the derive and the simulate
layers, runs the same designs through the exact event-driven simulator
(:func:`wormsym.simulate.chain.simulate_chain`, :func:`wormsym.simulate.crawler.simulate_model`)
and compares: the mass-ratio sweep of the chapter "Beyond two pieces"
(:func:`mass_ratio_sweep`), one period of the unequal design in rationals
(:func:`simulate_design_exact`) and the block wave's closed forms against its
simulation (:func:`compare_wave`).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import sympy as sp

from wormsym.derive import extensions as ext
from wormsym.derive import wave
from wormsym.model.crawler import Actuator
from wormsym.model.params import ParameterError
from wormsym.model.waves import block_wave
from wormsym.simulate.chain import simulate_chain
from wormsym.simulate.crawler import simulate_model

__all__ = [
    "SweepRow",
    "mass_ratio_sweep",
    "simulate_design_exact",
    "WaveCheck",
    "compare_wave",
]


@dataclass(frozen=True)
class SweepRow:
    """The unequal gait at one mass ratio: closed forms (floats) against simulation.

    Attributes
    ----------
    ratio : float
        ``m2 / m1``.
    Tmax : float
        The second half's ``T_max`` used (the point's, or the one that makes ``d``
        periodic, :func:`~wormsym.derive.extensions.periodic_tmax`).
    conditions_hold : bool
        The derivation's conditions hold (slack 1e-9): only then are the closed forms
        the gait's values.
    X, W, E : float
        Closed forms (``W`` is the actuator's work per period,
        :attr:`~wormsym.derive.extensions.UnequalGait.W`).
    X_sim, W_sim : float
        The exact event-driven route (floats) under the design's force.
    period_error : float
        The simulation's ``period_error`` (velocities and excursion after a period).
    tuned : bool
        ``T_max`` was tuned for a periodic ``d`` (``periodic_d`` and a solution found;
        where none exists the point's ``T_max`` is kept and this is ``False``).
    """

    ratio: float
    Tmax: float
    conditions_hold: bool
    X: float
    W: float
    E: float
    X_sim: float
    W_sim: float
    period_error: float
    tuned: bool = False

    @property
    def relative_error(self) -> float:
        """``|X_sim - X| / X + |W_sim - W| / W``."""
        return abs(self.X_sim - self.X) / abs(self.X) + abs(self.W_sim - self.W) / abs(self.W)


def _one_period(blocks, durations, levels, w0, period, exact: bool):
    """One period of the one-actuator force from ``x = (0, 0)``, velocities ``w0``.

    ``blocks``: two ``(mass, f_fw, f_bw)``; ``durations``, ``levels``: the pieces; numbers
    are converted to Fractions (exactly, floats included) and the simulation runs in
    rationals (``exact``) or floats.
    """
    conv = Fraction if exact else float

    def fr(x):
        return Fraction(str(x)) if exact else Fraction(float(x))

    force = Actuator(tuple((fr(d), fr(v)) for d, v in zip(durations, levels, strict=True)))
    return simulate_chain(
        [tuple(conv(fr(x)) for x in b) for b in blocks],
        [force.force(exact)],
        [conv(0), conv(0)],
        [conv(fr(w)) for w in w0],
        (conv(0), conv(fr(period))),
        exact=exact,
    )


def _simulate(pt, force, npc):
    fv = [float(v) for v in force(*pt)]
    blocks = [(pt[0], pt[2], pt[3]), (pt[1], pt[4], pt[5])]
    return _one_period(blocks, fv[:npc], fv[npc : 2 * npc], fv[2 * npc :], pt[6], exact=False)


def simulate_design_exact(values):
    """One period of the design at a rational point, simulated in rational arithmetic.

    Parameters
    ----------
    values : sequence
        Rational values of :data:`~wormsym.derive.extensions.PARAMETERS` (numbers or
        ``"p/q"`` strings).

    Returns
    -------
    wormsym.simulate.chain.ChainResult
        On ``[0, T]`` from ``x = (0, 0)`` and the design's initial velocities.
    """
    vals = {k: sp.Rational(str(v)) for k, v in zip(ext.PARAMETERS, values, strict=True)}
    segs, w0 = ext.design(vals)
    blocks = [
        (vals[ext.m1], vals[ext.f_fw1], vals[ext.f_bw1]),
        (vals[ext.m2], vals[ext.f_fw2], vals[ext.f_bw2]),
    ]
    durs, levs = zip(*segs, strict=True)
    return _one_period(blocks, durs, levs, w0, vals[ext.T], exact=True)


def mass_ratio_sweep(
    ratios, point=ext.SWEEP_POINT, slack: float = 1e-9, periodic_d: bool = False
) -> tuple[SweepRow, ...]:
    """The gait of :func:`~wormsym.derive.extensions.derive` at ``point``, every ``m2 / m1``.

    Parameters
    ----------
    ratios : iterable of float
        Values of ``m2`` (``m1 = 1`` at the default point).
    point : sequence
        Values of :data:`~wormsym.derive.extensions.PARAMETERS` with ``None`` at ``m2``.
    slack : float
        Slack of the float condition check
        (:meth:`~wormsym.derive.schedule.Derivation.condition_evaluator`).
    periodic_d : bool
        Replace the point's ``T_max`` by
        :func:`~wormsym.derive.extensions.periodic_tmax` at every ratio.

    Returns
    -------
    tuple of SweepRow
    """
    closed, force, failed, _ = ext._evaluators(slack)
    npc = len(ext.derive().derivation.schedule.durations)
    rows = []
    for r in ratios:
        pt = [float(Fraction(str(v))) if v is not None else float(r) for v in point]
        tuned = False
        if periodic_d:
            try:
                pt[ext._TMAX], tuned = ext.periodic_tmax(pt, slack=slack), True
            except ParameterError:
                pass  # no periodic-d T_max at this ratio: the row says so (tuned False)
        X, W, E = (float(v) for v in closed(*pt))
        res = _simulate(pt, force, npc)
        rows.append(
            SweepRow(
                ratio=float(r),
                Tmax=pt[ext._TMAX],
                conditions_hold=not failed(*pt),
                X=X,
                W=W,
                E=E,
                X_sim=float(res.com_distance),
                W_sim=float(res.actuator_work[0]),
                period_error=float(res.period_error),
                tuned=tuned,
            )
        )
    return tuple(rows)


@dataclass(frozen=True)
class WaveCheck:
    """Closed forms against exact simulation at one point (all entries exact).

    ``closed`` and ``simulated`` are dicts with ``X, W, work, E`` (``work`` and ``E``
    tuples); ``equal`` is computed from them; ``periodic`` and ``period_error`` are the
    simulation's; ``periods`` is how many periods it ran before the motion repeated;
    ``work_positive`` is the simulated positive work of every actuator (no closed form)
    and ``d_min`` the simulated minimum of every ``d_k`` (with ``E``, the range).
    """

    n: int
    point: wave.WavePoint
    closed: dict
    simulated: dict
    periodic: bool
    period_error: Fraction
    periods: int
    work_positive: tuple[Fraction, ...] = ()
    d_min: tuple[Fraction, ...] = ()
    result: object = None  #: the simulated period (a ChainResult)

    @property
    def bands(self) -> tuple[tuple[Fraction, Fraction], ...]:
        """Per ``d_k``: ``(simulated min, simulated min + derived E_k)``.

        The derivation fixes ``x_i(0) = i`` on the periodic orbit and the simulation
        starts from rest, so the two ``d_k`` differ by a constant; their ranges compare.
        """
        return tuple(
            (lo, lo + Fraction(str(e))) for lo, e in zip(self.d_min, self.closed["E"], strict=True)
        )

    @property
    def equal(self) -> bool:
        """Every closed-form value equals the simulated one exactly."""
        return all(
            tuple(sp.Rational(v) for v in _tup(self.closed[k]))
            == tuple(sp.Rational(v) for v in _tup(self.simulated[k]))
            for k in ("X", "W", "work", "E")
        )


def _tup(v):
    return v if isinstance(v, tuple) else (v,)


def compare_wave(n: int, point: wave.WavePoint | None = None) -> WaveCheck:
    """The closed forms of ``wormsym.derive.wave.derive`` against the simulated model.

    The model is :func:`wormsym.model.waves.block_wave` at ``point``, simulated in rational
    arithmetic (:func:`wormsym.simulate.crawler.simulate_model`) until the motion repeats.
    """
    pt = point or wave.WavePoint()
    closed = wave.derive(n, pt).at(pt)
    run = simulate_model(block_wave(n, pt.push, pt.slot, pt.mass, pt.f_fw, pt.f_bw))
    r = run.result
    ext = [r.excursion_extrema(k) for k in range(n - 1)]
    sim = {
        "X": r.com_distance,
        "W": sum(r.actuator_work, Fraction(0)),
        "work": tuple(r.actuator_work),
        "E": tuple(e["d_max"] - e["d_min"] for e in ext),
    }
    return WaveCheck(
        n,
        pt,
        closed,
        sim,
        run.periodic,
        r.period_error,
        run.periods,
        tuple(r.actuator_work_positive),
        tuple(e["d_min"] for e in ext),
        r,
    )
