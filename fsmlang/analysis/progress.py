"""Progress (liveness) checks as LTSA does them, on the terminal sets of states of a system.

A terminal set is a strongly connected set of reachable states with no transition leaving it (to
another set or to ERROR); a state without successors (deadlock or END) is one, with no actions.
`progress P = {a, b}` is violated by a terminal set containing none of a, b; `progress P = if {c}
then {a}` by one containing c but not a; with no progress declared, LTSA requires every visible action
of the alphabet in every terminal set. Hidden actions are tau and never count. When ERROR is
reachable LTSA stops with "Safety property violation detected - check safety." (a progress failure
in its verdict).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from ..diagnostics import Span
from ..model import graph as graph_module
from ..model.formulas import ProgressSpec  # noqa: F401 (re-exported: the checker's public name)
from ..records import record, seal
from .findings import Finding
from .steps import path_to, steps_along, walk

if TYPE_CHECKING:
    import numpy as np

    from ..model.stategraph import StateGraph

__all__ = ["SAFETY_FIRST", "ProgressSpec", "TerminalSet", "progress_findings", "terminal_sets"]

SAFETY_FIRST = "Safety property violation detected - check safety."


@record
class TerminalSet:
    """One terminal strongly connected set: its states (graph ids, BFS order) and its visible action ids."""

    states: np.ndarray
    actions: frozenset[int]

    @property
    def root(self) -> int:
        """The member closest to the start (the smallest BFS id): where the reported trace leads."""
        return int(self.states[0])


seal(__name__)  # the records above get their methods, made at once


def terminal_sets(g: StateGraph) -> list[TerminalSet]:
    """The terminal sets of the explored graph, ordered by their root's BFS id."""
    import numpy as np

    from ..model import budget

    if not g.has_edges:
        raise ValueError("progress needs a StateGraph explored with record_edges=True")
    budget.check(g.product.name, g.product.span,
                 f"finding the terminal sets of {g.n_reached:,} states, {len(g.edge_dst):,} transitions",
                 graph_module.terminal_labels_bytes(g.edge_start, g.edge_dst))
    label, terminal = graph_module.terminal_labels(g.edge_start, g.edge_dst)
    members = np.flatnonzero(terminal[label])
    if not len(members):
        return []
    lab = label[members]
    order = np.lexsort((members, lab))
    members, lab = members[order], lab[order]
    cuts = np.flatnonzero(np.r_[True, lab[1:] != lab[:-1]])
    groups = np.split(members, cuts[1:])
    acts = _visible_actions_inside(g, members, lab)
    out = [TerminalSet(grp, frozenset(acts.get(int(label[grp[0]]), ()))) for grp in groups]
    out.sort(key=lambda ts: ts.root)
    return out


_MEMBERS_A_PASS = 1 << 18  # terminal states whose edges are read together (bounds the temporaries)


def _visible_actions_inside(g: StateGraph, members: np.ndarray, lab: np.ndarray) -> dict[int, set[int]]:
    """{label: the visible action ids of its edges} for terminal states `members` with labels `lab`
    (a terminal set's edges stay inside it), a bounded pass of members at a time."""
    import numpy as np

    start, n_act = g.edge_start, len(g.tables.actions)
    keys = []
    for at in range(0, len(members), _MEMBERS_A_PASS):
        m = members[at:at + _MEMBERS_A_PASS]
        lo = start[m].astype(np.int64)
        count = start[m + 1] - lo
        total = int(count.sum())
        first = np.cumsum(count) - count  # each member's first place among these edges
        edge = np.arange(total, dtype=np.int64) + np.repeat(lo - first, count)
        act = g.edge_act[edge]
        seen = g.tables.visible[act]
        keys.append(np.unique(np.repeat(lab[at:at + _MEMBERS_A_PASS].astype(np.int64), count)[seen]
                              * n_act + act[seen]))
    acts: dict[int, set[int]] = {}
    for key in np.unique(np.concatenate(keys)).tolist():
        acts.setdefault(key // n_act, set()).add(key % n_act)
    return acts


def _cycle(g: StateGraph, ts: TerminalSet) -> list[int]:
    """Action ids of a cycle through the root: its first transition, then a shortest way back."""
    import numpy as np

    root = ts.root
    lo, hi = g.edge_range(root)
    into_states = np.flatnonzero(g.edge_dst[lo:hi] >= 0)  # (a terminal set has no ERROR edge)
    if not len(into_states):
        return []
    first_edge = int(lo + into_states[0])
    act, nxt = int(g.edge_act[first_edge]), int(g.edge_dst[first_edge])
    if nxt == root:
        return [act]
    back = graph_module.offsets_path(g.edge_start, g.edge_dst, nxt, root)
    return [act, *(int(g.edge_act[e]) for e in back)]


def _names(g: StateGraph, ids) -> tuple[str, ...]:
    return tuple(g.action_names(ids))


def _set_text(names) -> str:
    return "{" + ", ".join(names) + "}"


def progress_findings(g: StateGraph, specs: Sequence[ProgressSpec] = ()) -> list[Finding]:
    """Progress findings: one per violated progress property (LTSA's default check when none given).

    Each names the terminal set nearest the start that violates it: the trace to it, a cycle in it, and
    the actions it contains. ERROR reachable gives LTSA's "check safety" warning (the property finding
    itself comes from the safety check).
    """
    out: list[Finding] = []
    if len(g.error_edges):
        # a note, not a second problem: the property finding is the one bug (LTSA's own remark)
        out.append(Finding(check="progress", severity="note", message=SAFETY_FIRST,
                           details={"reason": "error-reachable"}))
    sets = terminal_sets(g)
    if not sets:
        return out
    acts = g.tables.actions
    vis_ids = [i for i in range(1, len(acts)) if g.tables.visible[i]]

    def finding(ts: TerminalSet, message: str, span: Span | None, **details) -> Finding:
        present = sorted(ts.actions)
        to_root, cycle = g.trace_to(ts.root), _cycle(g, ts)
        path = path_to(g, ts.root)
        steps = steps_along(g, path, to_root) + steps_along(g, walk(g, ts.root, cycle), cycle)
        return Finding(
            check="progress", severity="error", message=message,
            trace=_names(g, to_root), cycle=_names(g, cycle), steps=steps,
            state=g.state_label(ts.root), span=span,
            details={"terminal_set_states": len(ts.states),
                     "actions_in_terminal_set": [acts[a] for a in present], **details},
        )

    if not specs:
        for ts in sets:
            missing = [acts[a] for a in vis_ids if a not in ts.actions]
            if missing:
                out.append(finding(ts, "Progress violation for actions: " + _set_text(missing), None,
                                   missing=missing))
                break
        return out
    for spec in specs:
        for ts in sets:
            present = frozenset(acts[a] for a in ts.actions)
            if spec.violated_by(present):
                out.append(finding(ts, f"Progress violation: {spec.name}", spec.span, progress=spec.name))
                break
    return out
