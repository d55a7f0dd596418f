"""Minimisation and determinisation: hand-built cases with known results, and algebraic properties."""

from __future__ import annotations

from hypothesis import assume, given, settings
from hypothesis import strategies as st

from fsmlang.analysis.equivalence import equivalent
from fsmlang.model import minimise
from fsmlang.model.lts import ERROR, lts_from_labelled, make_lts
from fsmlang.model.ops import hide


def lts(moves, n=None, ends=(), name="P"):
    """An LTS from (src, action, dst) triples; states named by number."""
    n = n if n is not None else 1 + max([0] + [max(s, d) for s, _, d in moves])
    return lts_from_labelled(name, [str(i) for i in range(n)], moves, end_states=ends)


@st.composite
def random_lts(draw, with_tau=True, max_states=6):
    """A random LTS over tau (optionally), a, b, c, with occasional moves to ERROR and END states."""
    n = draw(st.integers(1, max_states))
    acts = ["a", "b", "c"] + (["tau"] if with_tau else [])
    moves = draw(st.lists(st.tuples(st.integers(0, n - 1), st.sampled_from(acts),
                                    st.integers(-1 if draw(st.booleans()) else 0, n - 1)),
                          max_size=3 * n))
    ends = draw(st.sets(st.integers(0, n - 1), max_size=1))
    ends = {e for e in ends if all(s != e for s, _, _ in moves)}  # END states have no moves
    index = {"tau": 0, "a": 1, "b": 2, "c": 3}
    return make_lts("R", [f"s{i}" for i in range(n)], ["tau", "a", "b", "c"],
                    [(s, index[a], d) for s, a, d in moves], ends)


# ---- hand-built ----------------------------------------------------------------------------------
def test_strong_merges_bisimilar_states_and_numbers_classes_by_smallest_member():
    # 0 -a-> 1, 0 -a-> 2 where 1 and 2 both do b back to 0: 1 ~ 2
    p = lts([(0, "a", 1), (0, "a", 2), (1, "b", 0), (2, "b", 0), (0, "c", 3)])
    m = minimise.strong(p)
    assert m.n_states == 3
    assert list(m.iter_labelled()) == [(0, "a", 1), (0, "c", 2), (1, "b", 0)]
    assert m.state_names == ("0", "1", "3")


def test_strong_keeps_tau_as_an_action():
    p = lts([(0, "tau", 1), (1, "a", 2)])
    assert minimise.strong(p).n_states == 3
    assert minimise.weak(p).n_states == 2


def test_end_is_not_merged_with_stop():
    p = lts([(0, "a", 1), (0, "b", 2)], n=3, ends=[1])
    m = minimise.strong(p)
    assert m.n_states == 3
    assert len(m.end_states) == 1


def test_error_is_its_own_class():
    p = lts([(0, "a", ERROR), (0, "b", 1), (1, "a", 2)], n=3)
    m = minimise.strong(p)
    assert m.n_states == 3  # state 1 (a -> STOP) is not state 0 and not ERROR
    assert (0, "a", ERROR) in list(m.iter_labelled())


def test_weak_bypasses_tau_only_states_like_ltsa():
    # a -> tau -> b -> tau -> P  becomes  a -> b -> P
    p = lts([(0, "a", 1), (1, "tau", 2), (2, "b", 3), (3, "tau", 0)])
    m = minimise.weak(p)
    assert list(m.iter_labelled()) == [(0, "a", 1), (1, "b", 0)]


def test_weak_turns_a_tau_choice_into_a_choice_of_a():
    # a -> (tau -> b -> STOP | tau -> c -> STOP): LTSA's removeNonDetTau gives a->b | a->c
    p = lts([(0, "a", 1), (1, "tau", 2), (1, "tau", 3), (2, "b", 4), (3, "c", 5)])
    m = minimise.weak(p)
    assert m.n_states == 4
    assert sorted(a for _, a, _ in m.iter_labelled()) == ["a", "a", "b", "c"]


def test_weak_drops_tau_cycles():
    p = lts([(0, "a", 1), (1, "tau", 2), (2, "tau", 1), (1, "b", 0), (2, "b", 0)])
    m = minimise.weak(p)
    assert m.n_states == 2
    assert all(a != "tau" for _, a, _ in m.iter_labelled())


def test_determinise_builds_subsets_breadth_first():
    p = lts([(0, "a", 1), (0, "a", 2), (1, "b", 3), (2, "c", 4)])
    d = minimise.determinise(p)
    assert list(d.iter_labelled()) == [(0, "a", 1), (1, "b", 2), (1, "c", 2)]
    assert d.state_names[1] == "{1,2}"


def test_determinise_sends_a_move_with_error_among_its_targets_to_error():
    p = lts([(0, "a", 1), (0, "a", ERROR), (1, "b", 0)], n=2)
    d = minimise.determinise(p)
    assert list(d.iter_labelled()) == [(0, "a", ERROR)]


def test_determinise_leaves_a_deterministic_lts_alone():
    p = lts([(0, "a", 1), (1, "b", 0)])
    assert minimise.determinise(p) is p


# ---- properties ----------------------------------------------------------------------------------
@settings(max_examples=60, deadline=None)
@given(random_lts())
def test_strong_minimisation_is_strongly_bisimilar_and_idempotent(p):
    m = minimise.strong(p)
    assert equivalent(p, m, "strong").equivalent
    assert minimise.strong(m).n_states == m.n_states


@settings(max_examples=60, deadline=None)
@given(random_lts())
def test_weak_minimisation_keeps_weak_traces_and_is_idempotent_in_size(p):
    m = minimise.weak(p)
    assert equivalent(p, m, "trace").equivalent
    assert minimise.weak(m).n_states == m.n_states
    assert m.n_states <= p.n_states


@settings(max_examples=60, deadline=None)
@given(random_lts(with_tau=False))
def test_weak_minimisation_without_tau_is_strong_minimisation(p):
    assert minimise.weak(p).n_states == minimise.strong(p).n_states


@settings(max_examples=60, deadline=None)
@given(random_lts())
def test_determinise_keeps_traces_and_is_deterministic(p):
    assume(not any(a == 0 and d == ERROR for _, a, d in p.transitions))  # LTSA drops tau->ERROR
    d = minimise.determinise(p)
    # LTSA's Determinizer marks a subset END only when it is exactly one END state, so termination
    # after a nondeterministic step is not kept: compare the action traces, END aside.
    assert equivalent(p.with_end_states(frozenset()), d.with_end_states(frozenset()), "trace").equivalent
    seen = set()
    for s, a, _ in d.transitions:
        assert a != 0 and (s, a) not in seen
        seen.add((s, a))


@settings(max_examples=40, deadline=None)
@given(random_lts(with_tau=False), st.sets(st.sampled_from(["a", "b", "c"]), max_size=2))
def test_hiding_then_weak_minimising_keeps_weak_traces(p, hidden):
    h = hide(p, hidden)
    assert equivalent(h, minimise.weak(h), "trace").equivalent
