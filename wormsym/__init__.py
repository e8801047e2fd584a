"""wormsym: the analysis of Hyun & Verriest's two-piece worm as verified mathematics.

Modules follow the paper: :mod:`~wormsym.model` (friction law, Newton's equations,
the eight modes), :mod:`~wormsym.gait` (the periodic gait), :mod:`~wormsym.boundary`
(STEP 1), :mod:`~wormsym.excursion` (E(T) and h), :mod:`~wormsym.performance`
(STEP 2), :mod:`~wormsym.optimal` (STEP 3 and 5), :mod:`~wormsym.bounds` (STEP 4)
and :mod:`~wormsym.register` (printed vs derived, for every label of the paper).
"""

from importlib.metadata import PackageNotFoundError, version

try:  # the version lives in pyproject.toml alone
    __version__ = version("wormsym")
except PackageNotFoundError:  # pragma: no cover (running from a tree that is not installed)
    __version__ = "unknown"
