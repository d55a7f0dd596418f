"""Fluent LTL on hand-built LTSs: LTSA's reading after each action, fair choice, deadlock, free actions."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmlang.analysis.ltl import (
    Always,
    And,
    Atom,
    Eventually,
    FalseF,
    Fluent,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    TrueF,
    Until,
    WeakUntil,
    atoms_of,
    check_ltl,
)
from fsmlang.limits import Limits
from fsmlang.model.buchi import buchi_automaton, nnf
from fsmlang.model.lts import ERROR, lts_from_labelled

a, b, c, p = Atom("a"), Atom("b"), Atom("c"), Atom("P")


def lts(moves, n=None, ends=()):
    n = n if n is not None else 1 + max([0] + [max(s, d) for s, _, d in moves])
    return lts_from_labelled("S", [str(i) for i in range(n)], moves, end_states=ends)


# 0 -a-> 0, 0 -b-> 1 -c-> 0: a fair execution does a, b and c infinitely often
CHOICE = lts([(0, "a", 0), (0, "b", 1), (1, "c", 0)])
P_FLUENT = {"P": Fluent("P", frozenset({"b"}), frozenset({"c"}))}


CASES = [
    # (system, formula, fluents, violated, trace + cycle length or None)
    (CHOICE, Always(Eventually(a)), {}, False, None),          # fair choice: a recurs
    (CHOICE, Always(Eventually(c)), {}, False, None),
    (CHOICE, Always(Not(b)), {}, True, 1),
    (CHOICE, Eventually(Always(a)), {}, True, None),
    (CHOICE, p, P_FLUENT, True, 1),                            # read after the first action
    (CHOICE, Not(p), P_FLUENT, True, 1),
    (CHOICE, Always(Implies(p, Eventually(Not(p)))), P_FLUENT, False, None),
    (CHOICE, Always(Implies(b, Next(c))), {}, False, None),
    (CHOICE, Always(Implies(b, Next(a))), {}, True, 2),
    (CHOICE, Always(Iff(p, b)), P_FLUENT, False, None),          # P holds exactly after b here
    (CHOICE, Always(Or(Not(b), p)), P_FLUENT, False, None),
    (CHOICE, Until(Not(c), b), {}, False, None),
    (CHOICE, Until(a, c), {}, True, None),   # b before any c; a U c is liveness: trace + cycle
    (CHOICE, WeakUntil(Or(a, b), c), {}, False, None),
    (CHOICE, Until(Or(a, b), c), {}, False, None),               # fair: c eventually
    (CHOICE, TrueF(), {}, False, None),
    (CHOICE, FalseF(), {}, True, 1),
    # a -> b -> STOP: the run ends after b; []<>a fails there, []<>b holds (the last action)
    (lts([(0, "a", 1), (1, "b", 2)]), Always(Eventually(a)), {}, True, 2),
    (lts([(0, "a", 1), (1, "b", 2)]), Always(Eventually(b)), {}, False, None),
    # the system's alphabet lacks x: the property may do x whenever it likes (LTSA composes it)
    (CHOICE, Always(Not(Atom("x"))), {}, True, 1),
    (CHOICE, Eventually(Atom("x")), {}, False, None),
]


@pytest.mark.parametrize("system,formula,fluents,violated,length", CASES)
def test_verdicts(system, formula, fluents, violated, length):
    found = check_ltl(system, formula, fluents, "PROP")
    assert (found is not None) is violated
    if found is not None:
        assert found.check == "ltl" and found.severity == "error"
        assert found.message == "Violation of LTL property: PROP"
        assert found.details["assertion"] == "PROP"
        if length is not None:
            assert len(found.trace) + len(found.cycle) == length


def test_liveness_counterexample_has_a_cycle_in_a_terminal_set():
    # 0 -a-> 1 -b-> 1: <>[] ... ; []<>a fails on the b loop
    system = lts([(0, "a", 1), (1, "b", 1)])
    found = check_ltl(system, Always(Eventually(a)), {}, "LIVE")
    assert found.trace == ("a", "b") and found.cycle == ("b",)
    assert found.details["kind"] == "liveness"


def test_safety_counterexample_is_a_shortest_trace():
    system = lts([(0, "a", 1), (1, "a", 2), (2, "b", 0), (0, "c", 3), (3, "b", 0)])
    found = check_ltl(system, Always(Not(b)), {}, "NOB")
    assert found.trace == ("c", "b") and found.cycle == ()
    assert found.details["kind"] == "safety"


def test_tau_is_a_step_that_clears_action_atoms():
    system = lts([(0, "a", 1), (1, "tau", 0)])
    assert check_ltl(system, Always(Implies(a, Next(a))), {}, "AA") is not None
    assert check_ltl(system, Always(Implies(a, Next(Not(a)))), {}, "AN") is None


def test_fluent_initially_true():
    system = lts([(0, "x", 0)])
    on = {"P": Fluent("P", frozenset({"b"}), frozenset({"c"}), initially=True)}
    off = {"P": Fluent("P", frozenset({"b"}), frozenset({"c"}), initially=False)}
    assert check_ltl(system, Always(p), on, "P") is not None      # b and c are free actions
    only_x = lts([(0, "x", 0)])
    sealed = {"P": Fluent("P", frozenset({"x"}), frozenset({"y"}), initially=False)}
    assert check_ltl(only_x, Always(p), sealed, "P") is None or "y" in check_ltl(
        only_x, Always(p), sealed, "P").trace
    assert check_ltl(system, Eventually(p), off, "P") is None


def test_a_step_into_error_is_read_by_a_safety_formula():
    # MTSA's ||ExpectedC = FLTLP with ltl_property FLTLP = [](p -> X q): the second p takes the system
    # to ERROR and breaks the formula: LTSA's 2-step counterexample
    p_, q_ = Atom("p"), Atom("q")
    system = lts([(0, "p", 1), (0, "q", 0), (1, "p", ERROR), (1, "q", 0)], n=2)
    found = check_ltl(system, Always(Implies(p_, Next(q_))), {}, "F")
    assert found is not None and found.trace == ("p", "p") and found.state == "ERROR"
    assert found.details["kind"] == "safety"


def test_a_step_into_error_the_formula_allows_is_left_to_the_safety_check():
    system = lts([(0, "b", 1), (1, "a", ERROR), (1, "b", 0)], n=2)
    assert check_ltl(system, Always(Or(a, b)), {}, "AB") is None
    assert check_ltl(system, Always(Not(a)), {}, "NA").trace == ("b", "a")  # a itself is the breach


def test_the_first_bad_step_wins():
    # b then b breaks the formula (depth 2) before a's step into ERROR at depth 3 would
    system = lts([(0, "b", 1), (1, "b", 2), (2, "a", ERROR), (2, "c", 0)], n=3)
    found = check_ltl(system, Always(And(Implies(b, Next(c)), Not(a))), {}, "BC")
    assert found is not None and found.trace == ("b", "b") and found.state == "2"


def test_error_moves_are_left_to_the_safety_check_for_liveness():
    # LTSA's liveness search stops at ERROR without an LTL trace ("check safety")
    system = lts([(0, "a", ERROR), (0, "b", 0)], n=1)
    assert check_ltl(system, Always(Eventually(b)), {}, "GFB") is None


def test_fluent_sets_must_be_disjoint():
    with pytest.raises(ValueError, match="share a"):
        Fluent("F", frozenset({"a"}), frozenset({"a"}))


def test_atoms_of():
    assert atoms_of(Always(Implies(a, Until(b, Not(c))))) == {"a", "b", "c"}


# ---- the automaton against a direct evaluation on lasso words -----------------------------------
def _succ(i, word, loop):
    """The position after i on the lasso (the last one is followed by `loop`)."""
    return i + 1 if i + 1 < len(word) else loop


def _future(i, word, loop):
    """The positions reachable from i, in order, each once (the lasso unrolled until it repeats)."""
    seen, out = set(), []
    while i not in seen:
        seen.add(i)
        out.append(i)
        i = _succ(i, word, loop)
    return out


def holds(f, word, i, loop):
    """Whether f holds at position i of the lasso word word[:loop] (word[loop:])^omega."""
    if isinstance(f, TrueF):
        return True
    if isinstance(f, FalseF):
        return False
    if isinstance(f, Atom):
        return f.name in word[i]
    if isinstance(f, Not):
        return not holds(f.operand, word, i, loop)
    if isinstance(f, And):
        return holds(f.left, word, i, loop) and holds(f.right, word, i, loop)
    if isinstance(f, Or):
        return holds(f.left, word, i, loop) or holds(f.right, word, i, loop)
    if isinstance(f, Implies):
        return not holds(f.left, word, i, loop) or holds(f.right, word, i, loop)
    return _holds_temporal(f, word, i, loop)


def _holds_temporal(f, word, i, loop):
    """`holds` for X, [], <>, U and W."""
    if isinstance(f, Next):
        return holds(f.operand, word, _succ(i, word, loop), loop)
    if isinstance(f, Always):
        return all(holds(f.operand, word, j, loop) for j in _future(i, word, loop))
    if isinstance(f, Eventually):
        return any(holds(f.operand, word, j, loop) for j in _future(i, word, loop))
    if isinstance(f, (Until, WeakUntil)):
        for j in _future(i, word, loop):
            if holds(f.right, word, j, loop):
                return True
            if not holds(f.left, word, j, loop):
                return False
        return isinstance(f, WeakUntil)
    raise TypeError(f)


def accepts(ba, word, loop):
    """Whether the Büchi automaton accepts the lasso word (search over (state, position) pairs)."""
    import networkx as nx

    n = len(word)
    g = nx.DiGraph()
    start = (0, -1)
    g.add_node(start)
    frontier = [start]
    while frontier:
        q, i = frontier.pop()
        j = 0 if i == -1 else (i + 1 if i + 1 < n else loop)
        for r in ba.successors[q]:
            if ba.positive[r] <= word[j] and not (ba.negative[r] & word[j]):
                node = (r, j)
                if node not in g:
                    g.add_node(node)
                    frontier.append(node)
                g.add_edge((q, i), node)
    for comp in nx.strongly_connected_components(g):
        v = next(iter(comp))
        cyclic = len(comp) > 1 or g.has_edge(v, v)
        if cyclic and any(q in ba.accepting for q, _ in comp):
            return True
    return False


formulas = st.recursive(
    st.sampled_from([Atom("a"), Atom("b"), TrueF()]),
    lambda sub: st.one_of(
        st.builds(Not, sub), st.builds(And, sub, sub), st.builds(Or, sub, sub),
        st.builds(Implies, sub, sub), st.builds(Next, sub), st.builds(Always, sub),
        st.builds(Eventually, sub), st.builds(Until, sub, sub), st.builds(WeakUntil, sub, sub)),
    max_leaves=5)
letters = st.sampled_from([frozenset(x) for x in itertools.chain.from_iterable(
    itertools.combinations("ab", k) for k in range(3))])


@settings(max_examples=200, deadline=None)
@given(formulas, st.lists(letters, min_size=1, max_size=4), st.data())
def test_automaton_accepts_exactly_the_words_that_satisfy_the_formula(f, word, data):
    loop = data.draw(st.integers(0, len(word) - 1))
    assert accepts(buchi_automaton(f), word, loop) == holds(f, word, 0, loop)


def test_nnf_pushes_negation_to_atoms():
    f = nnf(Not(Always(Implies(a, Eventually(b)))))
    text = repr(f)
    assert "Implies" not in text and "Always" not in text
    assert "Not(operand=Atom(name='b'))" in text


def test_the_hashed_product_numbers_states_as_the_dense_one(monkeypatch):
    """Past ltljit.DENSE_KEYS the product's states are hashed, not indexed: the same search."""
    from fsmlang.analysis import ltljit
    from fsmlang.analysis.ltl import _Product
    from fsmlang.model.buchi import buchi_automaton
    from fsmlang.model.compose import parallel
    from tests.models import diners_components

    system = parallel(diners_components(3), "DINERS")
    ba = buchi_automaton(Not(Always(Eventually(Atom("phil.0.eat")))))
    dense = _Product(system, ba, {}, Limits(max_states=10**6))
    monkeypatch.setattr(ltljit, "DENSE_KEYS", 0)
    hashed = _Product(system, ba, {}, Limits(max_states=10**6))
    assert len(dense.keys) > 100
    assert dense.keys.tolist() == hashed.keys.tolist()
    assert (dense.src.tolist(), dense.dst.tolist()) == (hashed.src.tolist(), hashed.dst.tolist())
    assert check_ltl(system, Always(Eventually(Atom("phil.0.eat"))), {}, "EAT") is not None


