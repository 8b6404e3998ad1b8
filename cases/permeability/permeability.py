#!/usr/bin/env python3
"""Command line of immersed.permeability (its docstring says what it does; --help for the options)."""
import sys

from immersed.permeability import main

if __name__ == "__main__":
    sys.exit(main())
