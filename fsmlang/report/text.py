"""The human report of `fsmlang check`, in LTSA's wording so that its users read it at a glance."""

from __future__ import annotations

from collections.abc import Sequence

from ..analysis.findings import FileResult, Finding, TargetResult
from ..diagnostics import Diagnostic, grouped, more_like_it
from ..diagnostics import render as render_diagnostic
from .jsonreport import searches_not_run, summary

INDENT = "    "  # trace actions sit one level below their heading, as in LTSA's output

# How a finding's severity is marked at the start of its first line; errors carry no mark (LTSA's
# own answers are errors), fsmlang's own checks say what they are.
_MARKS = {"error": "", "warning": "warning: ", "note": "note: "}


def _plural(n: int, word: str) -> str:
    """`1 state`, `2 states`."""
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def _actions(title: str, actions: Sequence[str]) -> list[str]:
    """A titled block with one action a line, indented as LTSA does (the title stays when empty)."""
    return [title, *(f"{INDENT}{a}" for a in actions)]


def _set_text(actions: Sequence[str]) -> str:
    """An action set as LTSA prints it: `{a, b}`."""
    return "{" + ", ".join(actions) + "}"


def _where(f: Finding) -> str:
    """` (line N)` when the finding points at a line of the spec."""
    return f" (line {f.span.line})" if f.span and f.span.line > 0 else ""


def _progress_lines(f: Finding, mark: str) -> list[str]:
    """LTSA's four blocks: the violation, the trace to the terminal set, a cycle in it, its actions.

    The "check safety" answer (ERROR reachable, details["reason"]) has no terminal set: one line.
    """
    if f.details.get("reason") == "error-reachable":
        return [f"{mark}{f.message}{_where(f)}"]
    if "progress" in f.details:
        lines = [f"{mark}Progress violation: {f.details['progress']}{_where(f)}"]
    elif "missing" in f.details:
        lines = [f"{mark}Progress violation for actions:{_where(f)}",
                 f"{INDENT}{_set_text(f.details['missing'])}"]
    else:
        lines = [f"{mark}{f.message}{_where(f)}"]
    lines += _actions("Trace to terminal set of states:", f.trace)
    lines += _actions("Cycle in terminal set:", f.cycle)
    present = f.details.get("actions_in_terminal_set")
    if present is not None:
        lines += ["Actions in terminal set:", f"{INDENT}{_set_text(present)}"]
    return lines


def _ltl_lines(f: Finding, mark: str) -> list[str]:
    """A liveness violation as LTSA prints it (trace and cycle); a safety one as a property trace."""
    name = f.details.get("assertion") or f.state or "?"
    lines = [f"{mark}Violation of LTL property: {name}{_where(f)}"]
    if f.cycle or f.details.get("kind") == "liveness":
        lines += _actions("Trace to terminal set of states:", f.trace)
        lines += _actions("Cycle in terminal set:", f.cycle)
    else:
        lines += _actions(f"Trace to property violation in {name}:", f.trace)
    return lines


def _own_check_lines(f: Finding, mark: str) -> list[str]:
    """fsmlang's own checks (nondeterminism, unreachable, releaser_conflict), in its own wording."""
    lines = [f"{mark or 'error: '}{f.check}: {f.message}{_where(f)}"]
    successors = f.details.get("successors") or ()
    if f.check == "nondeterminism" and len(successors) > 2:  # the message names only two
        lines.append(f"{INDENT}on {f.details.get('action', '?')} to: {', '.join(successors)}")
    if f.check == "releaser_conflict" and f.details.get("reachable") is False:
        lines.append(f"{INDENT}(this state is never reached from the start)")
    if f.trace:
        lines += _actions("Trace:", f.trace)
    if f.details.get("hint"):
        lines.append(f"hint: {f.details['hint']}")
    return lines


def finding_lines(f: Finding) -> list[str]:
    """The lines LTSA would print for one finding; warnings and notes are marked as such."""
    mark = _MARKS.get(f.severity, f"{f.severity}: ")
    if f.check == "deadlock":
        lines = [f"{mark}Trace to DEADLOCK:{_where(f)}", *(f"{INDENT}{a}" for a in f.trace)]
        if f.state:
            lines.append(f"{INDENT}(deadlocked in state {f.state})")
        return lines
    if f.check == "property":
        name = f.details.get("property") or f.state or "?"
        return [f"{mark}Trace to property violation in {name}:{_where(f)}",
                *(f"{INDENT}{a}" for a in f.trace)]
    if f.check == "progress":
        return _progress_lines(f, mark)
    if f.check == "ltl":
        return _ltl_lines(f, mark)
    return _own_check_lines(f, mark)


def is_explored(t: TargetResult) -> bool:
    """Whether deadlock, safety and progress were searched on `t`: false for a process listed only
    for its static findings (nondeterminism, unreachable states), which `check` marks `explored`."""
    return bool(getattr(t, "explored", True))


# LTSA's own answers (one per search) are never grouped; fsmlang's checks report one finding a state
_SEARCHES = ("deadlock", "property", "progress", "ltl")
MORE = "--all or --format json lists each"  # how to see the findings a group counts


