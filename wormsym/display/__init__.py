"""What the book and the command line show: figures, motions, drawings, formulas.

``plots`` (the figures of results, drawn from the package's computations),
``drawing`` (the shared figure machinery: one canvas, text that never overlaps),
``motion`` (the :class:`~wormsym.display.motion.Motion` of a run: sampled states for
figures, animations and trajectory files) and ``present`` (SymPy results laid out as
LaTeX and Markdown tables for the chapters). Above the verbs, below the app: the chapters
and the command line both import it; nothing here computes a result of its own.
"""
