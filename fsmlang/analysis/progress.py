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
    from scipy.sparse import csr_matrix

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


def _csr(g: StateGraph) -> csr_matrix:
    """The reachable graph without ERROR; data holds edge index + 1 so that edges can be named."""
    return graph_module.csr_by_source(g.n_reached, g.edge_src, g.edge_dst)


def terminal_sets(g: StateGraph) -> list[TerminalSet]:
    """The terminal sets of the explored graph, ordered by their root's BFS id."""
    import numpy as np

    if g.edge_src is None:
        raise ValueError("progress needs a StateGraph explored with record_edges=True")
    label, terminal = graph_module.terminal_labels(g.n_reached, g.edge_src, g.edge_dst)
    terminal_state = terminal[label]
    members = np.flatnonzero(terminal_state)
    if not len(members):
        return []
    lab = label[members]
    order = np.lexsort((members, lab))
    members, lab = members[order], lab[order]
    cuts = np.flatnonzero(np.r_[True, lab[1:] != lab[:-1]])
    groups = np.split(members, cuts[1:])
    # visible actions inside each terminal set (terminal sets keep their edges inside)
    src = g.edge_src
    inside = np.flatnonzero(terminal_state[src])
    inside = inside[g.tables.visible[g.edge_act[inside]]]
    pairs = np.unique(np.stack([label[src[inside]].astype(np.int64),
                                g.edge_act[inside].astype(np.int64)], axis=1), axis=0)
    acts: dict[int, set[int]] = {}
    for lb, a in pairs.tolist():
        acts.setdefault(lb, set()).add(a)
    out = [TerminalSet(grp, frozenset(acts.get(int(label[grp[0]]), ()))) for grp in groups]
    out.sort(key=lambda ts: ts.root)
    return out


class _LazyCsr:
    """The explored graph as a CSR matrix, built on first use: most violations (a deadlock, a
    one-state loop) need none, and on a big graph it costs several bytes an edge."""

    def __init__(self, g: StateGraph):
        self.g, self._csr = g, None

    def get(self) -> csr_matrix:
        if self._csr is None:
            self._csr = _csr(self.g)
        return self._csr


def _cycle(g: StateGraph, ts: TerminalSet, graph: _LazyCsr) -> list[int]:
    """Action ids of a cycle through the root: its first transition, then a shortest way back."""
    import numpy as np

    root = ts.root
    # (the bounds in the edges' own dtype: a list of ints would make numpy copy the whole array)
    lo, hi = np.searchsorted(g.edge_src, np.array([root, root + 1], dtype=g.edge_src.dtype))
    into_states = np.flatnonzero(g.edge_dst[lo:hi] >= 0)  # (a terminal set has no ERROR edge)
    if not len(into_states):
        return []
    first_edge = int(lo + into_states[0])
    act, nxt = int(g.edge_act[first_edge]), int(g.edge_dst[first_edge])
    if nxt == root:
        return [act]
    back = graph_module.bfs_path(graph.get(), nxt, root)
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
    graph = _LazyCsr(g)
    acts = g.tables.actions
    vis_ids = [i for i in range(1, len(acts)) if g.tables.visible[i]]

    def finding(ts: TerminalSet, message: str, span: Span | None, **details) -> Finding:
        present = sorted(ts.actions)
        to_root, cycle = g.trace_to(ts.root), _cycle(g, ts, graph)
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
