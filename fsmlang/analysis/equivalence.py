"""Strong, weak (observational) and trace equivalence of two LTSs, with a distinguishing trace.

Actions are matched by name; the alphabets themselves (actions on no transition) do not matter.
ERROR is one shared state on both sides, and reaching END is observable (an END state is not
equivalent to a deadlocked one). Trace equivalence compares the visible traces (tau hidden): a
breadth-first search over pairs of subsets, so the trace it reports is a shortest one.
Bisimulation is decided by partition refinement on the disjoint union of the two LTSs; when the
processes are not bisimilar but have the same traces, the explanation follows the refinement rounds
down to a move one side has and the other lacks.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

from ..diagnostics import UsageError
from ..model.lts import ERROR, LTS, TAU
from ..model.minimise import _END_MARK, _saturate, bisimulation_classes

RELATIONS = ("strong", "weak", "trace")


@dataclass(frozen=True)
class EquivalenceResult:
    """The verdict, and when the processes differ, a trace that shows it and a sentence saying how."""

    equivalent: bool
    relation: str
    distinguishing_trace: tuple[str, ...] | None
    explanation: str

    def to_json(self) -> dict:
        """The result as `fsmlang equiv --format json` prints it."""
        return {
            "equivalent": self.equivalent,
            "relation": self.relation,
            "distinguishing_trace": list(self.distinguishing_trace)
            if self.distinguishing_trace is not None else None,
            "explanation": self.explanation,
        }


def equivalent(a: LTS, b: LTS, relation: str = "strong") -> EquivalenceResult:
    """Whether `a` and `b` are equivalent under `relation` ("strong", "weak" or "trace")."""
    if relation not in RELATIONS:
        raise UsageError(f"unknown relation '{relation}': choose one of {', '.join(RELATIONS)}")
    names = (a.name or "A", b.name or "B")
    if names[0] == names[1]:
        names = (names[0] + " (first)", names[1] + " (second)")
    hide_tau = relation != "strong"
    diff = _trace_difference(a, b, hide_tau, names)
    if relation == "trace":
        if diff is None:
            return EquivalenceResult(True, relation, None,
                                     f"{names[0]} and {names[1]} have the same traces")
        return EquivalenceResult(False, relation, diff[0], diff[1])
    if diff is not None:
        return EquivalenceResult(False, relation, diff[0], diff[1])
    return _bisimulation(a, b, relation, names)


# ---- shared action table -------------------------------------------------------------------------
def _joint_actions(a: LTS, b: LTS) -> tuple[tuple[str, ...], list[int], list[int]]:
    """The union of both action tables (tau first) and each LTS's index map into it."""
    actions: list[str] = [TAU]
    index = {TAU: 0}
    for name in (*a.actions[1:], *b.actions[1:]):
        if name not in index:
            index[name] = len(actions)
            actions.append(name)
    return tuple(actions), [index[x] for x in a.actions], [index[x] for x in b.actions]


# ---- traces --------------------------------------------------------------------------------------
_ERR = "ERROR"  # the successor "subset" of a move with ERROR among its targets


class _TraceView:
    """One LTS seen through subsets of states: moves by action name, tau closed when hidden."""

    def __init__(self, lts: LTS, hide_tau: bool):
        self.lts = lts
        self.hide_tau = hide_tau
        self.table = lts.out_table()

    def close(self, states) -> frozenset[int] | str:
        """The tau closure of `states` when tau is hidden (or _ERR when it reaches ERROR)."""
        if not self.hide_tau:
            return frozenset(states)
        seen = set(states)
        stack = list(states)
        while stack:
            s = stack.pop()
            for act, d in self.table[s]:
                if act == 0:
                    if d == ERROR:
                        return _ERR
                    if d not in seen:
                        seen.add(d)
                        stack.append(d)
        return frozenset(seen)

    def moves(self, subset: frozenset[int]) -> dict[str, frozenset[int] | str]:
        """For each action possible from `subset`, the subset it leads to (names in action order)."""
        targets: dict[int, set[int]] = {}
        for s in sorted(subset):
            for act, d in self.table[s]:
                if act == 0 and self.hide_tau:
                    continue
                targets.setdefault(act, set()).add(d)
        out: dict[str, frozenset[int] | str] = {}
        for act in sorted(targets):
            ds = targets[act]
            out[self.lts.actions[act]] = _ERR if ERROR in ds else self.close(ds)
        return out

    def can_end(self, subset: frozenset[int]) -> bool:
        """Whether some state of `subset` is END."""
        return not subset.isdisjoint(self.lts.end_states)


def _trace_difference(a: LTS, b: LTS, hide_tau: bool, names: Sequence[str]):
    """A shortest trace after which one side can do something the other cannot, or None."""
    va, vb = _TraceView(a, hide_tau), _TraceView(b, hide_tau)
    start = (va.close([0]), vb.close([0]))
    if _ERR in start:
        if start[0] != start[1]:
            who = 0 if start[0] == _ERR else 1
            return (), f"initially: {names[who]} can reach ERROR silently, {names[1 - who]} cannot"
        return None
    parent: dict[tuple, tuple | None] = {start: None}
    queue = deque([start])
    while queue:
        pair = queue.popleft()
        x, y = pair
        trace = _path(parent, pair)
        where = f"after {', '.join(trace)}" if trace else "initially"
        if va.can_end(x) != vb.can_end(y):
            who = 0 if va.can_end(x) else 1
            return trace, f"{where}: {names[who]} can terminate (END), {names[1 - who]} cannot"
        mx, my = va.moves(x), vb.moves(y)
        for act in [*mx, *(k for k in my if k not in mx)]:
            if act not in my or act not in mx:
                who = 0 if act in mx else 1
                return (*trace, act), f"{where}: {names[who]} can do {act}, {names[1 - who]} cannot"
            nx, ny = mx[act], my[act]
            if (nx == _ERR) != (ny == _ERR):
                who = 0 if nx == _ERR else 1
                return ((*trace, act),
                        f"{where}: {names[who]} can do {act} into ERROR, {names[1 - who]} cannot")
            if nx == _ERR:
                continue
            nxt = (nx, ny)
            if nxt not in parent:
                parent[nxt] = (pair, act)
                queue.append(nxt)
    return None


