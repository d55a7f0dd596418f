"""Minimisation and determinisation of an LTS, as LTSA's `minimal` and `deterministic` do them.

* `strong(lts)`: the quotient by strong bisimulation (tau is an ordinary action).
* `weak(lts)`: LTSA's `minimal ||S`: first its tau reduction (`removeNonDetTau`: a state whose only
  moves are tau is bypassed, its predecessors go straight to its tau successors), then the quotient
  by observational equivalence (strong bisimulation on the saturated relation s =a=> t, i.e.
  tau* a tau*, and s =tau=> t, i.e. tau*). The quotient keeps the original (unsaturated) transitions
  between classes and drops tau self-loops.
* `determinise(lts)`: LTSA's `deterministic ||S`: tau saturation, tau removal, subset construction
  (a move with ERROR among its targets goes to ERROR), then minimisation.

Numbering follows LTSA: each class takes the number of its smallest old state ("Minimisation numbers
each class by its smallest old index"); the subset construction numbers subsets breadth first.
ERROR (-1) is its own class: a move to ERROR is matched only by a move to ERROR. END states are
told apart from deadlocked ones (LTSA marks END with a private action while it minimises).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator, Sequence

from ..limits import active
from .lts import ERROR, LTS, ltsa_reachable_order

TAU_INDEX = 0
_CHECK_EVERY = (1 << 12) - 1  # the limits in force are looked at every 4,096 states
# Private action index used while refining: marks END states so they never merge with STOP.
END_MARK = -2

Adjacency = list[set[tuple[int, int]]]


# ---- helpers on adjacency sets -------------------------------------------------------------------
def _adjacency(lts: LTS) -> Adjacency:
    """For each state, the set of its (action index, target) moves."""
    adj: Adjacency = [set() for _ in range(lts.n_states)]
    for s, a, d in lts.transitions:
        adj[s].add((a, d))
    return adj


def _build(lts: LTS, names: Sequence[str], adj: Adjacency, end_states, state_spans=None) -> LTS:
    """An LTS with `lts`'s name, actions and metadata over the given states and moves."""
    transitions = tuple(sorted((s, a, d) for s, moves in enumerate(adj) for a, d in moves))
    return LTS(lts.name, tuple(names), lts.actions, transitions, frozenset(end_states),
               state_spans=state_spans, span=lts.span, is_property=lts.is_property)


def _renumber(adj: Adjacency, order: Sequence[int]) -> Adjacency:
    """The moves of the states in `order`, renumbered by their position in it (ERROR kept)."""
    new_index = {old: i for i, old in enumerate(order)}
    return [{(a, new_index[d] if d >= 0 else ERROR) for a, d in adj[old]} for old in order]


def _tau_closures(adj: Adjacency) -> list[frozenset[int]]:
    """For each state, the states (ERROR included) reachable by zero or more tau moves."""
    n = len(adj)
    closure: list[frozenset[int] | None] = [None] * n
    for root in range(n):
        if closure[root] is not None:
            continue
        seen = {root}
        stack = [root]
        while stack:
            s = stack.pop()
            if s == ERROR:
                continue
            done = closure[s]
            if done is not None and s != root:
                seen |= done  # an already closed state contributes its whole closure
                continue
            for a, d in adj[s]:
                if a == TAU_INDEX and d not in seen:
                    seen.add(d)
                    stack.append(d)
        closure[root] = frozenset(seen)
    return closure  # type: ignore[return-value]


def saturate(adj: Adjacency) -> Adjacency:
    """The observational relation: s =a=> t iff s tau* a tau* t (a visible), s =tau=> t iff s tau* t."""
    closure = _tau_closures(adj)
    sat: Adjacency = []
    limits = active()
    for s in range(len(adj)):
        if not s & _CHECK_EVERY:  # saturation can grow quadratically: the memory and the clock
            limits.check("minimisation", None, f"{s:,} of {len(adj):,} states saturated")
        moves: set[tuple[int, int]] = {(TAU_INDEX, t) for t in closure[s]}
        for u in closure[s]:
            if u == ERROR:
                continue
            for a, d in adj[u]:
                if a == TAU_INDEX:
                    continue
                if d == ERROR:
                    moves.add((a, ERROR))
                else:
                    moves.update((a, t) for t in closure[d])
        sat.append(moves)
    return sat


