"""Running a parsed ``cshero`` command: the one place where a user's mistake becomes one
``cshero: error:`` line on stderr and exit status 2, and Ctrl-C exit status 130."""

from __future__ import annotations

import argparse
import importlib
import sys

from cslearn.errors import CSLearnError


def run_command(module: str, args: argparse.Namespace) -> int:
    """Import the command's ``module`` and run its ``main(args)``; returns the exit status."""
    try:
        return int(importlib.import_module(module).main(args) or 0)
    except CSLearnError as exc:
        print(f"cshero: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("cshero: interrupted; finished runs were kept", file=sys.stderr)
        return 130
