"""Strong, weak and trace equivalence: known pairs, distinguishing traces, and the hierarchy."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmlang.analysis.equivalence import equivalent
from fsmlang.diagnostics import UsageError
from fsmlang.model.lts import ERROR, lts_from_labelled, make_lts


def lts(name, moves, n=None, ends=()):
    n = n if n is not None else 1 + max([0] + [max(s, d) for s, _, d in moves])
    return lts_from_labelled(name, [str(i) for i in range(n)], moves, end_states=ends)


A_BC = lts("A", [(0, "a", 1), (1, "b", 2), (1, "c", 3)])          # a -> (b | c)
AB_AC = lts("B", [(0, "a", 1), (0, "a", 2), (1, "b", 3), (2, "c", 4)])  # a -> b | a -> c
AB = lts("C", [(0, "a", 1), (1, "b", 2)])
A_TAU_B = lts("D", [(0, "a", 1), (1, "tau", 2), (2, "b", 3)])
LOOP = lts("L", [(0, "a", 0)])
LOOP2 = lts("M", [(0, "a", 1), (1, "a", 0)])

CASES = [
    # (a, b, strong, weak, trace)
    (A_BC, AB_AC, False, False, True),
    (AB, A_TAU_B, False, True, True),
    (LOOP, LOOP2, True, True, True),
    (A_BC, AB, False, False, False),
    (lts("E", [(0, "a", 1)], ends=[1]), lts("F", [(0, "a", 1)]), False, False, False),
    (lts("G", [(0, "a", ERROR)], n=1), lts("H", [(0, "a", 1)]), False, False, False),
    (lts("I", [(0, "tau", 1), (1, "a", 2)]), lts("J", [(0, "a", 1)]), False, True, True),
    # tau.a + b is not weakly bisimilar to a + b (the tau commits), yet they have the same traces
    (lts("K", [(0, "tau", 1), (1, "a", 2), (0, "b", 3)]),
     lts("N", [(0, "a", 1), (0, "b", 2)]), False, False, True),
]


@pytest.mark.parametrize("a,b,strong,weak,trace", CASES,
                         ids=[f"{c[0].name}-{c[1].name}" for c in CASES])
def test_known_pairs(a, b, strong, weak, trace):
    assert equivalent(a, b, "strong").equivalent is strong
    assert equivalent(a, b, "weak").equivalent is weak
    assert equivalent(a, b, "trace").equivalent is trace


def test_trace_difference_is_shortest_and_explained():
    r = equivalent(A_BC, AB, "trace")
    assert r.distinguishing_trace == ("a", "c")
    assert r.explanation == "after a: A can do c, C cannot"


def test_initial_difference_says_initially():
    r = equivalent(lts("P", [(0, "a", 0)]), lts("Q", [(0, "b", 0)]), "trace")
    assert r.distinguishing_trace == ("a",)
    assert r.explanation.startswith("initially: P can do a, Q cannot")


def test_bisimulation_failure_with_equal_traces_explains_the_branching():
    """No trace tells them apart (B can do a, c too): a formula does, and it is true of A only."""
    r = equivalent(A_BC, AB_AC, "strong")
    assert not r.equivalent
    assert r.distinguishing_trace is None
    assert r.explanation == (
        "A and B have the same traces but are not strongly bisimilar: A can do a into a state where "
        "b is possible and c is possible; no a move of B reaches such a state; A satisfies "
        "<a>(<b>true & <c>true) and B does not")
    assert _sides(A_BC, AB_AC, r) == (True, False)


def _sides(a, b, r, weak=False):
    """Whether the explanation's formula holds of a's start and of b's start, checked on each side's
    own moves (saturated for weak bisimulation); the explanation names first the side it holds of."""
    from fsmlang.analysis.equivalence import holds
    from fsmlang.model.minimise import saturate

    def check(p):
        adj = [set(row) for row in p.out_table()]
        if weak:
            adj = saturate(adj)
        return holds(adj, set(p.end_states), p.actions, 0, r.formula)

    from fsmlang.analysis.equivalence import show_formula

    named_a = f"; {a.name} satisfies {show_formula(r.formula)}" in r.explanation
    assert named_a != (f"; {b.name} satisfies {show_formula(r.formula)}" in r.explanation)
    return (check(a), check(b)) if named_a else (check(b), check(a))




def test_end_is_observable():
    r = equivalent(lts("E", [(0, "a", 1)], ends=[1]), lts("F", [(0, "a", 1)]), "trace")
    assert "can terminate (END)" in r.explanation


def test_error_is_observable():
    r = equivalent(lts("G", [(0, "a", ERROR)], n=1), lts("H", [(0, "a", 1)]), "trace")
    assert r.explanation == "initially: G can do a into ERROR, H cannot"


def test_unknown_relation_is_a_usage_error():
    with pytest.raises(UsageError, match="unknown relation 'bisim'"):
        equivalent(AB, AB, "bisim")


def test_same_names_are_told_apart():
    r = equivalent(AB, AB.with_name("C"), "trace")
    assert r.equivalent
    assert "C (first)" in r.explanation


@st.composite
def random_lts(draw):
    n = draw(st.integers(1, 4))
    moves = draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, 2),
                                    st.integers(0, n - 1)), max_size=2 * n))
    return make_lts("R", [f"s{i}" for i in range(n)], ["tau", "a", "b"], moves)


@settings(max_examples=150, deadline=None)
@given(random_lts(), random_lts())
def test_strong_implies_weak_implies_trace(a, b):
    strong = equivalent(a, b, "strong").equivalent
    weak = equivalent(a, b, "weak").equivalent
    trace = equivalent(a, b, "trace").equivalent
    assert not strong or weak
    assert not weak or trace


@settings(max_examples=100, deadline=None)
@given(random_lts(), random_lts())
def test_a_distinguishing_trace_is_a_trace_of_exactly_one_side_or_of_both(a, b):
    r = equivalent(a, b, "trace")
    if r.equivalent:
        assert r.distinguishing_trace is None
        return
    in_a, in_b = _has_weak_trace(a, r.distinguishing_trace), _has_weak_trace(b, r.distinguishing_trace)
    assert in_a != in_b


def _has_weak_trace(p, trace):
    """Whether `p` can perform the visible `trace` (tau moves free)."""
    table = p.out_table()

    def close(states):
        seen, stack = set(states), list(states)
        while stack:
            for a, d in table[stack.pop()]:
                if a == 0 and d not in seen:
                    seen.add(d)
                    stack.append(d)
        return seen

    current = close({0})
    for act in trace:
        current = close({d for s in current for a, d in table[s] if p.actions[a] == act})
        if not current:
            return False
    return True


@settings(max_examples=150, deadline=None)
@given(random_lts(), random_lts())
def test_a_bisimulation_explanation_is_true(a, b):
    """Whenever a formula explains a difference, the side it names satisfies it and the other not."""
    b = b.with_name("S")
    for relation in ("strong", "weak"):
        r = equivalent(a, b, relation)
        if r.formula is not None:
            assert _sides(a, b, r, weak=relation == "weak") == (True, False), r.explanation


# ---- the `fsmlang equiv` command -----------------------------------------------------------------
SPEC = """
A = (a -> (b -> STOP | c -> STOP)).
B = (a -> b -> STOP | a -> c -> STOP).
C = (a -> H), H = (b -> STOP | c -> STOP).
"""


@pytest.fixture
def spec(tmp_path):
    path = tmp_path / "pair.fsp"
    path.write_text(SPEC)
    return path


def run_cli(*argv):
    from fsmlang.cli import main

    return main([str(x) for x in argv])


def test_equiv_command_exit_codes(spec, capsys):
    assert run_cli("equiv", spec, "A", "C") == 0
    assert run_cli("equiv", spec, "A", "B") == 1
    assert run_cli("equiv", spec, "A", "B", "--relation", "trace") == 0
    out = capsys.readouterr().out
    assert "A and B are not equivalent (strong)" in out
    assert "distinguishing formula: <a>(<b>true & <c>true)" in out


def test_equiv_command_json_and_other_file(spec, tmp_path, capsys):
    other = tmp_path / "other.fsp"
    other.write_text("D = (a -> b -> STOP).\n")
    assert run_cli("equiv", spec, "A", f"{other}:D", "--format", "json") == 1
    import json

    report = json.loads(capsys.readouterr().out)
    assert report["equivalent"] is False
    assert report["distinguishing_trace"] == ["a", "c"]
    assert report["explanation"] == "after a: A can do c, D cannot"


def test_equiv_command_unknown_target_is_bad_input(spec, capsys):
    assert run_cli("equiv", spec, "A", "NOPE") == 2
    assert "no process or composite named 'NOPE'" in capsys.readouterr().err


@pytest.mark.parametrize("relation", ["strong", "weak"])
def test_a_distinguishing_formula_hundreds_of_modalities_deep(relation):
    """Same traces, told apart only after 600 a's: the formula is built, shown and checked on an
    explicit stack (it was a RecursionError past about 300)."""
    from fsmlang.loading import load_text

    chain = " -> ".join(["a"] * 600)
    prog = load_text(f"P = ({chain} -> X),\nX = (a -> b -> STOP | a -> c -> STOP).\n"
                     f"Q = ({chain} -> Y),\nY = (a -> (b -> STOP | c -> STOP)).\n", "deep.lts").program
    p, q = prog.compile("P"), prog.compile("Q")
    r = equivalent(p, q, relation)
    assert not r.equivalent and r.distinguishing_trace is None
    assert r.to_json()["distinguishing_formula"] == "<a>" * 601 + "!<b>true"
    assert _sides(p, q, r, weak=relation == "weak") == (True, False)
