"""The derivations, in the paper's order, and the generic schedule route.

The gait (``gait``), STEP 1 (``boundary``, ``excursion``), STEP 2
(``performance``), STEP 3 and 5 (``optimal``), STEP 4 (``bounds``), and the generic
piecewise-constant-schedule route (``schedule``) with its results beyond the paper
(``extensions``). SymPy; no plotting.
"""
