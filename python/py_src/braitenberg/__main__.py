"""Command line entry: ``python -m braitenberg`` (also installed as ``braitenberg``).

The subcommands live in :mod:`braitenberg.cli`.
"""

from __future__ import annotations

import sys

from braitenberg.cli import main

__all__ = ["main"]

if __name__ == "__main__":
    sys.exit(main())
