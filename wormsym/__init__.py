"""wormsym: the analysis of Hyun & Verriest's two-piece worm as verified mathematics.

Modules follow the paper: :mod:`~wormsym.model` (friction law, Newton's equations,
the eight modes), :mod:`~wormsym.gait` (the periodic gait), :mod:`~wormsym.boundary`
(STEP 1), :mod:`~wormsym.excursion` (E(T) and h), :mod:`~wormsym.performance`
(STEP 2), :mod:`~wormsym.optimal` (STEP 3 and 5), :mod:`~wormsym.bounds` (STEP 4)
and :mod:`~wormsym.register` (printed vs derived, for every label of the paper).
"""

__version__ = "0.1.0"
