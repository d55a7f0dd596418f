"""Safety findings in LTSA's words: "Trace to DEADLOCK:", "Trace to property violation in P:"."""

from __future__ import annotations

from .findings import Finding
from .search import SearchResult
from .steps import path_to, property_span, steps_along

__all__ = ["NO_ERRORS", "safety_findings", "safety_summary"]

NO_ERRORS = "No deadlocks/errors"


def safety_findings(result: SearchResult) -> list[Finding]:
    """One finding per component that can reach ERROR and one for deadlock; LTSA's first one first."""
    out: list[Finding] = []
    g = result.graph
    for v in result.violations:
        steps = ()
        span = related = None
        if v.src >= 0:
            states = [*path_to(g, v.src), -1]
            steps = steps_along(g, states, [*g.trace_to(v.src), v.act])
            # the cause: the action that takes the property to ERROR, where the process does it
            span = steps[-1].span if steps else None
            related = property_span(g, v.machine, g.tables.actions[v.act])
            span = span or related
        out.append(Finding(
            check="property", severity="error",
            message=f"Trace to property violation in {v.component}:",
            trace=v.trace, details={"property": v.component}, span=span, steps=steps,
            related=((f"{g.tables.actions[v.act]} in {v.component}", related),) if related else (),
        ))
    if result.deadlock_trace is not None:
        steps = ()
        span = None
        if result.deadlock_id is not None:
            states = path_to(g, result.deadlock_id)
            steps = steps_along(g, states, g.trace_to(result.deadlock_id))
            span = _deadlock_span(g, result.deadlock_id, steps)
        out.append(Finding(
            check="deadlock", severity="error", message="Trace to DEADLOCK:",
            trace=result.deadlock_trace, state=result.deadlock_state,
            details={"deadlock_states": result.deadlock_count}, span=span, steps=steps,
        ))
    if result.verdict == "DEADLOCK":
        out.sort(key=lambda f: f.check != "deadlock")
    return out


def _deadlock_span(g, state: int, steps):
    """Where a deadlock is caused: the last step into it with a known place; else (the start state
    deadlocks) where a stuck component's state is written, e.g. its STOP."""
    for st in reversed(steps):
        if st.span is not None:
            return st.span
    t = g.tables
    row = g.codes[state: state + 1]
    for i, comp in enumerate(g.product.components):
        local = int(t.decode(row, i)[0])
        stuck = not any(s == local for s, _, _ in comp.transitions)
        spans = comp.state_spans or ()
        if stuck and local < len(spans) and spans[local] is not None and spans[local].line > 0:
            return spans[local]
    return None


def safety_summary(result: SearchResult) -> str:
    """LTSA's one-line answer: the first finding's heading, or "No deadlocks/errors"."""
    found = safety_findings(result)
    return found[0].message if found else NO_ERRORS
