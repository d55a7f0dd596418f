"""Parallel composition: LTSA's synchronisation, ERROR, END and numbering, and the algebra of `||`."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmlang.diagnostics import StateExplosionError
from fsmlang.model import ops
from fsmlang.model.compose import Product, explore, parallel
from fsmlang.model.lts import ERROR, lts_from_labelled
from tests.models import diners_components


def diners(n):
    return diners_components(n)


@pytest.mark.parametrize("n, states, transitions", [(2, 36, 64), (3, 214, 564), (5, 7774, 34240)])
def test_dining_philosophers_have_ltsas_counts(n, states, transitions):
    lts = parallel(diners(n), "DINERS")
    assert (lts.n_states, lts.n_transitions) == (states, transitions)


def test_shared_actions_synchronise_and_others_interleave():
    p = lts_from_labelled("P", ["p0", "p1"], [(0, "a", 1), (1, "s", 0)])
    q = lts_from_labelled("Q", ["q0", "q1"], [(0, "b", 1), (1, "s", 0)])
    c = parallel([p, q], "C")
    assert c.actions == ("tau", "a", "s", "b")
    assert c.n_states == 4
    assert {(c.state_name(s), a, c.state_name(d)) for s, a, d in c.iter_labelled()} == {
        ("(p0,q0)", "a", "(p1,q0)"), ("(p0,q0)", "b", "(p0,q1)"),
        ("(p1,q0)", "b", "(p1,q1)"), ("(p0,q1)", "a", "(p1,q1)"), ("(p1,q1)", "s", "(p0,q0)")}


def test_tau_never_synchronises():
    p = lts_from_labelled("P", ["p0", "p1"], [(0, "tau", 1)])
    q = lts_from_labelled("Q", ["q0", "q1"], [(0, "tau", 1)])
    assert parallel([p, q], "C").n_states == 4


def test_numbering_follows_ltsas_hash_stack():
    # (a->A1 | b->A2): LTSA pushes A1 then A2, so A2 is numbered first.
    a = lts_from_labelled("A", ["A", "A1", "A2"], [(0, "a", 1), (0, "b", 2), (1, "c", 0), (2, "d", 0)])
    assert parallel([a], "S").state_names == ("A", "A2", "A1")


def test_error_in_a_component_is_error_of_the_composite_and_counts_as_a_transition():
    prop = ops.make_property(lts_from_labelled("SAFE", ["0", "1"], [(0, "enter", 1), (1, "exit", 0)]))
    user = lts_from_labelled("U", ["u0", "u1", "u2"], [(0, "enter", 1), (1, "enter", 2), (2, "exit", 0)])
    c = parallel([user, prop], "C")
    assert c.n_states == 2  # (u0,0), (u1,1); (u1,1) -enter-> ERROR
    assert (1, c.actions.index("enter"), ERROR) in c.transitions
    assert c.n_transitions == 2


def test_all_end_states_are_one_state():
    p = lts_from_labelled("P", ["p0", "E"], [(0, "a", 1)], end_states=[1])
    q = lts_from_labelled("Q", ["q0", "q1", "q2"], [(0, "a", 1), (0, "a", 2)])  # alphabet within P's
    g = explore(Product((p, q), "C"))
    assert len(g.ends) == 2 and g.n_states == 2 and len(g.deadlocks) == 0
    c = parallel([p, q], "C")
    assert c.n_states == 2 and c.end_states == frozenset({1}) and c.n_transitions == 1


def test_end_needs_the_other_alphabets_inside_the_terminating_ones():
    p = lts_from_labelled("P", ["p0", "E"], [(0, "a", 1)], end_states=[1])
    q = lts_from_labelled("Q", ["q0", "q1"], [(0, "z", 1)])
    g = explore(Product((p, q), "C"))
    assert len(g.ends) == 0 and len(g.deadlocks) == 1


def test_hiding_renames_but_keeps_the_state_space():
    c = parallel(diners(2), "D", hidden=frozenset({"phil.0"}))
    assert c.n_states == 36 and not any(a.startswith("phil.0") for a in c.alphabet)
    e = parallel(diners(2), "D", hidden=frozenset({"phil.0"}), expose=True)
    assert e.alphabet and all(a.startswith("phil.0") for a in e.alphabet)


def test_max_states_stops_with_how_far_it_got():
    with pytest.raises(StateExplosionError, match="explored"):
        explore(Product(tuple(diners(4)), "D"), max_states=100)


def test_many_words_of_state_encoding():
    # 40 three-state components on one shared tick (3**40 needs two int64 words); the last also has u
    ring = [lts_from_labelled(f"C{i}", ["x", "y", "z"], [(0, "tick", 1), (1, "tick", 2), (2, "tick", 0)]
                              + ([(0, "u", 2)] if i == 39 else [])) for i in range(40)]
    g = explore(Product(tuple(ring), "R"))
    assert g.tables.n_words > 1
    assert (g.n_states, g.n_transitions) == (9, 12)


# ---- the algebra -------------------------------------------------------------------------------

ACTS = ["a", "b", "c"]


@st.composite
def small_lts(draw, name):
    n = draw(st.integers(1, 3))
    alpha = draw(st.lists(st.sampled_from(ACTS), min_size=1, max_size=3, unique=True))
    trans = draw(st.lists(st.tuples(st.integers(0, n - 1), st.sampled_from(alpha + ["tau"]),
                                    st.integers(0, n - 1)), max_size=6))
    return lts_from_labelled(name, [f"{name}{i}" for i in range(n)], trans, extra_actions=alpha)


def traces(lts, depth=4):
    """Visible traces up to `depth` (tau skipped), a set of tuples."""
    out = set()
    frontier = {((), 0)}
    table = lts.out_table()
    for _ in range(depth * 2):
        nxt = set()
        for tr, s in frontier:
            out.add(tr)
            for a, d in table[s]:
                if d >= 0:
                    name = lts.actions[a]
                    t2 = tr if name == "tau" else tr + (name,)
                    if len(t2) <= depth:
                        nxt.add((t2, d))
        frontier = nxt
    return out


@settings(max_examples=30, deadline=None)
@given(small_lts("P"), small_lts("Q"))
def test_composition_commutes(p, q):
    pq, qp = parallel([p, q], "PQ"), parallel([q, p], "QP")
    assert (pq.n_states, pq.n_transitions) == (qp.n_states, qp.n_transitions)
    assert traces(pq) == traces(qp)


@settings(max_examples=30, deadline=None)
@given(small_lts("P"), small_lts("Q"), small_lts("R"))
def test_composition_associates(p, q, r):
    left = parallel([parallel([p, q], "PQ"), r], "L")
    right = parallel([p, parallel([q, r], "QR")], "R")
    flat = parallel([p, q, r], "F")
    sizes = {(x.n_states, x.n_transitions) for x in (left, right, flat)}
    assert sizes == {(flat.n_states, flat.n_transitions)}
    assert traces(left) == traces(right) == traces(flat)


@settings(max_examples=30, deadline=None)
@given(small_lts("P"), small_lts("Q"))
def test_composite_traces_are_the_synchronised_product_of_component_traces(p, q):
    c = parallel([p, q], "C")
    tp, tq = traces(p), traces(q)
    for t in traces(c, 3):
        assert tuple(x for x in t if x in p.alphabet) in tp
        assert tuple(x for x in t if x in q.alphabet) in tq
