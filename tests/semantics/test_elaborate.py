"""Sequential processes compiled as LTSA compiles them: the paper's tables, numbering, semantics."""

from __future__ import annotations

import pytest

import fsmlang
from fsmlang.analysis.system import check_system
from fsmlang.diagnostics import FspSemanticError, render
from fsmlang.model.lts import ERROR, Automaton
from tests.corpus import CORPUS, SPECS, expected_rows, needs_corpus


def table(lts):
    """(states, alphabet, transitions by name, names) — Table 1 up to renumbering."""
    trans = {(lts.state_names[s], a, lts.state_names[d]) for s, a, d in lts.iter_labelled()}
    return lts.n_states, set(lts.alphabet), trans, set(lts.state_names)


def paper_table(rows, names):
    """Table 1's column as printed in the paper, with its own numbering resolved by its names."""
    by_num = dict(names)
    trans = set()
    for line in rows.split("|"):
        s, a, d = line.split()
        trans.add((by_num[int(s)], a, by_num[int(d)]))
    return trans


# Table 1 of the paper: (spec, its "i = NAME" lines, its transitions as printed, its alphabet)
TABLE1 = {
    "hom_for.fsp": (
        [(0, "OFF"), (1, "DELIVER_BLUE"), (2, "DELIVER_RED"), (3, "ACQUIRE_BLUE"), (4, "WANDER"),
         (5, "ACQUIRE_RED")],
        "0 on 4|1 close_to_blue_bin 4|2 close_to_red_bin 4|3 blue_in_gripper 1|"
        "3 not_blue_visible 4|4 red_visible 5|4 blue_visible 3|4 off 0|5 red_in_gripper 2|"
        "5 not_red_visible 4",
        {"on", "red_visible", "blue_visible", "off", "red_in_gripper", "not_red_visible",
         "close_to_red_bin", "blue_in_gripper", "not_blue_visible", "close_to_blue_bin"}),
    "soccer_forward.fsp": (
        [(0, "OFF"), (1, "GO_TO_BALL"), (2, "BEHIND_BALL"), (3, "WANDER")],
        "0 on 3|1 close_to_ball 2|2 hit_ball 3|3 ball_visible 1|3 close_to_ball 2|3 off 0",
        {"ball_visible", "close_to_ball", "hit_ball", "off", "on"}),
    "soccer_goalkeeper.fsp": (
        [(0, "OFF"), (1, "GO_TO_BALL"), (2, "DEFEND"), (3, "WANDER")],
        "0 on 3|1 hit_ball 3|2 ball_close 1|3 ball_visible 2|3 ball_close 1|3 off 0",
        {"on", "ball_visible", "ball_close", "off", "hit_ball"}),
}


@pytest.mark.parametrize("spec", sorted(TABLE1))
def test_table1_of_the_paper_up_to_renumbering(spec):
    names, rows, alphabet = TABLE1[spec]
    states, got_alphabet, trans, state_names = table(fsmlang.compile_lts(SPECS / spec))
    assert states == len(names)
    assert got_alphabet == alphabet
    assert trans == paper_table(rows, names)
    assert state_names == {n for _, n in names}


def test_hom_for_alphabet_order_and_ltsa_numbering():
    lts = fsmlang.compile_lts(SPECS / "hom_for.fsp")
    assert lts.alphabet == ("on", "red_visible", "blue_visible", "off", "red_in_gripper",
                            "not_red_visible", "close_to_red_bin", "blue_in_gripper",
                            "not_blue_visible", "close_to_blue_bin")
    # LTSA's own numbering (fsp-reference.md): 0 OFF, 1 WANDER, 2 ACQUIRE_BLUE, ...
    assert lts.state_names == ("OFF", "WANDER", "ACQUIRE_BLUE", "DELIVER_BLUE", "ACQUIRE_RED",
                               "DELIVER_RED")


