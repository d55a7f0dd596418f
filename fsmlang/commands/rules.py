"""`fsmlang rules [RULE]`: the rule codes findings and diagnostics carry, as ruff's `rule` lists its own."""

from __future__ import annotations

import argparse
import sys
import textwrap


def register(p: argparse.ArgumentParser) -> None:
    """Arguments of `rules`."""
    p.add_argument("rule", nargs="?", metavar="RULE", help="explain this rule (default: list them all)")


def run(args: argparse.Namespace) -> int:
    """Print the table of rules, or one rule with its example; an unknown rule is a usage error."""
    from ..diagnostics import UsageError, did_you_mean
    from ..rules import RULES, find_rule, normalise

    if args.rule is None:
        width = max(len(code) for code in RULES)
        lines = [f"{'code':<{width}}  default  tunable  title"]
        lines += [f"{r.code:<{width}}  {r.severity:<7}  {'yes' if r.tunable else 'no ':<7}  {r.title}"
                  for r in RULES.values()]
        sys.stdout.write("\n".join(lines) + "\n")
        return 0
    r = find_rule(args.rule)
    if r is None:
        hint = did_you_mean(normalise(args.rule), RULES)
        raise UsageError(f"unknown rule '{args.rule}'" + (f"; {hint}" if hint else "")
                         + " (`fsmlang rules` lists them)")
    lines = [f"{r.code}: {r.title}", "",
             f"{r.category}, {r.severity} by default, {'tunable' if r.tunable else 'not tunable'}.",
             *textwrap.wrap(r.summary, 100)]
    if r.example and r.example_args:
        lines += ["", f"Example (fsmlang {' '.join(r.example_args)}):", "",
                  *(f"    {line}" for line in (r.shown or r.example).splitlines())]
    sys.stdout.write("\n".join(lines) + "\n")
    return 0
