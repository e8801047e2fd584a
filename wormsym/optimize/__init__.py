"""Is the paper's gait optimal? Searches over periodic forces, beside proved bounds.

``optimize(Problem("speed", "equal", Constants(T=10, f_bw=1, f_fw=0.1, f_u=5, L=35)))``
(a :class:`~wormsym.optimize.problem.Problem`: the objective, the excursion condition and
the :class:`~wormsym.model.params.Constants`) returns the best gait found
(measured by the exact simulator, over ``m = 1, 2, ...`` strokes per period) and a bound
valid for every admissible ``T``-periodic force ``|f| <= f_u``; its ``status`` is
``"optimal"`` only where the gap between them is closed, else ``"best_found"``. The bounds
are in :mod:`wormsym.optimize.bounds`, proved in its docstring and in the book chapter
"How good is the paper's gait?". The returned gait's first-order necessary conditions (KKT
of its arc parametrisation, ``OptimizeResult.necessary``) are checked by
:mod:`wormsym.optimize.necessary`. The numeric modules import no SymPy; the closed forms are
derived in :mod:`wormsym.optimize.symbolic` and Pontryagin's conditions, mode by mode, in
:mod:`wormsym.optimize.pontryagin`.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from wormsym.model.params import Constants  # the constants' one type, re-exported
from wormsym.optimize.bounds import energy_floor, kappa, max_excursion, speed_bound, v_max
from wormsym.optimize.relay import RelayGait, relay  # both light (the standard library)

if TYPE_CHECKING:  # the names below load on first use (PEP 562): the package is light
    # for its callers (``wormsym.app.optimize_verb``, the CLI's ``optimize`` verb), and
    # :mod:`wormsym.optimize.core` pulls in ``scipy.optimize`` (~0.6 s)
    from wormsym.optimize.core import OptimizeResult, optimize, paper_class
    from wormsym.optimize.problem import Gait, GaitKind, Problem, admissible, measure
    from wormsym.optimize.verdict import GaitAnswer, Verdict

_LAZY = {
    "OptimizeResult": "core",
    "optimize": "core",
    "paper_class": "core",
    "Gait": "problem",
    "GaitKind": "problem",
    "GaitAnswer": "verdict",
    "Verdict": "verdict",
    "Problem": "problem",
    "admissible": "problem",
    "measure": "problem",
}


def __getattr__(name: str) -> object:
    """Import the public names on first use (PEP 562), so the package itself is light."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """The public names, loaded or not."""
    return sorted(set(globals()) | set(_LAZY))


__all__ = [
    "Constants",
    "Gait",
    "GaitAnswer",
    "GaitKind",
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
    "Verdict",
]
