"""Code from the derivations: the catalogue, exact evaluation, every language.

One catalogue of formulas (``catalog``), exact rational evaluation compiled from it
(``exact``) and SymPy's printers for every language (``languages``; its Python
output is :mod:`wormsym.numeric.formulas`).
"""
