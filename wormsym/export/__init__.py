"""Code from the derivations: the catalogue, exact evaluation, every language.

One catalogue of formulas (``catalog``), exact rational evaluation compiled from it
(``exact``), the rounding-error model (``errors``), the generator of
:mod:`wormsym.numeric` (``numeric_package``), the input conditions of every language
(``conditions``) and SymPy's printers for every language (``languages``).
"""
