"""wormsym: the analysis of Hyun & Verriest's two-piece worm as verified mathematics.

Layers (the README's *Layout*): :mod:`wormsym.model` (symbols, parameters, the friction
law and modes, crawler models), :mod:`wormsym.derive` (the paper's steps in its order and
the generic schedule route), :mod:`wormsym.paper` (printed forms, the register, examples,
the reproduction), :mod:`wormsym.export` and :mod:`wormsym.numeric` (code generated from
the derivations), :mod:`wormsym.simulate` (the physics, no SymPy), :mod:`wormsym.design`
(evaluate, build, simulate), :mod:`wormsym.optimize`, :mod:`wormsym.peers`,
:mod:`wormsym.verbs` (each verb as a typed function, the book build), :mod:`wormsym.display`
(figures, motions, formulas laid out) and :mod:`wormsym.app` (the command line).
"""


def __getattr__(name: str) -> str:
    """``wormsym.__version__``, read on first use (the version lives in pyproject.toml alone).

    Lazily, so that importing the package imports nothing: the command line's Ctrl-C
    handler is then in place before any slow import (``importlib.metadata`` takes tens of
    milliseconds).
    """
    if name != "__version__":
        raise AttributeError(f"module 'wormsym' has no attribute {name!r}")
    from importlib.metadata import PackageNotFoundError, version

    try:
        found = version("wormsym")
    except PackageNotFoundError:  # pragma: no cover (a tree that is not installed)
        found = "unknown"
    globals()["__version__"] = found
    return found
