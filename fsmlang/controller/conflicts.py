"""Releaser conflicts: states where two releasers may be true at once and `step()` picks by priority.

The priority is the binding's (controller.binding.ReleaserPolicy): by default the spec's alphabet
order, first listed wins; a binding may rank releasers otherwise or choose fairly (seeded random).

A spec declares releasers that can never be true together with an ordinary FSP set whose name is
`EXCLUSIVE` or starts with `EXCLUSIVE_` (LTSA parses it as any other set):

    set EXCLUSIVE_COLOUR = {red_visible, blue_visible}

Every pair of members of such a set is mutually exclusive, in every process of the spec.
"""

from __future__ import annotations

import re
from collections.abc import Mapping

from ..analysis.findings import Finding
from ..model.lts import LTS

EXCLUSIVE_PREFIX = "EXCLUSIVE"


def is_exclusive_set_name(name: str) -> bool:
    """Whether a set of this name declares its members mutually exclusive."""
    return name == EXCLUSIVE_PREFIX or name.startswith(EXCLUSIVE_PREFIX + "_")


def exclusive_pairs(sets: Mapping[str, frozenset[str]]) -> frozenset[frozenset[str]]:
    """Every unordered pair of releasers that some EXCLUSIVE set declares never true together."""
    pairs = set()
    for name, members in sets.items():
        if is_exclusive_set_name(name):
            ms = sorted(members)
            pairs.update(frozenset((a, b)) for i, a in enumerate(ms) for b in ms[i + 1:])
    return frozenset(pairs)


def _shortest_traces(lts: LTS) -> dict[int, tuple[str, ...]]:
    """Shortest action sequence from the start to each reachable state (lowest action on ties)."""
    from ..model import graph

    moves: list[list[tuple[int, int]]] = [[] for _ in range(lts.n_states)]
    for s, a, d in lts.transitions:  # sorted by action: a state first reached by its lowest action
        if d >= 0:
            moves[s].append((a, d))
    parent = graph.bfs_parents(0, lambda v: moves[v])
    return {t: tuple(lts.actions[a] for a in graph.path_labels(parent, t)) for t in parent}


def releaser_conflicts(lts: LTS, sets: Mapping[str, frozenset[str]] | None = None) -> list[Finding]:
    """One warning per state offering two releasers not declared exclusive: which one `step()` fires.

    `sets` are the spec's set declarations (name -> members); names of members that are not in this
    LTS's alphabet are ignored, since sets are shared by every process of a spec.
    """
    exclusive = exclusive_pairs(sets or {})
    traces = _shortest_traces(lts)
    findings = []
    for s, moves in enumerate(lts.out_table()):
        offered: dict[str, str] = {}  # releaser -> target name, in spec order
        for a, d in moves:
            if a != 0:
                offered.setdefault(lts.actions[a], lts.state_name(d))
        order = list(offered)
        wins = [(w, lose) for i, w in enumerate(order) for lose in order[i + 1:]
                if frozenset((w, lose)) not in exclusive]
        if not wins:
            continue
        state = lts.state_name(s)
        by_winner: dict[str, list[str]] = {}
        for w, lose in wins:
            by_winner.setdefault(w, []).append(lose)
        said = "; ".join(f"{w} (to {offered[w]}) wins over {', '.join(ls)}"
                         for w, ls in by_winner.items())
        involved = [r for r in order if any(r in p for p in wins)]
        span = lts.state_spans[s] if lts.state_spans else None
        findings.append(Finding(
            check="releaser_conflict",
            severity="warning",
            message=f"state {state}: when several releasers are true at once, step() fires the "
                    f"first in spec order: {said}; priority {' > '.join(involved)} (a binding's "
                    f"ReleaserPolicy may rank them otherwise, or choose fairly: policy=fair)",
            trace=traces.get(s, ()),
            state=state,
            span=span or lts.span,
            details={
                "process": lts.name,
                "order": order,
                "priority": involved,  # the default ReleaserPolicy's ranking, highest first
                "wins": [list(p) for p in wins],
                "targets": dict(offered),
                "reachable": s in traces,
                "hint": f"if they can never be true together, declare "
                        f"set EXCLUSIVE_{re.sub('[^A-Za-z0-9]', '_', state)} = "
                        f"{{{', '.join(involved)}}}",
            },
        ))
    return findings
