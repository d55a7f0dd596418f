"""Safety findings in LTSA's words: "Trace to DEADLOCK:", "Trace to property violation in P:"."""

from __future__ import annotations

from .findings import Finding
from .search import SearchResult

__all__ = ["NO_ERRORS", "safety_findings", "safety_summary"]

NO_ERRORS = "No deadlocks/errors"


def safety_findings(result: SearchResult) -> list[Finding]:
    """One finding per component that can reach ERROR and one for deadlock; LTSA's first one first."""
    out: list[Finding] = []
    for v in result.violations:
        out.append(Finding(
            check="property", severity="error",
            message=f"Trace to property violation in {v.component}:",
            trace=v.trace, details={"property": v.component},
        ))
    if result.deadlock_trace is not None:
        out.append(Finding(
            check="deadlock", severity="error", message="Trace to DEADLOCK:",
            trace=result.deadlock_trace, state=result.deadlock_state,
            details={"deadlock_states": result.deadlock_count},
        ))
    if result.verdict == "DEADLOCK":
        out.sort(key=lambda f: f.check != "deadlock")
    return out


def safety_summary(result: SearchResult) -> str:
    """LTSA's one-line answer: the first finding's heading, or "No deadlocks/errors"."""
    found = safety_findings(result)
    return found[0].message if found else NO_ERRORS
