"""The single-LTS operators against LTSA's CompactState semantics, by example and by algebraic law."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmlang.diagnostics import FsmlangError
from fsmlang.model import ops
from fsmlang.model.lts import ERROR, lts_from_labelled


def labelled(lts):
    """The transitions as a set of (src, action name, dst)."""
    return set(lts.iter_labelled())


P = lts_from_labelled("P", ["A", "B", "C"], [(0, "a.x", 1), (1, "b", 2), (2, "a[1]", 0), (1, "ab", 0)])


@pytest.mark.parametrize("label, expected", [
    ("a.b[2].c", ["a.b[2]", "a.b", "a"]),
    ("a", []),
    ("phil.1.left", ["phil.1", "phil"]),
])
def test_label_prefixes_end_at_boundaries(label, expected):
    assert ops.label_prefixes(label) == expected


def test_relabel_renames_by_boundary_prefix_but_not_inside_a_name():
    r = ops.relabel(P, [("c", "a")])
    assert r.alphabet == ("c.x", "b", "c[1]", "ab")
    assert labelled(r) == {(0, "c.x", 1), (1, "b", 2), (2, "c[1]", 0), (1, "ab", 0)}


def test_relabel_prefers_exact_then_longest_prefix():
    q = lts_from_labelled("Q", ["0"], [(0, "a.b.c", 0), (0, "a.b", 0), (0, "a.d", 0)])
    r = ops.relabel(q, [("x", "a"), ("y", "a.b")])
    assert r.alphabet == ("y.c", "y", "x.d")


def test_relabel_one_to_many_appends_copies_after_the_alphabet():
    r = ops.relabel(P, [("c", "a"), ("d", "a")])
    assert r.alphabet == ("c.x", "b", "c[1]", "ab", "d.x", "d[1]")
    assert (0, "d.x", 1) in labelled(r) and (0, "c.x", 1) in labelled(r)
    assert r.n_transitions == P.n_transitions + 2


def test_relabel_many_to_one_merges_into_the_first_position():
    r = ops.relabel(P, [("z", "a.x"), ("z", "b")])
    assert r.alphabet == ("z", "a[1]", "ab")
    assert labelled(r) == {(0, "z", 1), (1, "z", 2), (2, "a[1]", 0), (1, "ab", 0)}


def test_hide_turns_labels_and_those_under_them_into_tau():
    h = ops.hide(P, ["a"])
    assert h.alphabet == ("b", "ab")
    assert labelled(h) == {(0, "tau", 1), (1, "b", 2), (2, "tau", 0), (1, "ab", 0)}


def test_hide_merges_transitions_that_become_equal():
    q = lts_from_labelled("Q", ["0", "1"], [(0, "x", 1), (0, "y", 1)])
    assert ops.hide(q, ["x", "y"]).transitions == ((0, 0, 1),)


def test_interface_hides_everything_else():
    i = ops.interface(P, ["a"])
    assert i.alphabet == ("a.x", "a[1]")
    assert (1, "tau", 2) in labelled(i) and (1, "tau", 0) in labelled(i)


def test_prefix_labels_every_visible_action_and_keeps_tau():
    q = lts_from_labelled("Q", ["0", "1"], [(0, "tau", 1), (1, "go", 0)])
    r = ops.prefix(q, "r1")
    assert r.name == "r1:Q" and r.alphabet == ("r1.go",)
    assert labelled(r) == {(0, "tau", 1), (1, "r1.go", 0)}


def test_share_copies_the_alphabet_per_prefix_in_order():
    fork = lts_from_labelled("FORK", ["0", "1"], [(0, "get", 1), (1, "put", 0)])
    s = ops.share(fork, ["l", "r"])
    assert s.name == "{l,r}::FORK"
    assert s.alphabet == ("l.get", "l.put", "r.get", "r.put")
    assert labelled(s) == {(0, "l.get", 1), (0, "r.get", 1), (1, "l.put", 0), (1, "r.put", 0)}


def test_extend_alphabet_adds_actions_without_transitions():
    e = ops.extend_alphabet(P, ["zz", "b"])
    assert e.alphabet == (*P.alphabet, "zz") and e.transitions == P.transitions


BRANCH = lts_from_labelled("B", ["A", "B", "C"], [(0, "a", 1), (0, "b", 2), (1, "tau", 0), (1, "c", 2),
                                                   (2, "d", 0)])


def test_high_priority_keeps_only_high_actions_where_enabled():
    h = ops.priority(BRANCH, ["a"], high=True)
    assert labelled(h) == {(0, "a", 1), (1, "tau", 0), (1, "c", 2), (2, "d", 0)}


def test_low_priority_counts_tau_as_high_and_drops_unreachable_states():
    low = ops.priority(BRANCH, ["a", "c"], high=False)
    assert low.state_names == ("A", "C")
    assert labelled(low) == {(0, "b", 1), (1, "d", 0)}


def test_make_property_completes_to_error_and_forgets_end():
    q = lts_from_labelled("SAFE", ["0", "1"], [(0, "enter", 1), (1, "exit", 0)], end_states=[0])
    p = ops.make_property(q)
    assert p.is_property and not p.end_states
    assert labelled(p) == {(0, "enter", 1), (0, "exit", ERROR), (1, "exit", 0), (1, "enter", ERROR)}


def test_make_property_rejects_nondeterminism():
    q = lts_from_labelled("NOPE", ["0", "1"], [(0, "a", 1), (0, "a", 0)])
    with pytest.raises(FsmlangError, match="must be deterministic"):
        ops.make_property(q)


def test_reachable_part_numbers_like_ltsa_depth_first():
    # 0 -a-> 1, 0 -b-> 3, 3 -c-> 1, 2 unreachable. LTSA pops the last pushed (b) first: 0, 3, 1.
    q = lts_from_labelled("Q", ["S0", "S1", "S2", "S3"], [(0, "a", 1), (0, "b", 3), (3, "c", 1), (2, "a", 0)])
    r = ops.reachable_part(q)
    assert r.state_names == ("S0", "S3", "S1")
    assert labelled(r) == {(0, "a", 2), (0, "b", 1), (1, "c", 2)}


# ---- laws --------------------------------------------------------------------------------------

ACTS = ["a", "b", "c.x", "c.y"]


@st.composite
def small_lts(draw):
    n = draw(st.integers(1, 4))
    trans = draw(st.lists(st.tuples(st.integers(0, n - 1), st.sampled_from(ACTS + ["tau"]),
                                    st.integers(0, n - 1)), max_size=8))
    return lts_from_labelled("R", [f"s{i}" for i in range(n)], trans)


@settings(max_examples=40, deadline=None)
@given(small_lts(), st.sets(st.sampled_from(ACTS + ["c"])), st.sets(st.sampled_from(ACTS + ["c"])))
def test_hiding_twice_is_hiding_the_union(p, x, y):
    assert labelled(ops.hide(ops.hide(p, x), y)) == labelled(ops.hide(p, x | y))


@settings(max_examples=40, deadline=None)
@given(small_lts())
def test_trivial_hiding_interface_and_relabel_are_identities(p):
    assert labelled(ops.hide(p, [])) == labelled(p)
    assert labelled(ops.interface(p, p.alphabet)) == labelled(p)
    assert labelled(ops.relabel(p, [(a, a) for a in p.alphabet])) == labelled(p)


@settings(max_examples=40, deadline=None)
@given(small_lts())
def test_relabel_then_back_restores_a_bijective_renaming(p):
    there = [(f"n{i}", a) for i, a in enumerate(p.alphabet)]
    back = [(a, f"n{i}") for i, a in enumerate(p.alphabet)]
    assert labelled(ops.relabel(ops.relabel(p, there), back)) == labelled(p)
