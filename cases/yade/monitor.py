#!/usr/bin/env python3
"""Command line of postproc.monitor (its docstring says what it does; --help for the options)."""
import sys

from postproc.monitor import main

if __name__ == "__main__":
    sys.exit(main())
