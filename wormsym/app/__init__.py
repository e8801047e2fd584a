"""Presentation only: the command line and the book.

The ``wormsym`` command (``cli``), the book build (``book``), figures (``plots``),
book helpers (``present``), the derivation report (``report``) and output folders
(``outdir``). No mathematics here.
"""
