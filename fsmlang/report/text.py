"""The human report of `fsmlang check`, in LTSA's wording so that its users read it at a glance."""

from __future__ import annotations

from collections.abc import Sequence

from ..analysis.findings import FileResult, Finding, TargetResult
from ..diagnostics import render as render_diagnostic
from .jsonreport import summary

INDENT = "    "  # trace actions sit one level below their heading, as in LTSA's output


def _plural(n: int, word: str) -> str:
    """`1 state`, `2 states`."""
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def _actions(title: str, actions: Sequence[str]) -> list[str]:
    """A titled block with one action a line, indented as LTSA does."""
    return [title, *(f"{INDENT}{a}" for a in actions)]


def finding_lines(f: Finding) -> list[str]:
    """The lines LTSA would print for one finding; warnings are marked with `warning:`."""
    mark = "warning: " if f.severity == "warning" else ""
    where = f" (line {f.span.line})" if f.span and f.span.line > 0 else ""
    if f.check == "deadlock":
        lines = [f"{mark}Trace to DEADLOCK:{where}", *(f"{INDENT}{a}" for a in f.trace)]
        if f.state:
            lines.append(f"{INDENT}(deadlocked in state {f.state})")
        return lines
    if f.check == "property":
        name = f.details.get("property") or f.state or "?"
        return [f"{mark}Trace to property violation in {name}:{where}",
                *(f"{INDENT}{a}" for a in f.trace)]
    if f.check == "progress":
        name = f.details.get("progress")
        head = f"Progress violation: {name}" if name else f"Progress violation: {f.message}"
        lines = [f"{mark}{head}{where}"]
        lines += _actions("Trace to terminal set of states:", f.trace)
        lines += _actions("Cycle in terminal set:", f.cycle)
        actions = f.details.get("terminal_actions")
        if actions:
            lines.append(f"Actions in terminal set:\n{INDENT}{{{', '.join(sorted(actions))}}}")
        return lines
    if f.check == "ltl":
        name = f.details.get("assert") or f.state or "?"
        lines = [f"{mark}Violation of LTL property: {name}{where}"]
        if f.cycle:
            lines += _actions("Trace to terminal set of states:", f.trace)
            lines += _actions("Cycle in terminal set:", f.cycle)
        else:
            lines += _actions(f"Trace to property violation in {name}:", f.trace)
        return lines
    # nondeterminism, unreachable, releaser_conflict: fsmlang's own checks, its own wording
    lines = [f"{mark or 'error: '}{f.check}: {f.message}{where}"]
    if f.trace:
        lines += _actions("Trace:", f.trace)
    return lines


def target_lines(t: TargetResult) -> list[str]:
    """The header of a target, `No deadlocks/errors` when its safety holds, then its findings.

    Like LTSA, safety (deadlock and property) is reported first; progress and the rest follow.
    """
    head = (f"{t.name} ({t.kind}): {_plural(t.states, 'state')}, "
            f"{_plural(t.transitions, 'transition')}")
    lines = [head]
    if not any(f.check in ("deadlock", "property") for f in t.findings):
        lines.append("  No deadlocks/errors")
    for f in sorted(t.findings, key=lambda f: f.check not in ("deadlock", "property")):
        lines += [f"  {line}" for block in finding_lines(f) for line in block.split("\n")]
    return lines


def render(results: Sequence[FileResult], *, strict: bool = False) -> str:
    """The whole report: each file, its diagnostics, its targets, then one summary line."""
    out: list[str] = []
    for fr in results:
        out.append(f"== {fr.path}")
        for d in fr.diagnostics:
            out.append(render_diagnostic(d, fr.source))
        for t in fr.targets:
            out += target_lines(t)
        out.append("")
    s = summary(results, strict=strict)
    verdict = "FAILED" if s["failed"] else "OK"
    out.append(f"{verdict}: {_plural(s['files'], 'file')}, {_plural(s['targets'], 'target')}, "
               f"{_plural(s['errors'], 'error')}, {_plural(s['warnings'], 'warning')}"
               + (" (warnings fail with --strict)" if strict and s["warnings"] else ""))
    return "\n".join(out) + "\n"
