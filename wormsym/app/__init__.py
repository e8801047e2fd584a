"""Presentation only: the command line and the book.

The ``wormsym`` command (``cli``; ``interrupt``: Ctrl-C is never lost), the book build
(``book``), figures (``plots``), book helpers (``present``), the derivation report
(``report``) and output folders (``outdir``). No mathematics here.
"""
