"""``python -m wormsym``."""

import sys

try:  # Ctrl-C while the command line module loads: one line, exit 130, as in main
    from wormsym.app.cli import main
except KeyboardInterrupt:
    if sys.stderr is not None:
        print("wormsym: interrupted", file=sys.stderr)
    sys.exit(130)

sys.exit(main())
