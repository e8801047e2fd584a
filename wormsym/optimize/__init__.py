"""Is the paper's gait optimal? Searches over periodic forces, beside proved bounds.

``optimize(problem, T, f_bw, f_fw, f_u, L, excursion="equal")`` returns the best gait found
(measured by the exact simulator, over ``m = 1, 2, ...`` strokes per period) and a bound
valid for every admissible ``T``-periodic force ``|f| <= f_u``; its ``status`` is
``"optimal"`` only where the gap between them is closed, else ``"best_found"``. The bounds
are in :mod:`wormsym.optimize.bounds`, proved in its docstring and in the book chapter
"How good is the paper's gait?". The numeric modules import no SymPy; the closed forms are
derived in :mod:`wormsym.optimize.symbolic`.
"""

from wormsym.optimize.bounds import energy_floor, kappa, max_excursion, speed_bound, v_max
from wormsym.optimize.core import OptimizeResult, optimize, paper_class
from wormsym.optimize.problem import Gait, Problem, admissible, measure
from wormsym.optimize.relay import RelayGait, relay

__all__ = [
    "Gait",
    "OptimizeResult",
    "Problem",
    "RelayGait",
    "admissible",
    "energy_floor",
    "kappa",
    "max_excursion",
    "measure",
    "optimize",
    "paper_class",
    "relay",
    "speed_bound",
    "v_max",
]
