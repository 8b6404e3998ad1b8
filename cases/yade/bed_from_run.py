#!/usr/bin/env python3
"""Command line of immersed.bed_from_run (its docstring says what it does; --help for the options)."""
import sys

from immersed.bed_from_run import main

if __name__ == "__main__":
    sys.exit(main())
