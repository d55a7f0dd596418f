"""Deadlock, safety and progress of one sequential process in plain Python, so `check` starts fast.

A lone process is small (its states are written out in the spec); numpy, scipy and networkx together
cost several times a small spec's whole check in import time alone, so this module walks the LTS with
lists. It answers exactly what `search` + `progress_findings` answer on `Product((lts,))`: the same
breadth-first numbering, counts, first deadlock, first ERROR, verdict, terminal sets, traces and cycles
(tests/analysis/test_sequential.py compares the two on every process of the corpus).
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import accumulate

from ..limits import Limits
from ..model import graph
from ..model.lts import ERROR, LTS
from .findings import Finding
from .progress import SAFETY_FIRST, ProgressSpec
from .search import PropertyViolation, SearchResult

__all__ = ["MAX_TRANSITIONS", "SequentialGraph", "explore_sequential", "progress_sequential"]

# Lists beat the numpy engine on one process at every size measured (a 45,000-transition process in a
# quarter of the time, numpy's import included; 450,000 transitions still in two thirds); the bound
# keeps the lists' memory (about 220 bytes a transition, measured) under a gigabyte
MAX_TRANSITIONS = 3_000_000
_CHECK_EVERY = (1 << 15) - 1  # the limits are looked at every 32,768 states


class SequentialGraph:
    """The reachable part of one LTS in breadth-first order: ids, parents, edges in LTSA's order.

    Invariant: `order[i]` is the LTS state with BFS id i; `acts[i]` and `dsts[i]` are the actions and
    the targets (BFS ids, or ERROR) of its moves, side by side, in the LTS's transition order, which is
    LTSA's eligible-transition order for a lone process.
    """

    def __init__(self, lts: LTS, limits: Limits | None = None):
        """The search of `lts`; `limits` (if given) has its clock and memory looked at as it goes."""
        order = [0]
        self.parent = [-1]
        self.via = [0]
        self.depth = [0]
        self.acts: list[list[int]] = []
        self.dsts: list[list[int]] = []
        self.first_error: tuple[int, int] | None = None
        self.error_edges: list[tuple[int, int]] = []  # (src id, action), in queue order
        self.lts = lts
        self.order = order
        self.limits = limits
        self._breadth_first(lts.transitions, _first_moves(lts.transitions, lts.n_states))
        end = min(lts.end_states) if lts.end_states else -1
        can_end = end > 0  # LTSA's isEND for one component (see packed.PackedTables)
        stuck = [s for s in range(len(order)) if not self.dsts[s]]
        self.ends = [s for s in stuck if can_end and order[s] == end]
        self.deadlocks = [s for s in stuck if not (can_end and order[s] == end)]
        self.n_transitions = sum(map(len, self.dsts))

    def _breadth_first(self, trans: Sequence[tuple[int, int, int]], first: list[int]) -> None:
        """Number the reachable states in queue order, recording each one's moves, parent and depth
        and the moves into ERROR (the state's moves are trans[first[s]:first[s + 1]])."""
        order, parent, via, depth = self.order, self.parent, self.via, self.depth
        ident = [-1] * (len(first) - 1)  # LTS state -> BFS id (-1: not reached yet)
        ident[0] = 0
        all_acts, all_dsts = self.acts, self.dsts
        fresh_next = 0  # states of depth d+1 found so far, while depth d is expanded
        cur_depth = 0
        limits = self.limits
        for i, s in enumerate(order):  # (order grows while it is walked: the queue)
            if limits is not None and not i & _CHECK_EVERY:
                limits.check(self.lts.name, self.lts.span, f"{i:,} of its states searched")
            if depth[i] != cur_depth:
                cur_depth, fresh_next = depth[i], 0
            acts, dsts = [], []
            for _, a, d in trans[first[s]:first[s + 1]]:
                acts.append(a)
                if d == ERROR:
                    if self.first_error is None:
                        self.first_error = (cur_depth + 1, fresh_next)
                    self.error_edges.append((i, a))
                    dsts.append(ERROR)
                    continue
                j = ident[d]
                if j < 0:
                    j = ident[d] = len(order)
                    order.append(d)
                    parent.append(i)
                    via.append(a)
                    depth.append(cur_depth + 1)
                    fresh_next += 1
                dsts.append(j)
            all_acts.append(acts)
            all_dsts.append(dsts)

    @property
    def n_reached(self) -> int:
        """Distinct states reached."""
        return len(self.order)

    @property
    def n_states(self) -> int:
        """LTSA's count: END states once (a lone process has at most one)."""
        return self.n_reached - max(0, len(self.ends) - 1)

    def trace_to(self, state: int) -> list[int]:
        """Action ids of the BFS-tree path from the start to `state`."""
        out: list[int] = []
        while state > 0:
            out.append(self.via[state])
            state = self.parent[state]
        out.reverse()
        return out

    def names(self, ids: Sequence[int]) -> tuple[str, ...]:
        """Action names of ids (a lone process hides nothing at this level)."""
        return tuple(self.lts.actions[a] for a in ids)

    def state_label(self, state: int) -> str:
        """The LTS's own name for a BFS id."""
        return self.lts.state_names[self.order[state]]


def _first_moves(trans: Sequence[tuple[int, int, int]], n: int) -> list[int]:
    """first[s]: the place of state s's first move in the sorted transitions (first[n]: their
    number), so trans[first[s]:first[s + 1]] are the moves of s."""
    first = [0] * (n + 1)
    for s, _, _ in trans:
        first[s + 1] += 1
    return list(accumulate(first))


def explore_sequential(lts: LTS, limits: Limits | None = None) -> tuple[SequentialGraph, SearchResult]:
    """The safety search of one LTS: the SearchResult `search(Product((lts,)))` would give (within
    `limits`, if given)."""
    g = SequentialGraph(lts, limits)
    deadlock_trace = deadlock_state = None
    first_dl = None
    if g.deadlocks:
        d = g.deadlocks[0]  # ids are queue order: the first met
        first_dl = (g.depth[d], d - g.depth.index(g.depth[d]))  # (depth, place in its layer)
        deadlock_trace = g.names(g.trace_to(d))
        deadlock_state = g.state_label(d)
    violations = []
    if g.error_edges:
        src, act = g.error_edges[0]
        violations.append(PropertyViolation(lts.name, g.names([*g.trace_to(src), act]), lts.is_property))
    verdict = "OK"
    if first_dl is not None and (g.first_error is None or first_dl < g.first_error):
        verdict = "DEADLOCK"
    elif g.first_error is not None:
        verdict = "PROPERTY_VIOLATION"
    result = SearchResult(
        name=lts.name, states=g.n_states, transitions=g.n_transitions, depth=g.depth[-1],
        deadlock_count=len(g.deadlocks), deadlock_trace=deadlock_trace, deadlock_state=deadlock_state,
        deadlock_id=None, violations=tuple(violations), verdict=verdict, graph=None)
    return g, result


def _components(g: SequentialGraph) -> tuple[list[int], int]:
    """Strongly connected component label of each state (edges to ERROR ignored), and how many.

    The start state's component is the states that reach it (every state is reached from it),
    found by one backward search; Tarjan's algorithm labels the others, passing over those as over
    any finished component. A process that always can return to its start (the common case) is one
    component, and Tarjan has nothing left to do. (fsmlang.model.graph's list algorithms: numpy,
    scipy or networkx alone would cost more to import than the whole check of a small spec.)
    """
    done = [-1] * g.n_reached
    for v in graph.reaching(g.dsts, [0]):
        done[v] = 0
    return graph.list_components(g.dsts, done, first=1)


def _terminal_sets(g: SequentialGraph) -> list[tuple[list[int], frozenset[int]]]:
    """(states ascending, visible action ids) of each terminal set, ordered by the smallest state."""
    label, comps = _components(g)
    if comps == 1:  # one component: it is terminal unless a move leads to ERROR
        return [] if g.error_edges else \
            [(list(range(g.n_reached)), frozenset(set().union(*g.acts)) - {0})]  # 0 is tau
    is_open = graph.list_terminal(g.dsts, label)  # the components some move leaves
    members: dict[int, list[int]] = {}
    acts: dict[int, set[int]] = {}
    for v in range(g.n_reached):
        lb = label[v]
        if lb in is_open:
            continue
        members.setdefault(lb, []).append(v)
        acts.setdefault(lb, set()).update(g.acts[v])
    for present in acts.values():
        present.discard(0)  # 0 is tau
    return sorted(((m, frozenset(acts[lb])) for lb, m in members.items()), key=lambda x: x[0][0])


def _cycle(g: SequentialGraph, root: int) -> list[int]:
    """A cycle through `root`: its first transition, then a breadth-first shortest way back."""
    first = next(((a, w) for a, w in zip(g.acts[root], g.dsts[root]) if w >= 0), None)
    if first is None:
        return []
    act, nxt = first
    if nxt == root:
        return [act]

    def moves(u: int):  # the first edge between two states names the step (as bfs_path's does)
        return ((a, w) for a, w in zip(g.acts[u], g.dsts[u]) if w >= 0)
    found = graph.shortest_path(nxt, moves, lambda u, v: v == root)
    assert found is not None  # root and nxt share a terminal set
    return [act, *found[0]]


def progress_sequential(g: SequentialGraph, specs: Sequence[ProgressSpec] = ()) -> list[Finding]:
    """What `progress_findings` says of the same LTS explored by the numpy engine."""
    out: list[Finding] = []
    if g.error_edges:
        out.append(Finding(check="progress", severity="note", message=SAFETY_FIRST,
                           details={"reason": "error-reachable"}))
    sets = _terminal_sets(g)
    if not sets:
        return out
    acts = g.lts.actions

    def finding(states: list[int], present_ids: frozenset[int], message: str, span, **details):
        root = states[0]
        return Finding(
            check="progress", severity="error", message=message,
            trace=g.names(g.trace_to(root)), cycle=g.names(_cycle(g, root)),
            state=g.state_label(root), span=span,
            details={"terminal_set_states": len(states),
                     "actions_in_terminal_set": [acts[a] for a in sorted(present_ids)], **details})

    if not specs:
        for states, present_ids in sets:
            missing = [acts[a] for a in range(1, len(acts)) if a not in present_ids]
            if missing:
                out.append(finding(states, present_ids,
                                   "Progress violation for actions: {" + ", ".join(missing) + "}",
                                   None, missing=missing))
                break
        return out
    for spec in specs:
        for states, present_ids in sets:
            if spec.violated_by(frozenset(acts[a] for a in present_ids)):
                out.append(finding(states, present_ids, f"Progress violation: {spec.name}", spec.span,
                                   progress=spec.name))
                break
    return out
