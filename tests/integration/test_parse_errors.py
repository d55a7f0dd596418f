"""Parse errors a new user meets, in words: symbols and keywords as written, never grammar names."""

from __future__ import annotations

import pytest

from fsmlang.diagnostics import FspSyntaxError, render
from fsmlang.syntax.parser import parse


def _error(text: str) -> str:
    with pytest.raises(FspSyntaxError) as e:
        parse(text, "t.fsp")
    return render(e.value.diagnostics[0], text)


def test_arrow_is_named_as_arrow_and_range_dots_as_dots():
    assert _error("P = (a  P).\n").startswith(
        "t.fsp:1:9: error: unexpected 'P'; expected '->', '(', ';'\n")
    assert "'..'" in _error("range R = 1 3\n").splitlines()[0]


def test_expected_lists_only_what_can_follow():
    # the LALR state after a label in a choice merges contexts (a definition's '.' among them);
    # the message names what can follow the label here, never "missing '.'"
    assert _error("P=(a[2]-END).\n").splitlines()[0] == (
        "t.fsp:1:8: error: unexpected '-'; expected '->', '.', '(', ';', '['")
    assert _error("P = (a -> b P).\n").splitlines()[0] == (
        "t.fsp:1:13: error: unexpected 'P'; expected '->', ')', '|', '(', ';'")


def test_no_grammar_token_names_reach_the_user():
    for text in ("p = (a -> p).\n", "P = (a -> ", "P = (a -> P).\n foo bar\n", "P = (a -> if).\n",
                 "const = 3\n", "P = (a -> P) \\ .\n"):
        first = _error(text).splitlines()[0]
        assert "__ANON" not in first and not any(w in first for w in (
            "ANIMATION", "ASSERT", "CONST", "LPAR", "RPAR", "UPPERID", "LOWERID", "END_DOT")), first


def test_a_definition_start_is_said_in_one_phrase_with_the_upper_case_hint():
    assert _error("p = (a -> p).\n") == (
        "t.fsp:1:1: error: unexpected 'p'; expected the start of a definition (a process name, '||', "
        "const, range, set, property, progress, fluent, assert, ...)\n"
        "    p = (a -> p).\n"
        "    ^\n"
        "  hint: process names start with an upper-case letter: did you mean 'P'?")


@pytest.mark.parametrize("text", ["P = (a -> ", "P = (a -> P\n\n\n", "P = (a -> // comment\n"])
def test_an_error_at_the_end_of_the_file_shows_the_last_line(text):
    out = _error(text).splitlines()
    assert out[0].startswith("t.fsp:1:") and "unexpected end of file" in out[0]
    assert out[1].startswith("    P = (a ->") and out[2].strip() == "^"


def test_a_composite_after_an_assertion_is_a_composite():
    """LTSA's rule (an assertion's formula is unary at the top) ends the formula before `||S`."""
    text = "P = (a -> P).\nfluent F = <a, b>\nassert ALWAYS = []F\n||S = (P).\n"
    kinds = [type(d).__name__ for d in parse(text, "t.fsp").definitions]
    assert kinds[-2:] == ["AssertDef", "CompositeDef"]


def test_missing_dot_names_the_process_not_its_local_definition():
    text = "RANCID = COUNT[0],\nCOUNT[i:0..2] = (inc -> COUNT[i+1])\n\nQ = (b -> Q).\n"
    assert _error(text).splitlines()[0] == (
        "t.fsp:2:36: error: missing '.' at the end of the definition of RANCID (found 'Q')")


@pytest.mark.parametrize("text, line", [
    ("fluent F = <a, b>\nP = (a -> b -> P).\nassert A = F || F\n", 3),  # `||F` read as a composite
    ("fluent F = <a, b>\nP = (a -> b -> P).\nassert A = F || F\nQ = (c -> Q).\n", 4),
    ("fluent F = <a, b>\nP = (a -> b -> P).\nassert A = []F && F\n", 3),
])
def test_binary_formula_without_parentheses_gets_the_hint(text, line):
    out = _error(text)
    assert out.startswith(f"t.fsp:{line}:")
    assert out.splitlines()[-1] == (
        "  hint: as in LTSA, the formula of an assertion is a unary one ([]..., <>..., !..., a "
        "name): put a binary formula in parentheses, e.g. assert A = (p -> q)")


def test_a_composite_after_an_assertion_gets_no_formula_hint():
    out = _error("fluent F = <a, b>\nassert A = []F\n||S = (P || Q\n")
    assert "hint: as in LTSA, the formula" not in out