def test_an_explored_product_checks_as_its_lts():
    """The product's own edge arrays (no LTS built) give the LTS's verdicts, traces and states."""
    from fsmlang.analysis.ltl import SystemEdges
    from fsmlang.model.compose import Product, explore, materialise
    from tests.models import diners_components

    product = Product(tuple(diners_components(3)), "DINERS")
    graph = explore(product, record_edges=True)
    edges, lts = SystemEdges.of_graph(graph, "DINERS"), materialise(graph, "DINERS")
    eat, sit = Atom("phil.0.eat"), Atom("phil.1.sitdown")
    for formula in (Always(Eventually(eat)), Always(Not(eat)), Always(Implies(sit, Next(Not(sit)))),
                    Eventually(Always(Not(sit)))):
        ours, theirs = check_ltl(edges, formula, {}, "P"), check_ltl(lts, formula, {}, "P")
        assert (ours is None) == (theirs is None), formula
        if ours is not None:
            assert (len(ours.trace), ours.details) == (len(theirs.trace), theirs.details), formula
            assert ours.state in lts.state_names or ours.state == "ERROR"


_PRODUCT_SCRIPT = """
import sys
from fsmlang.analysis import ltljit
from fsmlang.analysis.ltl import Always, Atom, Eventually, Not, _Product
from fsmlang.limits import Limits
from fsmlang.model.buchi import buchi_automaton
from fsmlang.model.compose import parallel
from tests.models import diners_components

ltljit.COMPILE_WORK = int(sys.argv[1])
system = parallel(diners_components(2), "DINERS")
p = _Product(system, buchi_automaton(Not(Always(Eventually(Atom("phil.0.eat"))))), {},
             Limits(max_states=10**6))
print("numba" in sys.modules, p.keys.tolist(), p.dst.tolist(), p.edge_act.tolist())
"""


