"""The original equations of motion of the two-block worm, simulated.

This package knows only the physics: Newton's equations ``eqn_dyn`` for two blocks
joined by the actuator, the asymmetric Coulomb friction ``eqn_friction`` with static
friction at rest, a force profile and an initial state. It imports neither SymPy nor
the derivation modules, so it is an independent check of the derived formulas.

Two routes (:data:`wormsym.model.params.Route`; the third, ``"rational"``, runs crawler
models, :func:`wormsym.simulate.crawler.simulate_model`):

``route="double"``
    piecewise-constant forces; event to event in closed form, in doubles (round-off
    accuracy).
``route="ivp"``
    any force; ``scipy.integrate.solve_ivp`` with mode switching at events.

Both routes are written for a chain of ``N >= 2`` blocks with their own masses and
friction under ``N - 1`` force-controlled actuators
(:func:`~wormsym.simulate.chain.simulate_chain`,
:func:`~wormsym.simulate.ivp.integrate_chain`); :func:`simulate` is the worm, the
``N = 2`` case, with the paper's state ``(x1, x2, x1', x2')``.
"""

from __future__ import annotations

from wormsym.model.force import PiecewiseConstant, Profile
from wormsym.model.params import Friction
from wormsym.simulate.chain import Block, ChainResult, Track, simulate_chain
from wormsym.simulate.common import SimulationError
from wormsym.simulate.periodic import PeriodicOrbit, periodic_orbit
from wormsym.simulate.result import Piece, SimulationResult
from wormsym.simulate.run import simulate

__all__ = [
    "Block",
    "ChainResult",
    "Track",
    "simulate_chain",
    "SimulationError",
    "Friction",
    "PiecewiseConstant",
    "Profile",
    "Piece",
    "SimulationResult",
    "PeriodicOrbit",
    "simulate",
    "periodic_orbit",
]
