"""Options every verb shares: ``--json-schema``."""

from __future__ import annotations

import argparse
from typing import Any

from wormsym.verbs.schemas import schema_text

__all__ = ["JsonSchemaAction"]


class JsonSchemaAction(argparse.Action):
    """``--json-schema``: print the verb's schema (``wormsym.verbs.schemas.schema_text``), exit 0.

    Like ``--help`` and ``--version`` it acts while the command line is parsed, so the
    verb's other options (even required ones) are not needed; the schema is built only
    when asked for. The verb is the last word of the parser's ``prog``
    (``wormsym evaluate``).
    """

    def __init__(self, option_strings: list[str], dest: str, **kwargs: Any) -> None:
        kwargs.setdefault(
            "help", "print the JSON Schema (draft 2020-12) of what --json prints, and exit"
        )
        super().__init__(
            option_strings, argparse.SUPPRESS, nargs=0, default=argparse.SUPPRESS, **kwargs
        )

    def __call__(self, parser, namespace, values, option_string=None) -> None:  # noqa: D102
        print(schema_text(parser.prog.split()[-1]))
        parser.exit(0)
