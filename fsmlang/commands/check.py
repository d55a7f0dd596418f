"""`fsmlang check PATH...`: verify specs and report in text, JSON, SARIF or JUnit."""

from __future__ import annotations

import argparse
import sys

FORMATS = ("text", "json", "sarif", "junit")


def register(p: argparse.ArgumentParser) -> None:
    """Arguments of `check`."""
    p.add_argument("paths", nargs="+", metavar="PATH",
                   help="spec files or folders (.fsp, .lts); - reads the standard input")
    p.add_argument("--target", "-t", help="check only this process or composite")
    p.add_argument("--format", "-f", choices=FORMATS, default="text", help="report format")
    p.add_argument("--strict", action="store_true", help="warnings (e.g. unreachable states) fail too")
    p.add_argument("--max-states", type=int, default=None, metavar="N",
                   help="stop a search past N states (default 50,000,000)")
    p.add_argument("--engine", choices=("explicit", "symbolic", "auto"), default="explicit",
                   help="explicit-state search, BDDs, or chosen by size")
    p.add_argument("--max-nodes", type=int, default=None, metavar="N",
                   help="symbolic engine: stop past N live BDD nodes")
    p.add_argument("--controllers", action="store_true",
                   help="also report releaser conflicts (which releaser step() lets win)")
    p.add_argument("--output", "-o", metavar="FILE", help="write the report here (atomically)")
    p.add_argument("--reduction", choices=("none", "por"), default="por",
                   help="partial-order reduction where it is sound (deadlock and safety when the "
                        "progress rule does not run); none: always the full state space (default por)")
    rules = p.add_argument_group("rules", "choose rules by code (docs/rules.md); these come after the "
                                 "[tool.fsmlang] or fsmlang.toml settings found above each spec")
    rules.add_argument("--select", action="append", metavar="RULE[,RULE]",
                       help="run only these rules (ALL: every rule)")
    rules.add_argument("--ignore", action="append", metavar="RULE[,RULE]",
                       help="do not run these rules (e.g. --ignore progress skips the progress search)")
    rules.add_argument("--error", action="append", metavar="RULE[,RULE]",
                       help="report these rules' findings as errors (e.g. --error nondeterminism)")
    rules.add_argument("--warning", action="append", metavar="RULE[,RULE]",
                       help="report these rules' findings as warnings")
    p.add_argument("--trace-dir", metavar="DIR",
                   help="also write one replayable trace file (fsmlang.trace/1 JSON) per violation "
                        "into DIR, for `fsmlang animate SPEC --trace FILE`")


def _names(values: list[str] | None) -> list[str] | None:
    """Rule names from repeated, comma-separated options; None when the option was not given."""
    if values is None:
        return None
    return [n for v in values for n in v.split(",") if n.strip()]


def run(args: argparse.Namespace) -> int:
    """Check, print the report, return the exit code (0 ok, 1 violation, 2 bad input)."""
    import importlib

    from ..check import check_paths, exit_code
    from ..diagnostics import UsageError

    if args.max_states is not None and args.max_states <= 0:
        raise UsageError("--max-states must be a positive number")
    # when the process ends with this verb (cli.main's quick exit), the last spec is not freed:
    # it is left in main's list, alive until the process ends
    keep = getattr(args, "_keep", None)
    results = check_paths(args.paths, target=args.target, strict=args.strict,
                          max_states=args.max_states, engine=args.engine,
                          controllers=args.controllers, max_nodes=args.max_nodes,
                          select=_names(args.select), ignore=_names(args.ignore) or (),
                          error=_names(args.error) or (), warning=_names(args.warning) or (),
                          reduction=args.reduction, keep=keep)
    if args.trace_dir:
        from ..report.tracefile import write_trace_dir

        try:
            write_trace_dir(results, args.trace_dir)
        except OSError as e:
            raise UsageError(f"--trace-dir {args.trace_dir}: {e.strerror or e}") from None
    module = {"text": "text", "json": "jsonreport", "sarif": "sarif", "junit": "junit"}[args.format]
    options = {"every": args.all} if module == "text" else {}  # the others list every finding
    text = importlib.import_module(f"fsmlang.report.{module}").render(results, strict=args.strict,
                                                                      **options)
    if args.output:
        from ..fileio import write_atomically

        write_atomically(args.output, text if text.endswith("\n") else text + "\n")
    else:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
    return exit_code(results, args.strict)