def _path(parent: dict, node) -> tuple[str, ...]:
    """The action sequence from the search root to `node`."""
    out: list[str] = []
    while parent[node] is not None:
        node, act = parent[node]
        out.append(act)
    return tuple(reversed(out))


# ---- bisimulation --------------------------------------------------------------------------------
def _union_moves(a: LTS, b: LTS) -> tuple[tuple[str, ...], list[set[tuple[int, int]]], set[int]]:
    """The disjoint union of `a` and `b` over the joint actions: b's states follow a's."""
    actions, amap, bmap = _joint_actions(a, b)
    off = a.n_states
    adj: list[set[tuple[int, int]]] = [set() for _ in range(a.n_states + b.n_states)]
    for s, act, d in a.transitions:
        adj[s].add((amap[act], d))
    for s, act, d in b.transitions:
        adj[s + off].add((bmap[act], d + off if d >= 0 else ERROR))
    ends = set(a.end_states) | {e + off for e in b.end_states}
    return actions, adj, ends


def _refinement_rounds(adj, ends) -> list[list[int]]:
    """The partition after each round of signature refinement, from the one-block start to the last."""
    n = len(adj)
    rounds = [[0] * n]
    while True:
        cls = rounds[-1]
        ids: dict[tuple, int] = {}
        new = []
        for s in range(n):
            sig = frozenset((act, cls[d] if d >= 0 else ERROR) for act, d in adj[s])
            if s in ends:
                sig = sig | {(_END_MARK, 0)}
            new.append(ids.setdefault((cls[s], sig), len(ids)))
        if len(ids) == len(set(cls)):
            return rounds
        rounds.append(new)


def _bisimulation(a: LTS, b: LTS, relation: str, names: Sequence[str]) -> EquivalenceResult:
    """Strong or weak bisimilarity of the start states by joint partition refinement."""
    actions, adj, ends = _union_moves(a, b)
    if relation == "weak":
        adj = _saturate(adj)
    off = a.n_states
    cls = bisimulation_classes(adj, ends)
    if cls[0] == cls[off]:
        return EquivalenceResult(True, relation, None,
                                 f"{names[0]} and {names[1]} are {relation}ly bisimilar")
    rounds = _refinement_rounds(adj, ends)
    trace, sentence = _explain(adj, ends, rounds, actions, 0, off, off, names)
    visible = tuple(x for x in trace if x != TAU)
    return EquivalenceResult(
        False, relation, visible,
        f"{names[0]} and {names[1]} have the same traces but are not {relation}ly bisimilar; "
        f"answering each move by the first matching one: " + sentence)


def _explain(adj, ends, rounds, actions, s: int, t: int, off: int, names) -> tuple[list[str], str]:
    """Follow the refinement rounds from a differing pair (s, t) to a move one side lacks.

    At the first round k where s and t differ, one of them has a move (act, s') such that no
    act-move of the other reaches round k-1's class of s'; the walk takes that move and, on the
    other side, the first act-successor, and continues from round k-1.
    """
    trace: list[str] = []
    k = next(i for i, r in enumerate(rounds) if r[s] != r[t])
    while True:
        prev = rounds[k - 1]
        if (s in ends) != (t in ends):
            x = s if s in ends else t
            side = names[0] if x < off else names[1]
            other = names[1] if x < off else names[0]
            return trace, _where(trace) + f"{side} can terminate (END), {other} cannot"
        found = None
        for x, y in ((s, t), (t, s)):
            for act, d in sorted(adj[x]):
                c = prev[d] if d >= 0 else ERROR
                matches = [e for ac2, e in adj[y] if ac2 == act]
                if all((prev[e] if e >= 0 else ERROR) != c for e in matches):
                    found = (x, y, act, d, sorted(matches))
                    break
            if found:
                break
        if found is None:
            raise RuntimeError("refinement rounds disagree with the signatures")
        x, y, act, d, matches = found
        side = names[0] if x < off else names[1]
        other = names[1] if x < off else names[0]
        label = actions[act]
        if not matches:
            trace.append(label)
            return trace, _where(trace[:-1]) + f"{side} can do {label}, {other} cannot"
        trace.append(label)
        if d == ERROR or matches[0] == ERROR:
            return trace, _where(trace[:-1]) + (
                f"{side} can do {label} into "
                + ("ERROR" if d == ERROR else "a state that is not ERROR")
                + f", {other} cannot match it")
        s, t = (d, matches[0]) if x == s else (matches[0], d)
        # they differ in round k-1's partition, so the first round that splits them is >= 1
        k = next(i for i, r in enumerate(rounds) if r[s] != r[t])


def _where(trace: Sequence[str]) -> str:
    """'after a, b: ' or 'initially: ' (tau steps left out)."""
    shown = [x for x in trace if x != TAU]
    return f"after {', '.join(shown)}: " if shown else "initially: "
