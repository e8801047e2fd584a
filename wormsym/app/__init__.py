"""Presentation only: the command line.

The ``wormsym`` command (``cli``; ``optimize_verb``, ``sweep``: those verbs' options;
``outputs``: the motion files and exports a verb writes; ``reproduce``: the reproduction's
files; ``interrupt``: Ctrl-C is never lost; ``extras``: optional installs). It parses,
calls the typed verbs of :mod:`wormsym.verbs` and prints; no mathematics here.
"""
