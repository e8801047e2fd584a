"""``python -m wormsym``."""

import sys

from wormsym.app.cli import main

sys.exit(main())
