"""The static findings on one sequential process: nondeterministic choices and states never reached.

They need no search of a composition: `fsmlang check` reports them for every process it compiles.
"""

from __future__ import annotations

from collections.abc import Iterable

from ..diagnostics import Span
from ..model.lts import LTS
from .findings import Finding


def nondeterminism_findings(lts: LTS, severity: str = "warning") -> list[Finding]:
    """Every state with two transitions on one action, naming both successors and the choice's place."""
    out = []
    by_key: dict[tuple[int, int], list[int]] = {}
    for s, a, d in lts.transitions:
        by_key.setdefault((s, a), []).append(d)
    spans = lts.transition_spans or {}
    for (s, a), dests in sorted(by_key.items()):
        if len(dests) < 2 or a == 0:
            continue
        first, second = dests[0], dests[1]
        span = spans.get((s, a, second)) or spans.get((s, a, first))
        out.append(Finding(
            check="nondeterminism", severity=severity,
            message=(f"state {lts.state_name(s)} has two transitions on {lts.actions[a]}: to "
                     f"{lts.state_name(first)} and to {lts.state_name(second)}"),
            state=lts.state_name(s), span=span,
            details={"action": lts.actions[a],
                     "successors": [lts.state_name(d) for d in dests]}))
    return out


def unreachable_findings(name: str, unreachable: Iterable[tuple[str, Span | None]]) -> list[Finding]:
    """One warning per definition of process `name` with states never reached from its start, given
    as (state, place of its definition) pairs (an indexed definition names a few of its states)."""
    by_place: dict = {}
    for state, span in unreachable:
        by_place.setdefault(span, []).append(state)
    out = []
    for span, states in by_place.items():
        if len(states) == 1:
            what = f"{states[0]} is"
        else:
            shown = ", ".join(states[:3])
            what = f"{shown} and {len(states) - 3} more are" if len(states) > 3 else \
                f"{', '.join(states[:-1])} and {states[-1]} are"
        out.append(Finding(check="unreachable", severity="warning",
                           message=f"{what} never reached from the start of {name}",
                           state=states[0], span=span, details={"states": states}))
    return out
