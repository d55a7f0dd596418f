"""A check's FileResult as flat, positioned problems: what the editor shows, in `check`'s words and codes."""

from __future__ import annotations

from dataclasses import asdict, dataclass

from ..analysis.findings import FileResult, Finding, TargetResult
from ..diagnostics import Diagnostic, readable
from ..rules import RULES

# Diagnostics of these codes mean the editor's own state budget stopped a search, not a fault.
LIMIT_CODES = frozenset(code for code, rule in RULES.items() if rule.category == "limit")


@dataclass(frozen=True)
class Problem:
    """One diagnostic or finding: severity, rule code, message, 1-based span (0 = unknown), hint."""

    severity: str  # "error" | "warning" | "note"
    code: str
    message: str
    line: int
    column: int
    end_line: int
    end_column: int
    hint: str | None = None

    def __post_init__(self) -> None:
        # (a diagnostic's and a finding's message are cut already; an internal error's text is not)
        object.__setattr__(self, "message", readable(self.message))

    def to_json(self) -> dict:
        """The problem as a JSON object (the explore worker sends these to the server)."""
        return asdict(self)

    @staticmethod
    def from_json(obj: dict) -> Problem:
        """The inverse of `to_json`."""
        return Problem(**obj)


def _rule(item) -> str:
    """The rule code of a diagnostic or a finding (a finding's check kind names its rule)."""
    return getattr(item, "rule", None) or getattr(item, "code", None) or getattr(item, "check", "")


def from_diagnostic(d: Diagnostic) -> Problem:
    """A front-end diagnostic as a problem, its span kept."""
    s = d.span
    return Problem(d.severity, _rule(d), d.message, s.line, s.column, s.end_line, s.end_column, d.hint)


def from_finding(f: Finding, t: TargetResult) -> Problem:
    """A check's finding: placed where it is (else at its target), its trace in the message."""
    span = f.span if f.span is not None and f.span.line > 0 else t.span
    message = f.message if f.message.startswith(t.name) else f"{t.name}: {f.message}"
    if f.trace:
        message += "\n  " + "\n  ".join(f.trace)
    if f.cycle:
        message += "\n  cycle:\n  " + "\n  ".join(f.cycle)
    if span is None or span.line <= 0:
        return Problem(f.severity, _rule(f), message, 0, 0, 0, 0)
    return Problem(f.severity, _rule(f), message, span.line, span.column, span.end_line, span.end_column)


def problems_of(result: FileResult) -> list[Problem]:
    """Every diagnostic and finding of a checked file, diagnostics first, in the check's order."""
    out = [from_diagnostic(d) for d in result.diagnostics]
    for t in result.targets:
        out.extend(from_finding(f, t) for f in t.findings)
    return out


def as_budget_note(p: Problem, budget: int) -> Problem:
    """A search the editor's budget stopped is a note saying so, not an error in the spec (the
    hint to raise --max-states is the command line's, so it is left out)."""
    if p.code not in LIMIT_CODES:
        return p
    return Problem("note", p.code, f"{p.message} (the editor explores up to {budget:,} states; "
                   "`fsmlang check` goes further)", p.line, p.column, p.end_line, p.end_column)
