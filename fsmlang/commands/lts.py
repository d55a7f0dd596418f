"""`fsmlang lts FILE`: export a process or composite LTS (json, aut, dot, mermaid); FILE may be an
Aldebaran .aut automaton too, so mCRL2/CADP output converts both ways."""

from __future__ import annotations

import argparse
import json
import sys

from ..model.aut import to_aut

__all__ = ["register", "run", "to_aut"]


def register(p: argparse.ArgumentParser) -> None:
    """Arguments of `lts`."""
    p.add_argument("file", metavar="FILE", help="an FSP spec (.fsp or .lts), or an .aut automaton")
    p.add_argument("--target", "-t", help="process or composite (default: the file's target)")
    p.add_argument("--format", "-f", choices=("json", "aut", "dot", "mermaid"), default="json")
    p.add_argument("--max-states", type=int, default=None, metavar="N")
    p.add_argument("--minimise", choices=("strong", "weak", "deterministic"), default=None,
                   help="export the LTS reduced by strong or weak bisimulation (LTSA's minimal), "
                        "or determinised")
    p.add_argument("--long-names", action="store_true",
                   help="name composite states by their components' full path-like names")
    p.add_argument("--output", "-o", metavar="FILE", help="write here (atomically)")


def run(args: argparse.Namespace) -> int:
    """Export; 0, or 2 on bad input."""
    from ._target import load_target

    lts = load_target(args.file, args.target, long_names=args.long_names,
                      max_states=args.max_states).lts
    if args.minimise is not None:
        from ..model import minimise

        reduce = {"strong": minimise.strong, "weak": minimise.weak,
                  "deterministic": minimise.determinise}[args.minimise]
        lts = reduce(lts)
    from ._output import check_render_memory

    check_render_memory(lts, args.format, str(args.file))
    if args.format == "json":
        text = json.dumps(lts.to_json(), indent=1) + "\n"
    elif args.format == "aut":
        text = to_aut(lts)
    elif args.format == "dot":
        from ..report.dot import lts_to_dot
        text = lts_to_dot(lts)
    else:
        from ..report.mermaid import lts_to_mermaid
        text = lts_to_mermaid(lts)
    if args.output:
        from ..fileio import write_atomically
        write_atomically(args.output, text)
    else:
        sys.stdout.write(text)
    return 0
