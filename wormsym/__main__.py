"""``python -m wormsym`` and the ``wormsym`` console script."""

# Everything below runs inside one guard: a Ctrl-C that comes while this module itself is
# being executed (its imports, its definitions: before ``run`` installs the command line's
# own answer) is one line and exit 130 too, never a traceback through wormsym's code.
try:
    import atexit
    import os
    import sys

    def run(own_process: bool = False) -> int:
        """Run the command line; Ctrl-C while its module loads is one line, exit 130, as in main.

        SIGTERM after the guard is in place is one line, exit 143. A signal that comes once
        the command has ended, while the interpreter shuts down, ends the process at once with
        the command's own status (:func:`wormsym.app.interrupt.settled`).

        ``own_process``: this process is the command's own (the console script), so an
        interrupt ends every process below it (``wormsym.app.cli.OWN_PROCESS``).

        The console script's entry point: its import of :mod:`wormsym.app.cli` is guarded as
        ``python -m wormsym``'s is, and an interrupt Python swallows during that import (in
        ``importlib``'s module-lock callback) is delivered again.
        """
        try:
            from wormsym.app.interrupt import redelivered

            with redelivered():
                import wormsym.app.cli as cli  # through sys.modules: the guard sees its import

                cli.OWN_PROCESS = own_process  # an interrupt ends the processes below this one
                rc = cli.main()  # main answers Ctrl-C itself; this catches one that comes late
        except (KeyboardInterrupt, RuntimeError) as exc:  # Ctrl-C, or SIGTERM once guarded
            if isinstance(exc, RuntimeError):  # an interrupt Python wrapped (a class created)
                interrupt = sys.modules.get("wormsym.app.interrupt")
                wrapped = interrupt.interrupt_in(exc) if interrupt is not None else None
                if wrapped is None:
                    raise
                exc = wrapped
            term = type(exc).__name__ == "Terminated"  # wormsym.app.interrupt.Terminated
            if sys.stderr is not None:
                print(f"wormsym: {'terminated' if term else 'interrupted'}", file=sys.stderr)
            # wormsym.app.interrupt.EXIT_TERMINATED / EXIT_INTERRUPT (perhaps not imported yet)
            rc = 143 if term else 130
        return rc

    def console() -> None:
        """The ``wormsym`` console script and ``python -m wormsym``: :func:`run`, then exit.

        Once the command has ended, a SIGINT or SIGTERM while the process exits ends it at
        once with the command's own status, never with the signal's default action (which
        Python restores while it shuts down) or a traceback from a finalizer: the exit
        functions run under that guard (:func:`wormsym.app.interrupt.settled`), then the
        process exits without the rest of the interpreter's teardown, which has nothing left
        to write.
        """
        rc = run(own_process=True)
        interrupt = sys.modules.get("wormsym.app.interrupt")
        if interrupt is None:  # the guard never loaded (an interrupt before it)
            sys.exit(rc)
        interrupt.settled(rc)
        atexit._run_exitfuncs()
        interrupt.settled(rc)  # flush what the exit functions wrote
        os._exit(rc)

    if __name__ == "__main__":
        console()
except KeyboardInterrupt:
    import sys as _sys

    if _sys.stderr is not None:
        _sys.stderr.write("wormsym: interrupted\n")
    raise SystemExit(130) from None
