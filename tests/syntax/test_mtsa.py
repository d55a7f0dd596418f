"""MTSA-only syntax gets a positioned message naming the construct, and LTSA's way where it has one."""

from __future__ import annotations

import pytest

from fsmlang.diagnostics import FspSyntaxError, render
from fsmlang.syntax.parser import parse

NO = "MTSA syntax that LTSA does not accept"

# (source, "line:col: message", hint or None)
CASES = [
    ("const N = 2\ndef LeftP(p) = p\nP = (a -> P).\n",
     f"2:1: error: 'def' starts a function definition (def F(x) = expression): {NO}",
     "LTSA has no functions: write the expression where it is used, or a const for a fixed value"),
    ("range R = 0..2\nP = (foreach [i:R] a[i] -> P).\n",
     f"2:6: error: 'foreach' (a choice repeated over a range) is {NO}",
     "LTSA binds the index in the action itself: (a[i:R] -> P)"),
    ("range R = 0..2\nP = (foreach {x, y} x -> P).\n",
     f"2:6: error: 'foreach' (a choice repeated over a range) is {NO}",
     "LTSA binds the index in the action itself: (a[i:R] -> P)"),
    ("const N = 4\nconst H = N \\ 2\nP = (a -> P).\n",
     f"2:13: error: '\\' as integer division is {NO}", "LTSA divides integers with '/': write N / 2"),
    ("const N = 4\nrange R = 0..N\\2\n",
     f"2:15: error: '\\' as integer division is {NO}", "LTSA divides integers with '/': write N / 2"),
    ("P(N=4) = (when (N \\ 2 > 1) a -> P).\n",
     f"1:19: error: '\\' as integer division is {NO}", "LTSA divides integers with '/': write N / 2"),
    ("P = Q[0],\nQ[i:0..3] = (a[i \\ 2] -> Q[i]).\n",
     f"2:18: error: '\\' as integer division is {NO}", "LTSA divides integers with '/': write N / 2"),
    ("const K = 2 ** 3\n", f"1:13: error: '**' (a power) is {NO}",
     "LTSA has no power operator: multiply (N * N) or write the value"),
    ("const D = 2.5\n", f"1:11: error: '2.5' (a decimal number) is {NO}", "LTSA's numbers are integers"),
    ("const N = 3\nP(I=0) = (a[I == 0 ? N : I] -> P).\n",
     f"2:20: error: 'c ? x : y' (a conditional expression) is {NO}",
     "in a process write if c then P else Q, or guard the choices with when (c) ... | when (!c) ..."),
    ("P = (a? -> P).\n", f"1:6: error: 'a?' (a maybe transition of a modal transition system) is {NO}",
     "LTSA's transitions are all required: write 'a'"),
    ("P = (a -> {0.5 : P + 0.5 : Q}),\nQ = (b -> P).\n",
     f"1:11: error: '{{p : P + q : Q}}' (a probabilistic choice) is {NO}",
     "LTSA has no probabilities: a choice (a -> P | a -> Q) keeps the alternatives"),
    ("const H = 1\nP = (a -> {H : P + H : Q}),\nQ = (b -> P).\n",
     f"2:11: error: '{{p : P + q : Q}}' (a probabilistic choice) is {NO}",
     "LTSA has no probabilities: a choice (a -> P | a -> Q) keeps the alternatives"),
    ("A = ( (1) a -> STOP\n    | (3) b -> STOP\n    ).\n",
     f"1:7: error: '(1)' before an action (a weight of a probabilistic choice) is {NO}",
     "LTSA has no probabilities: write the choice without weights, (a -> P | b -> Q)"),
    ("P = (a -> P).\nQ = (b -> Q).\n||S = (P +ca Q).\n",
     f"3:10: error: '+ca' (a composition of modal transition systems) is {NO}",
     "LTSA composes processes in parallel with '||'"),
    ("P = (a -> P).\nQ = (b -> Q).\n||S = (P ++ Q).\n", f"3:10: error: '++' (a merge) is {NO}",
     "LTSA composes processes in parallel with '||'"),
    ("P = (a -> b -> P) ! {c}.\n",
     f"1:19: error: '! {{...}}' after a definition (actions that lead to ERROR) is {NO}",
     "LTSA writes such an action into the process: (bad -> ERROR)"),
    ("P = (a -> P).\n||C = (P)~{G}.\n",
     f"2:10: error: '~{{Goal}}' outside a controller definition is {NO}",
     "fsmlang reads MTSA's synthesis as: controller ||C = (Plant)~{Goal}."),
    ("P = (a -> P).\noptimistic ||S = (P).\n",
     f"2:1: error: 'optimistic' asks for the optimistic LTS of a modal transition system: {NO}", None),
    ("P = (a -> P).\nminimal probabilistic P2 = (a -> P2).\n",
     f"2:9: error: 'probabilistic' asks for a probabilistic automaton: {NO}", None),
    ("P = (a -> P).\ngr ||C = (P)~{G}.\n",
     f"2:1: error: 'gr' asks for a GR(1) controller ('gr' is MTSA's other name for 'controller'): {NO}",
     "fsmlang reads MTSA's synthesis as: controller ||C = (Plant)~{Goal}."),
    ("P = (a -> P).\nexploration E = {environment = {P}}\n",
     f"2:1: error: 'exploration' starts an exploration definition: {NO}", None),
    ("P = (a -> P).\neTS S = {}\n",
     f"2:1: error: 'eTS' starts an existential triggered scenario: {NO}", None),
    ("P = (a -> P).\nltl_property Q = []a\ncontrollerSpec G = {\n  safety = {Q}\n  failure = {a}\n}\n",
     "5:3: error: 'failure' is a controllerSpec clause of MTSA that fsmlang does not read "
     "(LTSA has no controllerSpec)",
     "fsmlang reads the clauses safety, assumption, liveness, controllable, marking and nonblocking"),
]