def test_automaton_five_tuple_of_the_paper():
    m = Automaton.of(fsmlang.compile_lts(SPECS / "hom_for.fsp"))
    assert m.s == "OFF" and m.F == frozenset({"OFF"})
    assert len(m.K) == 6 and len(m.Sigma) == 10 and m.is_deterministic
    assert m.delta[("WANDER", "red_visible")] == frozenset({"ACQUIRE_RED"})
    ended = Automaton.of(fsmlang.compile_lts("P = (a -> END)."))
    assert ended.F == frozenset({"END"})


def test_indexed_states_parameters_and_guards():
    lts = fsmlang.compile_lts("COUNT(N=3) = COUNT[0],\nCOUNT[i:0..N] = (when(i<N) inc->COUNT[i+1]"
                              " | when(i>0) dec->COUNT[i-1]).")
    assert lts.state_names == ("COUNT[0]", "COUNT[1]", "COUNT[2]", "COUNT[3]")
    assert (lts.n_states, lts.n_transitions) == (4, 6)


def test_stop_states_are_one_state_and_prefixes_get_fresh_states():
    lts = fsmlang.compile_lts("P = (a -> STOP | b -> c -> STOP | d -> c -> STOP).")
    assert lts.n_states == 4  # P, STOP, and one fresh state after b and after d
    assert lts.n_transitions == 5


def test_index_out_of_range_is_error_with_a_warning():
    loaded = fsmlang.load("S = S[0],\nS[v:0..2] = (up -> S[v+1]).")
    lts = loaded.program.compile("S")
    assert (2, 3 - 1, ERROR) in {(s, a, d) for s, a, d in lts.transitions} or lts.has_error
    (w,) = loaded.program.warnings
    assert w.severity == "warning" and "S[3] is not defined" in w.message
    assert (w.span.line, w.span.column) == (2, 20)


def test_label_values_and_ltsa_action_spelling():
    lts = fsmlang.compile_lts("set S = {red, blue}\nP = (pick[c:S] -> drop[c] -> P | x[1][2] -> P).")
    assert lts.alphabet == ("pick.red", "drop.red", "pick.blue", "drop.blue", "x.1.2")


def test_ltsa_identifies_flattened_indices():
    # PORT[s:S][v] with s = "1.2" is the same state as PORT[1][2][v] (LTSA names both PORT.1.2.v)
    text = ("range M = 0..1\nset S = {[M],[M][M]}\nPORT = (send[x:M] -> PORT[x]),\n"
            "PORT[v:M] = (send[x:M] -> PORT[x][v] | receive[v] -> PORT),\n"
            "PORT[s:S][v:M] = (receive[v] -> PORT[s]).")
    lts = fsmlang.compile_lts(text)
    assert "PORT[1][0]" in lts.state_names and lts.n_states == 7


def test_sequential_composition():
    lts = fsmlang.compile_lts("A = (a -> END).\nB = (b -> END).\nP = A;B;P.", "P")
    assert lts.n_states == 2 and set(lts.alphabet) == {"a", "b"}


def test_relabel_hide_and_alphabet_extension():
    lts = fsmlang.compile_lts("P = (a -> b -> P) + {c} / {x/a} \\ {b}.")
    assert set(lts.alphabet) == {"x", "c"} and lts.actions[0] == "tau"
    assert {lts.actions[a] for _, a, _ in lts.transitions} == {"x", "tau"}


def test_property_completes_to_error():
    loaded = fsmlang.load("property SAFE = (enter -> exit -> SAFE).")
    lts = loaded.program.compile("SAFE")
    assert lts.is_property and lts.n_transitions == 4 and lts.has_error


@pytest.mark.parametrize("text, message", [
    ("P = Q,\nQ = P.", "unguarded recursion: P = Q = P never does an action"),
    ("P = (a -> P).\nP = (b -> P).", "'P' is defined twice (first at line 1)"),
    ("const N = 3/0\nP = (a -> P).", "division by zero"),
    ("P = (a[i] -> P).", "the variable 'i' is not bound here"),
    ("P = (a[N] -> P).", "'N' is not defined"),
    ("range R = 3..1\nP = (a -> P).", "the range 3..1 is empty (its lower bound is above its upper bound)"),
    ("P = P.", "P is defined as itself: a process must do an action before recursing"),
    ("Q(N=1) = (a -> END).\nP = Q(1,2);P.", "Q takes 1 argument(s), 2 given"),
])
def test_semantic_errors_are_positioned(text, message):
    with pytest.raises(FspSemanticError) as info:
        fsmlang.load(text).program.compile(fsmlang.load(text).program.targets()[0].name)
    d = info.value.diagnostics[0]
    assert d.message == message and d.span.line >= 1, render(d, text)


