"""`fsmlang equiv FILE A B [--relation strong|weak|trace] [--format text|json]`: compare two targets.

A and B are target names in FILE, or OTHER_FILE:NAME for a target of another file; an Aldebaran
`.aut` file (mCRL2, CADP) holds one automaton, named after the file (`model.aut` is `model`). Exit 0
when they are equivalent, 1 when they are not, 2 on bad input.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

RELATIONS = ("strong", "weak", "trace")


def register(parser: argparse.ArgumentParser) -> None:
    """The verb's arguments."""
    parser.add_argument("file", metavar="FILE", help="the FSP spec (.fsp or .lts), or an .aut file")
    parser.add_argument("a", metavar="A", help="a target of FILE, or OTHER_FILE:NAME")
    parser.add_argument("b", metavar="B", help="a target of FILE, or OTHER_FILE:NAME")
    parser.add_argument("--relation", choices=RELATIONS, default="strong",
                        help="strong or weak (observational) bisimulation, or trace equivalence "
                             "(default: strong)")
    parser.add_argument("--format", "-f", choices=("text", "json"), default="text",
                        help="the verdict as a sentence, or as JSON (default: text)")


def split_target(spec: str, default_file: str) -> tuple[str, str]:
    """(file, target name) for 'NAME' or 'FILE:NAME' (split at the last ':' whose left part is a file)."""
    if ":" in spec:
        path, name = spec.rsplit(":", 1)
        if path and name and (Path(path).exists() or path.endswith((".fsp", ".lts", ".aut"))):
            return path, name
    return default_file, spec


def run(args: argparse.Namespace) -> int:
    """Compile both targets and print the verdict; 0 equivalent, 1 not."""
    from ..analysis.equivalence import equivalent, show_formula
    from ._target import is_aut, load_target

    def compiled(spec: str):
        path, name = split_target(spec, args.file)
        if is_aut(path) and name == spec and path == args.file:
            name = None  # `equiv model.aut A B` names automata of other files only by FILE:NAME
        return load_target(Path(path), name).lts

    a, b = compiled(args.a), compiled(args.b)
    result = equivalent(a, b, args.relation)
    if args.format == "json":
        print(json.dumps({"a": args.a, "b": args.b, **result.to_json()}, indent=2))
    else:
        verdict = "equivalent" if result.equivalent else "not equivalent"
        print(f"{args.a} and {args.b} are {verdict} ({args.relation})")
        if not result.equivalent:
            print(f"  {result.explanation}")
            if result.formula is not None:
                print(f"  distinguishing formula: {show_formula(result.formula)}")
            else:
                print(f"  distinguishing trace: {', '.join(result.distinguishing_trace) or '(empty)'}")
    return 0 if result.equivalent else 1