def _remove_nondet_tau(adj: Adjacency) -> tuple[Adjacency, list[int]]:
    """LTSA's `removeNonDetTau`: drop tau self-loops and bypass states (other than 0) whose only moves
    are tau, repeating while that makes states unreachable. Turns a->(tau->P|tau->Q) into
    a->P|a->Q and a->tau->P into a->P. Returns the new moves and, for each new state, its old number."""
    ids = list(range(len(adj)))
    if not any(a == TAU_INDEX for moves in adj for a, _ in moves):
        return adj, ids
    adj = [set(m) for m in adj]
    while True:
        for s, moves in enumerate(adj):
            moves.discard((TAU_INDEX, s))
        tau_only = {s for s in range(1, len(adj))
                    if adj[s] and all(a == TAU_INDEX for a, _ in adj[s])}
        if not tau_only:
            return adj, ids
        for s in range(len(adj)):
            if s in tau_only:
                continue
            new: set[tuple[int, int]] = set()
            for a, d in adj[s]:
                if d > 0 and d in tau_only:
                    new.update((a, t) for _, t in adj[d])
                else:
                    new.add((a, d))
            adj[s] = new
        before = len(adj)
        order = ltsa_reachable_order([[d for _a, d in sorted(moves)] for moves in adj])
        adj = _renumber(adj, order)
        ids = [ids[o] for o in order]
        if len(adj) == before:
            return adj, ids


def refinement_rounds(adj: Adjacency, end_states=frozenset()) -> Iterator[list[int]]:
    """The partitions of signature refinement, round by round: the one-block start, then each split.

    Each round a state's signature is its set of (action, class of target) pairs (ERROR's class is
    ERROR; an END state also carries END_MARK); the partition only splits, so the rounds stop when
    the number of classes holds. The last partition yielded is the coarsest strong bisimulation.
    """
    n = len(adj)
    cls = [0] * n
    count = 1
    yield cls
    limits = active()
    while True:
        sig_ids: dict[tuple, int] = {}
        new = [0] * n
        for s in range(n):
            if not s & _CHECK_EVERY:
                limits.check_time("minimisation", None, f"refining {count:,} classes of {n:,} states")
            sig = frozenset((a, cls[d] if d >= 0 else ERROR) for a, d in adj[s])
            if s in end_states:
                sig = sig | {(END_MARK, 0)}
            new[s] = sig_ids.setdefault((cls[s], sig), len(sig_ids))
        if len(sig_ids) == count:
            return
        cls, count = new, len(sig_ids)
        yield cls


def bisimulation_classes(adj: Adjacency, end_states=frozenset()) -> list[int]:
    """The coarsest strong bisimulation of the moves `adj`: class ids numbered by smallest member."""
    (last,) = deque(refinement_rounds(adj, end_states), maxlen=1)
    return _number_by_smallest(last)


def _number_by_smallest(cls: Sequence[int]) -> list[int]:
    """Renumber class ids so that classes are numbered in order of their smallest member."""
    remap: dict[int, int] = {}
    return [remap.setdefault(c, len(remap)) for c in cls]


def _quotient(lts: LTS, adj: Adjacency, cls: Sequence[int], end_states, names: Sequence[str],
              drop_tau_loops: bool, spans=None) -> LTS:
    """The LTS whose states are the classes, with the moves of their members renumbered."""
    n_cls = max(cls) + 1
    rep = [-1] * n_cls
    for s in range(len(cls) - 1, -1, -1):
        rep[cls[s]] = s  # ends as the smallest member
    q_adj: Adjacency = [set() for _ in range(n_cls)]
    for s, moves in enumerate(adj):
        c = cls[s]
        for a, d in moves:
            t = cls[d] if d >= 0 else ERROR
            if drop_tau_loops and a == TAU_INDEX and t == c:
                continue
            q_adj[c].add((a, t))
    q_names = [names[r] for r in rep]
    q_spans = tuple(spans[r] for r in rep) if spans is not None else None
    return _build(lts, q_names, q_adj, {cls[e] for e in end_states}, q_spans)


# ---- the public operations -----------------------------------------------------------------------
def strong(lts: LTS) -> LTS:
    """The quotient of `lts` by strong bisimulation, tau treated as an ordinary action."""
    return strong_classes(lts)[0]


