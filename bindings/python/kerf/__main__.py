"""`python -m kerf`: the kerf command."""

import sys

from kerf.cli import main

if __name__ == "__main__":
    sys.exit(main())
