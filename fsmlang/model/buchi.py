"""LTL formula to Büchi automaton: negation normal form, the GPVW tableau, degeneralisation, pruning.

The construction is Gerth, Peled, Vardi & Wolper, "Simple on-the-fly automatic verification of
linear temporal logic" (1995), the one LTSA uses. The automaton is state-labelled: entering a
state reads one valuation of the atoms, which must satisfy the state's literals. Its states are
numbered 0 = the initial pseudo-state (reads nothing), then the degeneralised tableau nodes.
States from which no accepting cycle can be reached are removed (LTSA's SCC reduction).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import networkx as nx

from .formulas import (
    Always,
    And,
    Atom,
    Eventually,
    FalseF,
    Formula,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    TrueF,
    Until,
    WeakUntil,
)


@dataclass(frozen=True)
class Release:
    """left R right: right holds up to and including the first moment left holds (or forever)."""

    left: Formula
    right: Formula


def nnf(f, negate: bool = False):
    """`f` (or not f) in negation normal form over TrueF, FalseF, Atom, Not(Atom), And, Or, Next,
    Until and Release."""
    if isinstance(f, TrueF):
        return FalseF() if negate else f
    if isinstance(f, FalseF):
        return TrueF() if negate else f
    if isinstance(f, Atom):
        return Not(f) if negate else f
    if isinstance(f, Not):
        return nnf(f.operand, not negate)
    if isinstance(f, And):
        parts = (nnf(f.left, negate), nnf(f.right, negate))
        return Or(*parts) if negate else And(*parts)
    if isinstance(f, Or):
        parts = (nnf(f.left, negate), nnf(f.right, negate))
        return And(*parts) if negate else Or(*parts)
    if isinstance(f, Implies):
        return nnf(Or(Not(f.left), f.right), negate)
    if isinstance(f, Iff):
        return nnf(And(Implies(f.left, f.right), Implies(f.right, f.left)), negate)
    if isinstance(f, Next):
        return Next(nnf(f.operand, negate))  # X is self-dual on infinite words
    if isinstance(f, Eventually):
        return nnf(Until(TrueF(), f.operand), negate)
    if isinstance(f, Always):
        return nnf(Release(FalseF(), f.operand), negate)
    if isinstance(f, Until):
        if negate:
            return Release(nnf(f.left, True), nnf(f.right, True))
        return Until(nnf(f.left), nnf(f.right))
    if isinstance(f, Release):
        if negate:
            return Until(nnf(f.left, True), nnf(f.right, True))
        return Release(nnf(f.left), nnf(f.right))
    if isinstance(f, WeakUntil):  # a W b == b R (a or b)
        return nnf(Release(f.right, Or(f.left, f.right)), negate)
    raise TypeError(f"not an LTL formula: {f!r}")


def _is_literal(f) -> bool:
    return isinstance(f, (TrueF, FalseF, Atom)) or (isinstance(f, Not) and isinstance(f.operand, Atom))


def _negated(f):
    if isinstance(f, TrueF):
        return FalseF()
    if isinstance(f, FalseF):
        return TrueF()
    if isinstance(f, Atom):
        return Not(f)
    return f.operand  # Not(Atom)


@dataclass
class _Node:
    incoming: set[int]
    new: set
    old: set
    next: set
    ident: int = -1


def _tableau(formula) -> list[_Node]:
    """The GPVW nodes of an NNF formula; incoming id 0 is the initial pseudo-state."""
    nodes: list[_Node] = []
    counter = [0]

    def fresh() -> int:
        counter[0] += 1
        return counter[0]

    work = [_Node({0}, {formula}, set(), set())]
    while work:
        node = work.pop()
        if not node.new:
            twin = next((n for n in nodes if n.old == node.old and n.next == node.next), None)
            if twin is not None:
                twin.incoming |= node.incoming
                continue
            node.ident = fresh()
            nodes.append(node)
            work.append(_Node({node.ident}, set(node.next), set(), set()))
            continue
        eta = node.new.pop()
        if _is_literal(eta):
            if isinstance(eta, FalseF) or _negated(eta) in node.old:
                continue  # contradiction: the node is dropped
            node.old.add(eta)
            work.append(node)
        elif isinstance(eta, And):
            node.new |= {eta.left, eta.right} - node.old
            node.old.add(eta)
            work.append(node)
        elif isinstance(eta, Next):
            node.old.add(eta)
            node.next.add(eta.operand)
            work.append(node)
        else:  # Or, Until, Release: split in two
            if isinstance(eta, Or):
                new1, next1, new2 = {eta.left}, set(), {eta.right}
            elif isinstance(eta, Until):
                new1, next1, new2 = {eta.left}, {eta}, {eta.right}
            else:  # Release
                new1, next1, new2 = {eta.right}, {eta}, {eta.left, eta.right}
            old = node.old | {eta}
            work.append(_Node(set(node.incoming), node.new | (new1 - old), set(old),
                              node.next | next1))
            work.append(_Node(set(node.incoming), node.new | (new2 - old), set(old), set(node.next)))
    return nodes


def _subformulas(f) -> Iterable:
    yield f
    for attr in ("operand", "left", "right"):
        sub = getattr(f, attr, None)
        if sub is not None:
            yield from _subformulas(sub)


@dataclass(frozen=True)
class Buchi:
    """A state-labelled Büchi automaton over atom names.

    State 0 is the initial pseudo-state (no label, never accepting). `positive[q]` / `negative[q]`
    are the atoms that must be true / false in the valuation read on entering q; `successors[q]`
    the states q may move to; `accepting` the Büchi acceptance set; `doomed` the states from which
    every continuation is accepted (entering one is a safety violation).
    """

    atoms: tuple[str, ...]
    positive: tuple[frozenset[str], ...]
    negative: tuple[frozenset[str], ...]
    successors: tuple[tuple[int, ...], ...]
    accepting: frozenset[int]
    doomed: frozenset[int]

    @property
    def n_states(self) -> int:
        return len(self.successors)

    @property
    def is_safety(self) -> bool:
        """Every accepting state is doomed: a violation is a finite bad prefix (LTSA's safety case)."""
        return self.accepting <= self.doomed


def buchi_automaton(formula) -> Buchi:
    """A Büchi automaton accepting exactly the infinite words that satisfy `formula`."""
    f = nnf(formula)
    nodes = _tableau(f)
    untils = sorted({u for u in _subformulas(f) if isinstance(u, Until)}, key=repr)
    by_id = {n.ident: n for n in nodes}
    succ_of: dict[int, list[int]] = {0: []}
    for n in nodes:
        succ_of.setdefault(n.ident, [])
    for n in nodes:
        for p in n.incoming:
            succ_of[p].append(n.ident)
    in_f = {n.ident: [u not in n.old or u.right in n.old for u in untils] for n in nodes}
    label_true = {n.ident: not any(isinstance(x, (Atom, Not)) for x in n.old if _is_literal(x))
                  for n in nodes}
    universal = {q for q in by_id if label_true[q] and q in succ_of[q] and all(in_f[q])}
    # a node with a universal successor accepts every continuation: entering it is a bad prefix
    doomed_nodes = universal | {q for q in by_id if universal & set(succ_of[q])}

    # degeneralise: (node, level); leaving a node of F_level moves to the next level
    k = len(untils)
    start = (0, 0)
    index = {start: 0}
    order = [start]
    edges: list[list[int]] = []
    i = 0
    while i < len(order):
        q, lvl = order[i]
        if q == 0 or k == 0:
            nxt_lvl = 0
        else:
            nxt_lvl = (lvl + 1) % k if in_f[q][lvl] else lvl
        out = []
        for r in sorted(succ_of[q]):
            key = (r, nxt_lvl)
            if key not in index:
                index[key] = len(order)
                order.append(key)
            out.append(index[key])
        edges.append(out)
        i += 1
    accepting = {j for j, (q, lvl) in enumerate(order)
                 if q != 0 and (k == 0 or (lvl == 0 and in_f[q][0]))}

    # prune states that cannot reach an accepting cycle (the initial state always stays)
    g = nx.DiGraph()
    g.add_nodes_from(range(len(order)))
    g.add_edges_from((j, t) for j, out in enumerate(edges) for t in out)
    good: set[int] = set()
    for comp in nx.strongly_connected_components(g):
        if (len(comp) > 1 or any(g.has_edge(v, v) for v in comp)) and comp & accepting:
            good |= comp
    useful = set(good)
    for v in good:
        useful |= nx.ancestors(g, v)
    keep = [j for j in range(len(order)) if j == 0 or j in useful]
    renum = {old: new for new, old in enumerate(keep)}
    atoms = sorted({x.name if isinstance(x, Atom) else x.operand.name
                    for n in nodes for x in n.old if isinstance(x, (Atom, Not)) and _is_literal(x)})

    def lits(q: int, positive: bool) -> frozenset[str]:
        if q == 0:
            return frozenset()
        old = by_id[q].old
        if positive:
            return frozenset(x.name for x in old if isinstance(x, Atom))
        return frozenset(x.operand.name for x in old if isinstance(x, Not) and isinstance(x.operand, Atom))

    return _minimised(
        atoms=tuple(atoms),
        positive=[lits(order[j][0], True) for j in keep],
        negative=[lits(order[j][0], False) for j in keep],
        successors=[[renum[t] for t in edges[j] if t in renum] for j in keep],
        accepting={renum[j] for j in accepting if j in renum},
        doomed={renum[j] for j in keep if j != 0 and order[j][0] in doomed_nodes},
    )


def _minimised(atoms, positive, negative, successors, accepting, doomed) -> Buchi:
    """The quotient by bisimulation (same label, acceptance and successor classes), as LTSA
    minimises its property automaton; state 0 stays alone and first, classes by smallest member."""
    n = len(successors)
    first: dict = {}
    cls = [first.setdefault((j == 0, positive[j], negative[j], j in accepting, j in doomed), len(first))
           for j in range(n)]
    count = -1
    while True:
        ids: dict = {}
        new = [ids.setdefault((cls[j], frozenset(cls[t] for t in successors[j])), len(ids))
               for j in range(n)]
        if len(ids) == count:
            break
        cls, count = new, len(ids)
    remap: dict[int, int] = {}
    cls = [remap.setdefault(c, len(remap)) for c in cls]
    rep = {}
    for j in range(n):
        rep.setdefault(cls[j], j)
    order = sorted(rep, key=lambda c: rep[c])
    succ = tuple(tuple(sorted({cls[t] for t in successors[rep[c]]})) for c in order)
    # an accepting state on no cycle accepts no infinite run: it does not count (nor at a dead end)
    g = nx.DiGraph([(c, t) for c, out in enumerate(succ) for t in out])
    cyclic = {v for comp in nx.strongly_connected_components(g)
              for v in comp if len(comp) > 1 or g.has_edge(v, v)}
    return Buchi(
        atoms=atoms,
        positive=tuple(positive[rep[c]] for c in order),
        negative=tuple(negative[rep[c]] for c in order),
        successors=succ,
        accepting=frozenset(cls[j] for j in accepting) & cyclic,
        doomed=frozenset(cls[j] for j in doomed),
    )