def test_a_small_product_is_searched_without_numba_and_as_compiled():
    """Below COMPILE_WORK the same kernels run as plain Python (no numba import); compiled, they
    number the product's states and edges alike."""
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]

    def run(work: int) -> tuple[str, str]:
        out = subprocess.run([sys.executable, "-c", _PRODUCT_SCRIPT, str(work)], cwd=root,
                             capture_output=True, text=True, check=True).stdout
        return out.split(" ", 1)

    (plain_numba, plain), (jit_numba, jit) = run(1 << 30), run(0)
    assert (plain_numba, jit_numba) == ("False", "True")
    assert plain == jit


@pytest.mark.parametrize("limit", ["time", "memory"])
def test_the_product_search_stops_at_the_budgets(limit):
    """--time-limit and --max-memory (the Limits record) reach the LTL product search: a positioned
    state-explosion error, not a search that runs past them."""
    import time

    from fsmlang.diagnostics import StateExplosionError
    from fsmlang.model.compose import parallel
    from tests.models import diners_components

    system = parallel(diners_components(2), "DINERS")
    if limit == "time":  # already past
        limits = Limits(time_limit=1.0, deadline=time.monotonic() - 1.0)
    else:
        limits = Limits(max_memory=1)
    with pytest.raises(StateExplosionError) as got:
        check_ltl(system, Always(Eventually(Atom("phil.0.eat"))), {}, "EAT", limits=limits)
    message = got.value.diagnostics[0].message
    assert message.startswith("LTL check of DINERS")
    assert ("time limit" if limit == "time" else "memory budget") in message