def test_all_undefined_names_in_compositions_are_reported_at_once():
    with pytest.raises(FspSemanticError) as info:
        fsmlang.load("P = (a -> P).\n||S = (P || T || U).")
    assert [d.message for d in info.value.diagnostics] == [
        "the process 'T' is not defined", "the process 'U' is not defined"]


def test_undefined_local_names_are_error_with_a_warning_and_a_hint():
    # LTSA: "WANDR defined to be ERROR" (a warning), the reference leads to ERROR
    loaded = fsmlang.load("WANDER = (red -> WANDER | blue -> WANDR).")
    lts = loaded.program.compile("WANDER")
    assert (0, lts.actions.index("blue"), ERROR) in lts.transitions
    (w,) = loaded.program.warnings
    assert w.message == "WANDR is not a local process of WANDER: taken to be ERROR, as LTSA does"
    assert w.severity == "warning" and w.hint == "did you mean 'WANDER'?"
    assert (w.span.line, w.span.column) == (1, 35)


def test_a_top_level_process_named_as_a_local_one_is_error_with_a_warning():
    loaded = fsmlang.load("P = (a -> Q).\nQ = (b -> Q).")
    lts = loaded.program.compile("P")
    assert (lts.n_states, lts.n_transitions, lts.has_error) == (1, 1, True)
    (w,) = loaded.program.warnings
    assert w.message == "Q is not a local process of P: taken to be ERROR, as LTSA does"
    assert "'Q' is a top-level process, not a local process of P" in w.hint


def test_an_index_name_bound_again_rebinds_it():
    lts = fsmlang.compile_lts("P = (a[i:1..2].b[i:0..1] -> c[i] -> P).")
    assert "a.2.b.1" in lts.alphabet and "c.1" in lts.alphabet and "c.2" not in lts.alphabet




@needs_corpus
@pytest.mark.parametrize("row", [r for r in expected_rows() if r["safety"] != "LTSA_FAILED"],
                         ids=lambda r: f"{r['file']}:{r['target']}")
def test_counts_and_verdicts_equal_ltsa(row):
    loaded = fsmlang.load(CORPUS / row["file"])
    result = check_system(loaded.program.system(row["target"]),
                          progress=loaded.program.progress_specs())
    got = (result.states, result.transitions, result.safety, result.progress)
    assert got == (int(row["states"]), int(row["transitions"]), row["safety"], row["progress"])


from hypothesis import given, settings  # noqa: E402

from tests.syntax.test_parser import specs  # noqa: E402


@settings(max_examples=80, deadline=None)
@given(specs())
def test_generated_programs_compile_or_fail_with_fsmlang_errors(spec):
    from fsmlang.diagnostics import FsmlangError
    from fsmlang.semantics.program import Program
    from fsmlang.syntax.printer import print_spec

    text = print_spec(spec)
    try:
        prog = Program.of(spec)
        lts = prog.compile("P")
    except FsmlangError:
        return
    # what compiles is an LTS whose start state is P (or where P's alias leads)
    assert lts.n_states >= 1 and lts.actions[0] == "tau", text
    assert fsmlang.compile_lts(text).n_states == lts.n_states


def test_shipped_specs_are_in_canonical_layout():
    from fsmlang.syntax.format import format_source

    for spec in sorted(SPECS.glob("*.fsp")):
        if spec.name == "hom_for.fsp":
            continue  # the paper's text, kept exactly as printed
        text = spec.read_text()
        assert format_source(text, str(spec)) == text, f"run: fsmlang fmt {spec}"
