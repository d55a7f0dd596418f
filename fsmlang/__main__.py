"""`python -m fsmlang`: the same command line as the `fsmlang` console script."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
