"""``python -m wormsym`` and the ``wormsym`` console script."""

import sys


def run() -> int:
    """Run the command line; Ctrl-C while its module loads is one line, exit 130, as in main.

    SIGTERM after the guard is in place is one line, exit 143.

    The console script's entry point: its import of :mod:`wormsym.app.cli` is guarded as
    ``python -m wormsym``'s is, and an interrupt Python swallows during that import (in
    ``importlib``'s module-lock callback) is delivered again.
    """
    try:
        from wormsym.app.interrupt import redelivered

        with redelivered():
            from wormsym.app.cli import main

            return main()  # main answers Ctrl-C itself; this catches one that comes late
    except KeyboardInterrupt as exc:  # Ctrl-C, or SIGTERM once the guard is in place
        term = type(exc).__name__ == "Terminated"  # wormsym.app.interrupt.Terminated
        if sys.stderr is not None:
            print(f"wormsym: {'terminated' if term else 'interrupted'}", file=sys.stderr)
        # wormsym.app.interrupt.EXIT_TERMINATED / EXIT_INTERRUPT (perhaps not imported yet)
        return 143 if term else 130


if __name__ == "__main__":
    sys.exit(run())