def _assert_first_error(source: str, first: str, hint: str) -> None:
    """The first error of `source` renders its first line as `first` (after the path) with `hint`."""
    with pytest.raises(FspSyntaxError) as info:
        parse(source, "m.lts")
    d = info.value.diagnostics[0]
    assert render(d, source).splitlines()[0] == "m.lts:" + first
    assert d.hint == hint


@pytest.mark.parametrize(("source", "first", "hint"), CASES)
def test_mtsa_only_syntax_is_named_at_its_place(source, first, hint):
    _assert_first_error(source, first, hint)


def test_an_action_named_like_an_mtsa_keyword_is_still_an_action():
    # MTSA's keywords are FSP names everywhere but at a definition's start
    spec = parse("P = (plant -> def -> foreach -> failure -> P).\n")
    assert [d.name for d in spec.definitions] == ["P"]


def test_a_lower_case_process_name_keeps_its_own_hint():
    with pytest.raises(FspSyntaxError) as info:
        parse("p = (a -> p).\n")
    assert info.value.diagnostics[0].hint == ("process names start with an upper-case letter: "
                                               "did you mean 'P'?")


def test_hiding_after_a_process_is_not_read_as_division():
    with pytest.raises(FspSyntaxError) as info:
        parse("P = (a -> P) \\ b.\n")
    assert "division" not in info.value.diagnostics[0].message


# Suffix operators in an assertion, and set differences where LTSA's labelElement reads them.
SUFFIX = ("as in LTSA, an assertion takes only + {extra alphabet} after its formula; a set difference "
          "is written inside braces: {S\\{a}}")
DIFFERENCE = "fsmlang reads a difference inside braces, as in sets and fluents)"
FORMULA_CASES = [
    ("assert F = []!({a,b,c}\\{c})\n", "1:23: error: a set difference in a formula stands inside braces "
     "in fsmlang", "write {{a,b,c}\\{c}} (LTSA also reads {a,b,c}\\{c}; " + DIFFERENCE),
    ("ltl_property F = []!{a,b}\\{b}\n", "1:26: error: a set difference in a formula stands inside "
     "braces in fsmlang", "write {{a,b}\\{b}} (LTSA also reads {a,b}\\{b}; " + DIFFERENCE),
    ("set S = {a,b}\nassert F = []!(S\\{b})\n", "2:17: error: '\\' cannot follow a formula or a name in it",
     SUFFIX),
    ("assert F = []!a \\ {a}\n", "1:17: error: '\\' cannot follow a formula or a name in it", SUFFIX),
    ("assert F = []!{a,b} @{a}\n", "1:21: error: '@' (an interface) cannot follow a formula or a name "
     "in it", SUFFIX),
    ("constraint F = []!a / {x/a}\n", "1:21: error: '/' (a relabelling) cannot follow a formula or a "
     "name in it", SUFFIX),
    ("set A = {a,b}\nP = (a -> P | A\\{a} -> P).\n", "2:16: error: a set difference in an action stands "
     "inside braces in fsmlang", "write {A\\{a}} (LTSA also reads A\\{a}; " + DIFFERENCE),
    ("P = (a -> P | {a,b}\\{a} -> P).\n", "1:20: error: a set difference in an action stands inside "
     "braces in fsmlang", "write {{a,b}\\{a}} (LTSA also reads {a,b}\\{a}; " + DIFFERENCE),
]


@pytest.mark.parametrize(("source", "first", "hint"), FORMULA_CASES)
def test_suffixes_and_differences_in_formulas_and_actions(source, first, hint):
    _assert_first_error(source, first, hint)


def test_the_suggested_braces_parse_and_an_alphabet_extension_stays_accepted():
    spec = parse("set A = {a,b}\nP = (a -> P | {A\\{a}} -> P).\nassert F = []!({{a,b,c}\\{c}}) + {d}\n")
    assert [d.name for d in spec.definitions] == ["A", "P", "F"]
