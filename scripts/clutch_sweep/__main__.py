"""`python -m clutch_sweep` (what scripts/sweep runs): the command line of cli.py."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
