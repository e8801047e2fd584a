"""wormsym: the analysis of Hyun & Verriest's two-piece worm as verified mathematics.

Layers (the README's *Layout*): :mod:`wormsym.model` (symbols, parameters, the friction
law and modes, crawler models), :mod:`wormsym.derive` (the paper's steps in its order and
the generic schedule route), :mod:`wormsym.paper` (printed forms, the register, examples,
the reproduction), :mod:`wormsym.export` and :mod:`wormsym.numeric` (code generated from
the derivations), :mod:`wormsym.simulate` (the physics, no SymPy), :mod:`wormsym.design`
(evaluate, build, simulate), :mod:`wormsym.optimize`, :mod:`wormsym.peers` and
:mod:`wormsym.app` (command line and book).
"""

from importlib.metadata import PackageNotFoundError, version

try:  # the version lives in pyproject.toml alone
    __version__ = version("wormsym")
except PackageNotFoundError:  # pragma: no cover (running from a tree that is not installed)
    __version__ = "unknown"
