"""Strong, weak (observational) and trace equivalence of two LTSs, with a distinguishing trace.

Actions are matched by name; the alphabets themselves (actions on no transition) do not matter.
ERROR is one shared state on both sides, and reaching END is observable (an END state is not
equivalent to a deadlocked one). Trace equivalence compares the visible traces (tau hidden): a
breadth-first search over pairs of subsets, so the trace it reports is a shortest one.
Bisimulation is decided by partition refinement on the disjoint union of the two LTSs; when the
processes are not bisimilar but have the same traces, no trace tells them apart: the explanation is
a Hennessy-Milner formula built from the refinement rounds, which one start state satisfies and the
other does not (`<on>(<red>true & <blue>true)`: A can do on into a state where red and blue are both
possible; no on move of B can).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

from ..diagnostics import UsageError
from ..model.lts import ERROR, LTS, TAU
from ..model.minimise import bisimulation_classes, refinement_rounds, saturate

RELATIONS = ("strong", "weak", "trace")


@dataclass(frozen=True)
class EquivalenceResult:
    """The verdict, and when the processes differ, a trace that shows it and a sentence saying how."""

    equivalent: bool
    relation: str
    distinguishing_trace: tuple[str, ...] | None
    explanation: str
    # For processes with the same traces that are not bisimilar: a Hennessy-Milner formula that the
    # side the explanation names first satisfies and the other does not; None otherwise.
    formula: tuple | None = None

    def to_json(self) -> dict:
        """The result as `fsmlang equiv --format json` prints it."""
        return {
            "equivalent": self.equivalent,
            "relation": self.relation,
            "distinguishing_trace": list(self.distinguishing_trace)
            if self.distinguishing_trace is not None else None,
            "explanation": self.explanation,
            "distinguishing_formula": show_formula(self.formula) if self.formula else None,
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


def _bisimulation(a: LTS, b: LTS, relation: str, names: Sequence[str]) -> EquivalenceResult:
    """Strong or weak bisimilarity of the start states by joint partition refinement.

    When the traces agree but the processes are not bisimilar, no trace tells them apart: the
    explanation is a Hennessy-Milner formula that one start state satisfies and the other does not
    (with weak moves, tau steps allowed around each action, for weak bisimulation).
    """
    actions, adj, ends = _union_moves(a, b)
    if relation == "weak":
        adj = saturate(adj)
    off = a.n_states
    cls = bisimulation_classes(adj, ends)
    if cls[0] == cls[off]:
        return EquivalenceResult(True, relation, None,
                                 f"{names[0]} and {names[1]} are {relation}ly bisimilar")
    rounds = list(refinement_rounds(adj, ends))
    formula = _formula(adj, ends, rounds, actions, 0, off)
    who, other = names[0], names[1]
    if formula[0] == "not":  # say it positively, of the side that has the move
        formula, who, other = formula[1], names[1], names[0]
    moves = " (weak moves: tau steps allowed around each action)" if relation == "weak" else ""
    return EquivalenceResult(
        False, relation, None,
        f"{names[0]} and {names[1]} have the same traces but are not {relation}ly bisimilar: "
        f"{_words(formula, who, other)}; {who} satisfies {show_formula(formula)}{moves} and "
        f"{other} does not", formula)


# A Hennessy-Milner formula: ("true",), ("end",) can terminate, ("error",) is ERROR,
# ("not", f), ("can", action, (f, ...)) = some action-move leads to a state where all f hold.
TRUE = ("true",)


def _formula(adj, ends, rounds, actions, s: int, t: int) -> tuple:
    """A formula state `s` satisfies and state `t` does not (they are not bisimilar), following the
    refinement rounds: at the first round k where they differ, one side has a move (a, s') that no
    a-move of the other matches in round k-1, so <a>(the formulas telling s' from each answer).

    The pairs are walked on an explicit stack, each once (a pair's round is below its parent's, so
    the walk ends): the formula is as deep as the rounds are many, one per state of a chain."""
    done: dict[tuple[int, int], tuple] = {}
    texts: dict[tuple[int, int], str] = {}  # show_formula of done[pair], for the canonical order
    steps: dict[tuple[int, int], tuple] = {}
    stack = [(s, t)]
    while stack:
        pair = stack[-1]
        if pair in done:
            stack.pop()
            continue
        step = steps.get(pair)
        if step is None:
            step = steps[pair] = _difference(adj, ends, rounds, *pair)
        if step[0] == "leaf":
            done[pair], texts[pair] = step[1], show_formula(step[1])
            stack.pop()
            continue
        _, act, d, answers, flip = step
        missing = [(d, e) for e in answers if (d, e) not in done]
        if missing:
            stack.extend(missing)
            continue
        by_text = {texts[(d, e)]: done[(d, e)] for e in answers}  # one canonical order to read
        parts = tuple(by_text[k] for k in sorted(by_text)) or (TRUE,)
        f = ("can", actions[act], parts)
        done[pair] = ("not", f) if flip else f
        texts[pair] = show_formula(done[pair], {id(p): k for k, p in by_text.items()})
        stack.pop()
    return done[(s, t)]


def _difference(adj, ends, rounds, s: int, t: int) -> tuple:
    """How `s` differs from `t`: ("leaf", formula) at ERROR or END, else ("move", action, s',
    the answers t has, whether it is t's move)."""
    if s == ERROR or t == ERROR:
        return "leaf", (("error",) if s == ERROR else ("not", ("error",)))
    if (s in ends) != (t in ends):
        return "leaf", (("end",) if s in ends else ("not", ("end",)))
    k = next(i for i, r in enumerate(rounds) if r[s] != r[t])
    prev = rounds[k - 1]

    def cls(x: int) -> int:
        return prev[x] if x >= 0 else ERROR

    for x, y, flip in ((s, t, False), (t, s, True)):
        for act, d in sorted(adj[x]):
            answers = sorted({e for a2, e in adj[y] if a2 == act})
            if all(cls(e) != cls(d) for e in answers):
                return "move", act, d, answers, flip
    raise RuntimeError("refinement rounds disagree with the signatures")


_SHOWN = {"true": "true", "end": "END", "error": "ERROR"}


def show_formula(f: tuple, known: dict[int, str] | None = None) -> str:
    """The formula in the usual notation: `<on>(<red>true & <blue>true)`, `!<a>true`, `END`.

    Post order on an explicit stack (a formula may be thousands of modalities deep); `known`: the
    text of subformulas already shown, by id."""
    texts = dict(known or {})
    stack = [(f, False)]
    while stack:
        g, expanded = stack.pop()
        if id(g) in texts:
            continue
        if g[0] in _SHOWN:
            texts[id(g)] = _SHOWN[g[0]]
            continue
        subs = (g[1],) if g[0] == "not" else g[2]
        if not expanded:
            stack.append((g, True))
            stack.extend((p, False) for p in subs)
            continue
        if g[0] == "not":
            texts[id(g)] = "!" + texts[id(g[1])]
            continue
        _, act, parts = g
        inner = " & ".join(texts[id(p)] for p in parts)
        bare = len(parts) == 1 and parts[0][0] in ("true", "can", "end", "error", "not")
        texts[id(g)] = f"<{act}>" + (inner if bare else f"({inner})")
    return texts[id(f)]


def _fact(f: tuple) -> str:
    """A conjunct in words: `red is possible`, `blue is impossible`, `it can terminate`."""
    if f == ("can", f[1] if len(f) > 1 else None, (TRUE,)):
        return f"{f[1]} is possible"
    if f[0] == "not" and f[1][0] == "can" and f[1][2] == (TRUE,):
        return f"{f[1][1]} is impossible"
    return {"end": "it can terminate", "error": "it is ERROR"}.get(f[0]) or \
        (f"it satisfies {show_formula(f)}")


def _words(f: tuple, who: str, other: str) -> str:
    """The top of the formula in words: the move one side has and the other cannot match."""
    if f[0] != "can":
        return f"{who} {'can terminate' if f[0] == 'end' else 'is ' + show_formula(f)}, {other} not"
    _, act, parts = f
    if parts == (TRUE,):
        return f"{who} can do {act}, {other} cannot"
    facts = " and ".join(_fact(p) for p in parts)
    return (f"{who} can do {act} into a state where {facts}; no {act} move of {other} reaches "
            "such a state")


def holds(adj, ends, actions: Sequence[str], state: int, f: tuple) -> bool:
    """Whether `state` of the move table `adj` ((action index, target) pairs; `actions` names the
    indices) satisfies the formula `f`: the check a test runs on both sides of an explanation.
    Post order over (state, subformula) on an explicit stack, each pair once."""
    value: dict[tuple[int, int], bool] = {}
    stack = [(state, f)]
    while stack:
        st, g = stack[-1]
        key = (st, id(g))
        if key in value:
            stack.pop()
            continue
        kind = g[0]
        if kind in ("true", "end", "error"):
            value[key] = kind == "true" or (st in ends if kind == "end" else st == ERROR)
        elif kind == "not":
            if (st, id(g[1])) not in value:
                stack.append((st, g[1]))
                continue
            value[key] = not value[(st, id(g[1]))]
        elif st == ERROR:
            value[key] = False
        else:
            _, act, parts = g
            moves = [d for a, d in adj[st] if actions[a] == act]
            missing = [(d, p) for d in moves for p in parts if (d, id(p)) not in value]
            if missing:
                stack.extend(missing)
                continue
            value[key] = any(all(value[(d, id(p))] for p in parts) for d in moves)
        stack.pop()
    return value[(state, id(f))]
