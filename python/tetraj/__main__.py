"""``python -m tetraj``: the command-line interface (see :mod:`tetraj.cli`)."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
