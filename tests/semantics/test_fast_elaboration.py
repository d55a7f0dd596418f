"""The elaborator's fast paths (issue 17) give what the general path gives, and stay linear.

A label of names and integer literals (`a.b[2]`) is read without scopes, a reference without indices is
one lookup, alias chains are resolved once each; writing the same index as `[0+2]` takes the general path,
so the two spellings of one spec must elaborate to the same LTS, warnings and unreachable states.
"""

from __future__ import annotations

import gc
import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fsmlang
from fsmlang.check import check_file
from fsmlang.diagnostics import FspSemanticError


def _compiled(text: str):
    prog = fsmlang.load(text).program
    name = next(iter(prog.processes))
    lts = prog.compile_process(name)
    return lts, [w.message for w in prog.warnings], [s for s, _ in prog.unreachable[name]]


def _general(text: str) -> str:
    """The same spec with every integer index written as a sum (which the fast path does not read)."""
    return re.sub(r"\[(\d+)\]", r"[0+\1]", text)


def _same(lts_a, lts_b) -> None:
    assert lts_a.state_names == lts_b.state_names
    assert lts_a.actions == lts_b.actions
    assert lts_a.transitions == lts_b.transitions
    assert lts_a.end_states == lts_b.end_states
    assert set(lts_a.transition_spans) == set(lts_b.transition_spans)
    assert [sp.line for sp in lts_a.state_spans] == [sp.line for sp in lts_b.state_spans]


LABELS = ["a", "b.c", "d[1]", "e[2].f", "g.h[0][3]", "tau_like", "x_y.z[7]"]
TARGETS = st.one_of(st.integers(0, 7).map(lambda k: f"S{k}"),
                    st.sampled_from(["STOP", "END", "ERROR", "P", "S9", "Q", "S[2]"]))


@st.composite
def flat_specs(draw) -> str:
    """An exported-style process: states with choices, some aliases, undefined and special targets."""
    n = draw(st.integers(1, 7))
    lines = [f"P = {draw(TARGETS)},"]
    for k in range(n):
        if draw(st.integers(0, 5)) == 0:
            lines.append(f"S{k} = {draw(TARGETS)},")  # an alias
            continue
        items = draw(st.lists(st.tuples(st.sampled_from(LABELS), TARGETS), min_size=1, max_size=4))
        lines.append(f"S{k} = (" + " | ".join(f"{a} -> {t}" for a, t in items) + "),")
    return "\n".join(lines)[:-1] + ".\n"


@settings(max_examples=150, deadline=None)
@given(flat_specs())
def test_fast_and_general_paths_give_the_same_process(text):
    try:
        fast = _compiled(text)
    except FspSemanticError as e:
        with pytest.raises(FspSemanticError) as general:
            _compiled(_general(text))
        assert [d.message for d in general.value.diagnostics] == [d.message for d in e.diagnostics]
        return
    general = _compiled(_general(text))
    _same(fast[0], general[0])
    assert fast[1:] == general[1:]


def test_a_long_alias_chain_is_resolved_in_linear_time():
    n = 30_000  # every link walked to the end of the chain took minutes at 10,000
    text = "P = A0,\n" + "".join(f"A{k} = A{k + 1},\n" for k in range(n)) + f"A{n} = (go -> P).\n"
    lts, warnings, unreachable = _compiled(text)
    assert lts.state_names == (f"A{n}",) and lts.transitions == ((0, 1, 0),)
    assert warnings == [] and unreachable == []


def test_the_first_alias_cycle_in_definition_order_is_the_one_reported():
    text = "P = A,\nA = B,\nB = C,\nC = A,\nD = E,\nE = D.\n"
    with pytest.raises(FspSemanticError) as info:
        _compiled(text)
    (d,) = info.value.diagnostics
    assert d.message == "unguarded recursion: A = B = C = A never does an action"
    assert d.span.line == 2  # A's definition, where the cycle is first entered


def test_an_accepting_alias_of_error_keeps_its_moves_out_of_the_lts():
    lts, warnings, _ = _compiled("P = (a -> Q),\nQ@ = if 1 then R else (b -> P).\n")
    assert lts.transitions == ((0, 1, -1),) and warnings[0].startswith("R is not a local process")


@pytest.mark.parametrize("text", ["P = (a -> b -> P).\n", "P = (a -> P\n"])
def test_check_file_leaves_the_collector_on_and_nothing_frozen(tmp_path, text):
    path = tmp_path / "p.fsp"
    path.write_text(text)
    frozen = gc.get_freeze_count()
    check_file(str(path))
    assert gc.isenabled() and gc.get_freeze_count() == frozen


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 5), st.integers(0, 2), st.integers(-1, 5)), max_size=30),
       st.integers(0, 5))
def test_renumbering_gives_the_sorted_distinct_renumbered_moves(trans, start):
    # (a state can have two moves on one action, or one move twice: then the order must be remade)
    from fsmlang.model.lts import ltsa_reachable_order
    from fsmlang.semantics.elaborate import _renumbered

    moves = sorted(trans)
    targets = [[d for s2, _, d in moves if s2 == s] for s in range(6)]
    order = ltsa_reachable_order(targets, start)
    number = [None] * 7
    for i, s in enumerate(order):
        number[s] = i
    number[-1] = -1
    want = tuple(sorted({(number[s], a, number[d]) for s, a, d in moves if number[s] is not None}))
    assert _renumbered(moves, targets, order, number) == want
