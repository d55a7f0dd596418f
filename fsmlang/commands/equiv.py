"""`fsmlang equiv FILE A B [--relation strong|weak|trace] [--format text|json]`: compare two targets.

A and B are target names in FILE, or OTHER_FILE:NAME for a target of another file. Exit 0 when they
are equivalent, 1 when they are not, 2 on bad input.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

RELATIONS = ("strong", "weak", "trace")


def register(parser: argparse.ArgumentParser) -> None:
    """The verb's arguments."""
    parser.add_argument("file", metavar="FILE", help="the FSP spec (.fsp or .lts)")
    parser.add_argument("a", metavar="A", help="a target of FILE, or OTHER_FILE:NAME")
    parser.add_argument("b", metavar="B", help="a target of FILE, or OTHER_FILE:NAME")
    parser.add_argument("--relation", choices=RELATIONS, default="strong",
                        help="strong or weak (observational) bisimulation, or trace equivalence "
                             "(default: strong)")
    parser.add_argument("--format", choices=("text", "json"), default="text")


def split_target(spec: str, default_file: str) -> tuple[str, str]:
    """(file, target name) for 'NAME' or 'FILE:NAME' (split at the last ':' whose left part is a file)."""
    if ":" in spec:
        path, name = spec.rsplit(":", 1)
        if path and name and (Path(path).exists() or path.endswith((".fsp", ".lts"))):
            return path, name
    return default_file, spec


def run(args: argparse.Namespace) -> int:
    """Compile both targets and print the verdict; 0 equivalent, 1 not."""
    from .. import load
    from ..analysis.equivalence import equivalent
    from ..loading import compile_target

    loaded: dict[str, object] = {}

    def compiled(spec: str):
        path, name = split_target(spec, args.file)
        if path not in loaded:
            loaded[path] = load(Path(path))
        return compile_target(loaded[path], name)

    a, b = compiled(args.a), compiled(args.b)
    result = equivalent(a, b, args.relation)
    if args.format == "json":
        print(json.dumps({"a": args.a, "b": args.b, **result.to_json()}, indent=2))
    else:
        verdict = "equivalent" if result.equivalent else "not equivalent"
        print(f"{args.a} and {args.b} are {verdict} ({args.relation})")
        if not result.equivalent:
            print(f"  {result.explanation}")
            print(f"  distinguishing trace: {', '.join(result.distinguishing_trace) or '(empty)'}")
    return 0 if result.equivalent else 1
