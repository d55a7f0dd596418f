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
    p.add_argument("--order", metavar="STATE,STATE,...",
                   help="number the states in this order (the start state first; the states left "
                        "out follow in LTSA's order), e.g. as a paper's table numbers them; "
                        "default: LTSA's numbering, depth first from the start")


def run(args: argparse.Namespace) -> int:
    """Print the table, streamed a block of lines at a time; 0, or 2 on bad input."""
    from itertools import islice

    from ..report.table import split_names, state_order, table_lines
    from ._target import load_target

    lts = load_target(args.file, args.target, max_states=args.max_states).lts
    order = state_order(lts, split_names(args.order)) if args.order else None
    lines = table_lines(lts, order)
    while block := list(islice(lines, 4096)):
        sys.stdout.write("\n".join(block) + "\n")
    return 0
