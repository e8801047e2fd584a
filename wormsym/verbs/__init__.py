"""The verbs as typed functions, below the app that parses and prints.

What ``wormsym evaluate``, ``simulate``, ``optimize`` and ``sweep`` compute.

Each verb takes typed arguments (:class:`~wormsym.model.params.GaitParameters`,
:class:`~wormsym.optimize.problem.Problem`, a route, option dataclasses), never an
argparse namespace, and returns a typed result with ``as_json()``, the object the verb's
``--json`` prints. Every check of an input and every computation lives here; the app only
turns the command line into these arguments and the results into text.
"""