def grouped_findings(findings: Sequence[Finding]) -> list[tuple[Finding, int]]:
    """Each finding with how many of its kind (check, severity, line) it stands for: the first of
    41 states with the same nondeterminism is shown, the other 40 counted."""
    groups: dict[tuple, list] = {}
    for i, f in enumerate(findings):
        key = (i,) if f.check in _SEARCHES else (f.check, f.severity, f.span.line if f.span else 0)
        groups.setdefault(key, [f, 0])[1] += 1
    return [(f, n) for f, n in groups.values()]


def more_findings(f: Finding, n: int, how: str = MORE) -> str:
    """The line under the first of `n` grouped findings."""
    where = f" at line {f.span.line}" if f.span and f.span.line > 0 else ""
    return f"  ... and {n - 1:,} more {f.check} {f.severity}s{where} ({how})"


def target_lines(t: TargetResult, *, every: bool = False) -> list[str]:
    """The header of a target, `No deadlocks/errors` when its safety holds, then its findings.

    Like LTSA, safety (deadlock and property) is reported first; progress and the rest follow.
    fsmlang's own findings of one kind on one line are said once with their count, unless `every`.
    """
    head = (f"{t.name} ({t.kind}): {_plural(t.states, 'state')}"
            + (f", {_plural(t.transitions, 'transition')}" if t.transitions >= 0 else ""))
    lines = [head]
    off = tuple(getattr(t, "not_checked", ()))
    if not is_explored(t):
        lines.append("  (not a target: only its own static checks ran)")
    elif t.kind == "controller":  # a synthesis target: realisability is its check
        if not any(f.check == "synthesis" for f in t.findings):
            lines.append("  Realisable: the synthesised controller satisfies its controllerSpec")
    elif not any(f.check in ("deadlock", "property") for f in t.findings):
        if "deadlock" not in off and "property" not in off:
            lines.append("  No deadlocks/errors")
        elif "deadlock" not in off or "property" not in off:
            lines.append("  No deadlocks" if "property" in off else "  No errors")
    searched_off = searches_not_run(t)
    if searched_off:  # the LTL ones are said per assertion; the static ones pass silently
        lines.append(f"  note: not checked (rules not selected): {', '.join(searched_off)}")
    ordered = sorted(t.findings, key=lambda f: f.check not in ("deadlock", "property"))
    for f, n in ([(f, 1) for f in ordered] if every else grouped_findings(ordered)):
        lines += [f"  {line}" for block in finding_lines(f) for line in block.split("\n")]
        if n > 1:
            lines.append(f"  {more_findings(f, n)}")
    lines += [f"  {line}" for line in assertion_lines(t)]
    return lines


def assertion_lines(t: TargetResult) -> list[str]:
    """A line for each `assert` that holds or was not checked (a violated one has its finding), so
    that none passes unmentioned."""
    out = []
    for v in getattr(t, "properties", ()):
        if v.kind != "assert" or (v.verdict == "violated" and not v.note):
            continue
        where = f" (line {v.span.line})" if v.span and v.span.line > 0 else ""
        if v.verdict == "holds":
            out.append(f"LTL property {v.name} holds{where}")
        elif v.verdict == "not_checked":
            out.append(f"note: LTL property {v.name} not checked: {v.note}{where}")
        else:
            out.append(f"note: LTL property {v.name} is violated: {v.note}{where}")
    return out


def diagnostic_text(d: Diagnostic, fr: FileResult) -> str:
    """A diagnostic with its caret line; one without a position (a missing file, a search past its
    limit) is said of the file, `path: error: message`, rather than at a made-up line 0."""
    if d.span.line > 0:
        return render_diagnostic(d, fr.source)
    hint = f"\n  hint: {d.hint}" if d.hint else ""
    return f"{fr.path}: {d.severity}: {d.message}{hint}"


def render(results: Sequence[FileResult], *, strict: bool = False, every: bool = False) -> str:
    """The whole report: each file, its diagnostics, its targets, then one summary line; repeats of
    one kind at one place are counted after the first, unless `every`."""
    out: list[str] = []
    for fr in results:
        out.append(f"== {fr.path}")
        for d, n in ([(d, 1) for d in fr.diagnostics] if every else grouped(fr.diagnostics)):
            out.append(diagnostic_text(d, fr))
            if n > 1:
                out.append(more_like_it(d, n, MORE))
        for t in fr.targets:
            out += target_lines(t, every=every)
        out.append("")
    s = summary(results, strict=strict)
    verdict = "FAILED" if s["failed"] else "OK"
    notes = f", {_plural(s['notes'], 'note')}" if s["notes"] else ""
    out.append(f"{verdict}: {_plural(s['files'], 'file')}, {_plural(s['targets'], 'target')}, "
               f"{_plural(s['errors'], 'error')}, {_plural(s['warnings'], 'warning')}{notes}"
               + (" (warnings fail with --strict)" if strict and s["warnings"] else ""))
    return "\n".join(out) + "\n"
