"""`fsmlang table FILE`: the seed paper's Table 1 column for a process."""

from __future__ import annotations

import argparse
import sys


def register(p: argparse.ArgumentParser) -> None:
    """Arguments of `table`."""
    p.add_argument("file", metavar="FILE", help="a spec file")
    p.add_argument("--target", "-t", help="the process (default: the file's target)")


def run(args: argparse.Namespace) -> int:
    """Print the table; 0, or 2 on bad input."""
    from .. import compile_lts
    from ..report.table import render_table

    sys.stdout.write(render_table(compile_lts(args.file, args.target)))
    return 0
