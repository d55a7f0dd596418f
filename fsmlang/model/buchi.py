"""LTL formula to Büchi automaton: negation normal form, the GPVW tableau, degeneralisation, pruning.

The construction is Gerth, Peled, Vardi & Wolper, "Simple on-the-fly automatic verification of
linear temporal logic" (1995), the one LTSA uses. The automaton is state-labelled: entering a
state reads one valuation of the atoms, which must satisfy the state's literals. Its states are
numbered 0 = the initial pseudo-state (reads nothing), then the degeneralised tableau nodes.
States from which no accepting cycle can be reached are removed (LTSA's SCC reduction).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..diagnostics import Span, StateExplosionError, error
from . import graph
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


# Tableau work [set entries over all nodes made] past which a formula is refused as too large: the
# translation is exponential in the worst case, and a refusal is an answer where a hang is not.
MAX_TABLEAU_WORK = 5_000_000
# Signature refinement work [state visits] past which the automaton is used unminimised: the quotient
# only makes it smaller (a long chain of X would need as many rounds as states).
MAX_REFINEMENT_WORK = 1_000_000

# NNF node kinds; a node is (kind, a, b): an atom's name in a, operand ids in a (and b).
TRUE, FALSE, ATOM, NOT_ATOM, AND, OR, NEXT, UNTIL, RELEASE = range(9)
_LITERALS = (TRUE, FALSE, ATOM, NOT_ATOM)


class _Nodes:
    """Hash-consed NNF formulas: equal subformulas share one integer id, so the tableau's sets of
    formulas are sets of ints and nothing compares or hashes a deep formula recursively."""

    def __init__(self) -> None:
        self.node: list[tuple] = []
        self._ids: dict[tuple, int] = {}

    def make(self, kind: int, a=None, b=None) -> int:
        """The id of the node (kind, a, b), made on first use (some trivial forms simplified)."""
        if kind in (AND, OR, UNTIL, RELEASE) and a == b:
            return a  # x && x, x || x, x U x and x R x are all x
        if kind in (UNTIL, RELEASE) and a == self._ids.get((TRUE if kind == UNTIL else FALSE, None, None)) \
                and self.node[b][:2] == (kind, a):
            return b  # <><> x == <> x and [][] x == [] x: nesting these adds nothing
        key = (kind, a, b)
        got = self._ids.get(key)
        if got is None:
            got = self._ids[key] = len(self.node)
            self.node.append(key)
        return got

    def negated(self, literal: int) -> int:
        """The complement of a literal node."""
        kind, a, _ = self.node[literal]
        return self.make({TRUE: FALSE, FALSE: TRUE, ATOM: NOT_ATOM, NOT_ATOM: ATOM}[kind], a)


def _rule(nodes: _Nodes, f, negate: bool):
    """How the NNF of `f` (or not f) is made: the (subformula, negate) pairs it needs and a function
    of their node ids that builds it."""
    # the formula classes are unrelated (no subclassing), so the order of the tests does not matter
    if isinstance(f, (Next, Eventually, Always, Until, Release, WeakUntil)):
        return _temporal_rule(nodes.make, f, negate)
    return _propositional_rule(nodes.make, f, negate)


def _propositional_rule(mk, f, negate: bool):
    """`_rule` for a constant, an atom or a boolean connective (negation pushed into the operands)."""
    if isinstance(f, TrueF):
        return (), lambda _: mk(FALSE if negate else TRUE)
    if isinstance(f, FalseF):
        return (), lambda _: mk(TRUE if negate else FALSE)
    if isinstance(f, Atom):
        return (), lambda _: mk(NOT_ATOM if negate else ATOM, f.name)
    if isinstance(f, Not):
        return ((f.operand, not negate),), lambda ids: ids[0]
    if isinstance(f, (And, Or)):
        conj = isinstance(f, And) != negate
        return ((f.left, negate), (f.right, negate)), lambda ids: mk(AND if conj else OR, *ids)
    if isinstance(f, Implies):  # l -> r == !l || r
        return ((f.left, not negate), (f.right, negate)), lambda ids: mk(AND if negate else OR, *ids)
    if isinstance(f, Iff):  # (l -> r) && (r -> l)
        def iff(ids):
            lt, lf, rt, rf = ids  # l negated, l, r negated, r
            if negate:
                return mk(OR, mk(AND, lf, rt), mk(AND, rf, lt))
            return mk(AND, mk(OR, lt, rf), mk(OR, rt, lf))
        return ((f.left, True), (f.left, False), (f.right, True), (f.right, False)), iff
    raise TypeError(f"not an LTL formula: {f!r}")


def _temporal_rule(mk, f, negate: bool):
    """`_rule` for a temporal operator, over U, R and X alone (negation swaps U and R)."""
    if isinstance(f, Release):
        return ((f.left, negate), (f.right, negate)), lambda ids: mk(UNTIL if negate else RELEASE, *ids)
    if isinstance(f, Until):
        return ((f.left, negate), (f.right, negate)), lambda ids: mk(RELEASE if negate else UNTIL, *ids)
    if isinstance(f, Next):  # X is self-dual on infinite words
        return ((f.operand, negate),), lambda ids: mk(NEXT, ids[0])
    if isinstance(f, Eventually):  # <> x == true U x
        return ((f.operand, negate),), lambda ids: (mk(RELEASE, mk(FALSE), ids[0]) if negate
                                                    else mk(UNTIL, mk(TRUE), ids[0]))
    if isinstance(f, Always):  # [] x == false R x
        return ((f.operand, negate),), lambda ids: (mk(UNTIL, mk(TRUE), ids[0]) if negate
                                                    else mk(RELEASE, mk(FALSE), ids[0]))
    # WeakUntil, the one left (_rule sends only these six here): a W b == b R (a or b)
    def weak(ids):
        left, right = ids
        return mk(UNTIL if negate else RELEASE, right, mk(AND if negate else OR, left, right))
    return ((f.left, negate), (f.right, negate)), weak


def _nnf_id(nodes: _Nodes, formula, negate: bool = False) -> int:
    """The node id of `formula` (or not formula) in negation normal form, built without recursion
    (post order on an explicit stack; a subformula object met twice is translated once)."""
    done: dict[tuple[int, bool], int] = {}
    keep: list = []  # the objects whose id() keys `done` stay alive while it is used
    stack: list[tuple[object, bool, bool]] = [(formula, negate, False)]
    while stack:
        f, neg, expanded = stack.pop()
        key = (id(f), neg)
        if key in done:
            continue
        needs, build = _rule(nodes, f, neg)
        if expanded or not needs:
            done[key] = build([done[(id(x), n)] for x, n in needs])
            keep.append(f)
            continue
        stack.append((f, neg, True))
        stack.extend((x, n, False) for x, n in needs if (id(x), n) not in done)
    return done[(id(formula), negate)]


def _formula_of(nodes: _Nodes, root: int):
    """The formula object of a node (bottom up, without recursion)."""
    built: dict[int, object] = {}
    stack = [root]
    while stack:
        i = stack[-1]
        kind, a, b = nodes.node[i]
        kids = [x for x in ((a, b) if kind in (AND, OR, UNTIL, RELEASE) else (a,) if kind == NEXT
                            else ()) if x not in built]
        if kids:
            stack.extend(kids)
            continue
        stack.pop()
        make = {AND: And, OR: Or, UNTIL: Until, RELEASE: Release}
        if kind == TRUE:
            built[i] = TrueF()
        elif kind == FALSE:
            built[i] = FalseF()
        elif kind == ATOM:
            built[i] = Atom(a)
        elif kind == NOT_ATOM:
            built[i] = Not(Atom(a))
        elif kind == NEXT:
            built[i] = Next(built[a])
        else:
            built[i] = make[kind](built[a], built[b])
    return built[root]


def nnf(f, negate: bool = False):
    """`f` (or not f) in negation normal form over TrueF, FalseF, Atom, Not(Atom), And, Or, Next,
    Until and Release."""
    nodes = _Nodes()
    return _formula_of(nodes, _nnf_id(nodes, f, negate))


@dataclass
class _Node:
    incoming: set[int]
    new: set[int]
    old: set[int]
    next: set[int]
    ident: int = -1


def _tableau(nodes: _Nodes, formula: int) -> list[_Node]:
    """The GPVW nodes of an NNF formula (a node id); incoming id 0 is the initial pseudo-state.

    Raises StateExplosionError (placed nowhere: the caller knows the assertion) past
    MAX_TABLEAU_WORK set entries made."""
    out: list[_Node] = []
    by_content: dict[tuple[frozenset[int], frozenset[int]], _Node] = {}
    work = [_Node({0}, {formula}, set(), set())]
    budget = MAX_TABLEAU_WORK
    while work:
        node = work.pop()
        if not node.new:
            key = (frozenset(node.old), frozenset(node.next))
            twin = by_content.get(key)
            if twin is not None:
                twin.incoming |= node.incoming
                continue
            node.ident = len(out) + 1
            out.append(node)
            by_content[key] = node
            work.append(_Node({node.ident}, set(node.next), set(), set()))
            continue
        eta = node.new.pop()
        kind, left, right = nodes.node[eta]
        if kind in _LITERALS:
            if kind == FALSE or nodes.negated(eta) in node.old:
                continue  # contradiction: the node is dropped
            node.old.add(eta)
            work.append(node)
        elif kind == AND:
            node.new |= {left, right} - node.old
            node.old.add(eta)
            work.append(node)
        elif kind == NEXT:
            node.old.add(eta)
            node.next.add(left)
            work.append(node)
        else:  # Or, Until, Release: split in two
            if kind == OR:
                new1, next1, new2 = {left}, set(), {right}
            elif kind == UNTIL:
                new1, next1, new2 = {left}, {eta}, {right}
            else:  # Release
                new1, next1, new2 = {right}, {eta}, {left, right}
            old = node.old | {eta}
            budget -= 2 * (len(old) + len(node.new) + len(node.next) + 2)
            if budget < 0:
                raise StateExplosionError([error(
                    "state_explosion", "the LTL formula is too large to translate into an automaton "
                    f"(its tableau passes {MAX_TABLEAU_WORK:,} formula entries)", Span.unknown(),
                    "split it into several assertions")])
            work.append(_Node(set(node.incoming), node.new | (new1 - old), set(old),
                              node.next | next1))
            work.append(_Node(set(node.incoming), node.new | (new2 - old), set(old), set(node.next)))
    return out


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
        """The number of states, the initial pseudo-state 0 included."""
        return len(self.successors)

    @property
    def is_safety(self) -> bool:
        """Every accepting state is doomed: a violation is a finite bad prefix (LTSA's safety case)."""
        return self.accepting <= self.doomed


def buchi_automaton(formula) -> Buchi:
    """A Büchi automaton accepting exactly the infinite words that satisfy `formula`.

    Raises StateExplosionError when the formula is too large to translate (see MAX_TABLEAU_WORK)."""
    store = _Nodes()
    f = _nnf_id(store, formula)
    nodes = _tableau(store, f)
    kinds = store.node
    # the untils of the formula, in a fixed order (node ids are made bottom up, deterministically)
    untils = sorted({u for n in nodes for u in n.old if kinds[u][0] == UNTIL})
    by_id = {n.ident: n for n in nodes}
    succ_of: dict[int, list[int]] = {0: []}
    for n in nodes:
        succ_of.setdefault(n.ident, [])
    for n in nodes:
        for p in n.incoming:
            succ_of[p].append(n.ident)
    in_f = {n.ident: [u not in n.old or kinds[u][2] in n.old for u in untils] for n in nodes}
    label_true = {n.ident: not any(kinds[x][0] in (ATOM, NOT_ATOM) for x in n.old) for n in nodes}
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
    label, _ = graph.list_components(edges)
    cyclic = graph.cyclic_states(edges)
    good_labels = {label[v] for v in accepting if v in cyclic}  # components with an accepting cycle
    good = [v for v in range(len(order)) if label[v] in good_labels]
    useful = graph.reaching(edges, good)
    keep = [j for j in range(len(order)) if j == 0 or j in useful]
    renum = {old: new for new, old in enumerate(keep)}
    atoms = sorted({kinds[x][1] for n in nodes for x in n.old if kinds[x][0] in (ATOM, NOT_ATOM)})

    def lits(q: int, positive: bool) -> frozenset[str]:
        """The atoms tableau node q requires true (`positive`) or false; none at the initial state."""
        if q == 0:
            return frozenset()
        want = ATOM if positive else NOT_ATOM
        return frozenset(kinds[x][1] for x in by_id[q].old if kinds[x][0] == want)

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
    budget = MAX_REFINEMENT_WORK
    while True:
        budget -= n
        if budget < 0:  # the refinement would take too long: keep the automaton as it is
            cls = list(range(n))
            break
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
    cyclic = graph.cyclic_states(succ)
    return Buchi(
        atoms=atoms,
        positive=tuple(positive[rep[c]] for c in order),
        negative=tuple(negative[rep[c]] for c in order),
        successors=succ,
        accepting=frozenset(cls[j] for j in accepting) & cyclic,
        doomed=frozenset(cls[j] for j in doomed),
    )
