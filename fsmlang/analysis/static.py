"""The static findings on one sequential process: nondeterministic choices and states never reached.

They need no search of a composition: `fsmlang check` reports them for every process it compiles.
"""

from __future__ import annotations

from bisect import bisect_left
from collections.abc import Iterable

from ..diagnostics import Span
from ..model.lts import ERROR, LTS
from .findings import Finding


def nondeterminism_findings(lts: LTS, severity: str = "warning") -> list[Finding]:
    """Every state with two transitions on one action, naming both successors and the choice's place.

    One pass over the sorted transitions: the moves of one (state, action) are adjacent there, in
    ascending target order.
    """
    trans = lts.transitions
    twice = sorted({(s, a) for (s, a, _), (s2, a2, _) in zip(trans, trans[1:])
                    if s == s2 and a == a2 and a != 0})
    out = []
    spans = (lts.transition_spans or {}) if twice else {}  # (read only to place a finding)
    for s, a in twice:
        k = bisect_left(trans, (s, a, ERROR))
        dests = []
        while k < len(trans) and trans[k][0] == s and trans[k][1] == a:
            dests.append(trans[k][2])
            k += 1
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
