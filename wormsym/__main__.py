"""``python -m wormsym`` and the ``wormsym`` console script."""

import sys


def run() -> int:
    """Run the command line; Ctrl-C while its module loads is one line, exit 130, as in main.

    The console script's entry point: its import of :mod:`wormsym.app.cli` is guarded as
    ``python -m wormsym``'s is, and an interrupt Python swallows during that import (in
    ``importlib``'s module-lock callback) is delivered again.
    """
    try:
        from wormsym.app.interrupt import redelivered

        with redelivered():
            from wormsym.app.cli import main

            return main()  # main answers Ctrl-C itself; this catches one that comes late
    except KeyboardInterrupt:
        if sys.stderr is not None:
            print("wormsym: interrupted", file=sys.stderr)
        return 130  # wormsym.app.interrupt.EXIT_INTERRUPT (perhaps not imported yet)


if __name__ == "__main__":
    sys.exit(run())
