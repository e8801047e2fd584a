"""The model as data: symbols, parameters, the friction law, modes, crawlers.

Symbols and the one parameter table with its rules (``symbols``, ``params``,
``labels``), TABLE I's numbering (``cases``), the friction law and the eight modes
(``modes``) and N-block crawlers from TOML model files (``crawler``; the built-in
models are ``crawlers/*.toml``). ``params``, ``labels``, ``cases`` and ``crawler``
load no SymPy.
"""
