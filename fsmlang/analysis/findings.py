"""Findings: the answers of the checks (a deadlock is a result with a trace, not an exception)."""

from __future__ import annotations

from dataclasses import field
from typing import Literal

from ..diagnostics import MAX_WORD, Span, readable
from ..records import record, seal
from ..rules import FINDING_CODES

# The check kinds, as they appear in reports (JSON "check", SARIF rule ids, JUnit case names): the
# registry's finding rules, in its order.
CHECKS = FINDING_CODES

VerdictKind = Literal["safety", "progress", "assert"]
VerdictValue = Literal["holds", "violated", "not_checked"]


@record
class Finding:
    """One result of one check on one target.

    `trace` is the shortest action sequence from the start state that shows the finding; `cycle` the
    actions of the cycle for progress and LTL findings; `state` names the state concerned, when one is.
    """

    check: str  # the rule's code (fsmlang.rules): one of CHECKS
    severity: str  # "error" (fails the check) | "warning" (fails only with --strict) | "note" (never)
    message: str
    trace: tuple[str, ...] = ()
    cycle: tuple[str, ...] = ()
    state: str | None = None
    span: Span | None = None
    # Extra facts a report may show (e.g. the property's name, both successors of a choice).
    details: dict = field(default_factory=dict, compare=False)
    # One Step (action, state after it, where the action is written) per trace action, then per cycle
    # action, when the check could follow the path; () otherwise.
    steps: tuple = field(default=(), compare=False)
    # Other places that explain the finding, as (message, Span): e.g. the property's own line.
    related: tuple = field(default=(), compare=False)

    def __post_init__(self) -> None:
        if len(self.message) > MAX_WORD:  # (a state of 200 components, a 1 MB action name)
            object.__setattr__(self, "message", readable(self.message))

    def to_json(self) -> dict:
        """The finding as the `fsmlang.check/1` JSON report shapes it."""
        out: dict[str, object] = {
            "check": self.check,
            "severity": self.severity,
            "message": self.message,
            "trace": list(self.trace),
            "cycle": list(self.cycle),
            "state": self.state,
            "line": self.span.line if self.span else None,
            "column": self.span.column if self.span else None,
        }
        if self.details:
            out["details"] = self.details
        if self.steps:
            out["steps"] = [{"action": s.action, "state": s.state,
                             "line": s.span.line if s.span else None,
                             "column": s.span.column if s.span else None}
                            for s in self.steps]
        return out


@record
class Verdict:
    """What became of one declared property on one target: a safety property composed into it, a
    `progress` property, or an `assert`; `note` says why one was not checked (or that its finding is
    suppressed), so none goes unmentioned."""

    name: str
    kind: VerdictKind
    verdict: VerdictValue
    span: Span | None = None
    note: str | None = None

    def to_json(self) -> dict:
        """The verdict as the `fsmlang.check/1` JSON report shapes it."""
        out = {"name": self.name, "kind": self.kind, "verdict": self.verdict,
               "line": self.span.line if self.span else None}
        if self.note:
            out["note"] = self.note
        return out


@record
class TargetResult:
    """Everything checked on one target (a process or a composite)."""

    name: str
    kind: str  # "process" | "composite" | "property"
    states: int
    transitions: int
    findings: tuple[Finding, ...]
    span: Span | None = None
    # False for a process listed only for its static findings (nondeterminism, unreachable states):
    # nothing searched it, so reports must not say "No deadlocks/errors" for it.
    explored: bool = True
    # The declared properties the target was checked against, each with its verdict.
    properties: tuple[Verdict, ...] = ()
    # The checks not run on it because their rules are off (so no report says they passed).
    not_checked: tuple[str, ...] = ()

    @property
    def failed(self) -> bool:
        """Whether any finding is an error."""
        return any(f.severity == "error" for f in self.findings)

    def to_json(self) -> dict:
        """The target as the `fsmlang.check/1` JSON report shapes it."""
        return {
            "name": self.name,
            "kind": self.kind,
            "states": self.states,
            "transitions": self.transitions,
            "findings": [f.to_json() for f in self.findings],
            "properties": [v.to_json() for v in self.properties],
            "not_checked": list(self.not_checked),
        }


@record
class FileResult:
    """One checked file: its diagnostics (errors stop checking) and the results of its targets."""

    path: str
    source: str | None
    diagnostics: tuple  # tuple[Diagnostic, ...]
    targets: tuple[TargetResult, ...]

    @property
    def has_errors(self) -> bool:
        """Whether the file itself is wrong (a diagnostic of severity error)."""
        return any(d.severity == "error" for d in self.diagnostics)


seal(__name__)  # the records above get their methods, made at once
