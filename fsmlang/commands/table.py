"""`fsmlang table FILE`: the seed paper's Table 1 column for a process."""

from __future__ import annotations

import argparse
import sys


def register(p: argparse.ArgumentParser) -> None:
    """Arguments of `table`."""
    p.add_argument("file", metavar="FILE", help="a spec file")
    p.add_argument("--target", "-t", help="the process (default: the file's target)")
    p.add_argument("--max-states", type=int, default=None, metavar="N",
                   help="stop a composite's state space past N states (default: the memory budget)")


def run(args: argparse.Namespace) -> int:
    """Print the table, streamed a block of lines at a time; 0, or 2 on bad input."""
    from itertools import islice

    from ..report.table import table_lines
    from ._target import load_target

    lines = table_lines(load_target(args.file, args.target, max_states=args.max_states).lts)
    while block := list(islice(lines, 4096)):
        sys.stdout.write("\n".join(block) + "\n")
    return 0