def strong_classes(lts: LTS) -> tuple[LTS, list[int]]:
    """`strong(lts)` and the state of it that each state of `lts` became."""
    adj = _adjacency(lts)
    cls = bisimulation_classes(adj, lts.end_states)
    return _quotient(lts, adj, cls, lts.end_states, lts.state_names, False, lts.state_spans), cls


def weak(lts: LTS, reduce_tau: bool = True) -> LTS:
    """LTSA's `minimal`: tau reduction, then the quotient by observational (weak) bisimulation.

    `reduce_tau=False` skips the tau reduction, as LTSA does for a sequential process (only a
    `minimal ||` composite has its tau moves reduced first).
    """
    return weak_classes(lts, reduce_tau)[0]


def weak_classes(lts: LTS, reduce_tau: bool = True) -> tuple[LTS, list[int]]:
    """`weak(lts)` and the state of it that each state of `lts` became (-1: bypassed by the tau
    reduction, or unreachable after it)."""
    adj = _adjacency(lts)
    adj, ids = _remove_nondet_tau(adj) if reduce_tau else (adj, list(range(len(adj))))
    names, ends, spans = _carry_over(lts, ids)
    sat = saturate(adj)
    cls = bisimulation_classes(sat, ends)
    of_old = [-1] * lts.n_states
    for new, old in enumerate(ids):
        of_old[old] = cls[new]
    return _quotient(lts, adj, cls, ends, names, True, spans), of_old


def _carry_over(lts: LTS, order: Sequence[int]):
    """Names, END states and spans of `lts` for the states kept, in their new order."""
    names = [lts.state_names[o] for o in order]
    new_index = {old: i for i, old in enumerate(order)}
    ends = {new_index[e] for e in lts.end_states if e in new_index}
    spans = tuple(lts.state_spans[o] for o in order) if lts.state_spans is not None else None
    return names, ends, spans


def _is_deterministic(adj: Adjacency) -> bool:
    """No tau move and no state with two moves on one action."""
    for moves in adj:
        actions = [a for a, _ in moves]
        if TAU_INDEX in actions or len(actions) != len(set(actions)):
            return False
    return True


def determinise(lts: LTS) -> LTS:
    """LTSA's `deterministic`: tau saturation, subset construction, then minimisation.

    An LTS that is already deterministic and tau-free is returned as it is (LTSA does the same).
    A DFA state is END when its subset is exactly one END state, as in LTSA's Determinizer; a
    silent move into ERROR is lost with the tau moves, as in LTSA's trace minimisation.
    """
    adj = _adjacency(lts)
    if _is_deterministic(adj):
        return lts
    if any(a == TAU_INDEX for moves in adj for a, _ in moves):
        sat = saturate(adj)
        adj = [{(a, d) for a, d in moves if a != TAU_INDEX} for moves in sat]
    subsets: list[frozenset[int]] = [frozenset({0})]
    index = {subsets[0]: 0}
    d_adj: Adjacency = []
    i = 0
    limits = active()
    while i < len(subsets):  # breadth first: subsets numbered in order of discovery
        if not i & _CHECK_EVERY:  # the subsets can grow exponentially: the memory and the clock
            limits.check(f"determinising {lts.name}", lts.span, f"{len(subsets):,} subsets made")
        by_action: dict[int, set[int]] = {}
        for s in subsets[i]:
            for a, d in adj[s]:
                by_action.setdefault(a, set()).add(d)
        moves: set[tuple[int, int]] = set()
        for a in sorted(by_action):
            targets = by_action[a]
            if ERROR in targets:
                moves.add((a, ERROR))
                continue
            key = frozenset(targets)
            if key not in index:
                index[key] = len(subsets)
                subsets.append(key)
            moves.add((a, index[key]))
        d_adj.append(moves)
        i += 1
    names = ["{" + ",".join(lts.state_names[s] for s in sorted(sub)) + "}" if len(sub) > 1
             else lts.state_names[next(iter(sub))] for sub in subsets]
    ends = {index[frozenset({e})] for e in lts.end_states if frozenset({e}) in index}
    dfa = _build(lts, names, d_adj, ends)
    cls = bisimulation_classes(d_adj, ends)
    return _quotient(dfa, d_adj, cls, ends, names, True)
