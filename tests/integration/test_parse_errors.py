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
        "t.fsp:1:9: error: unexpected 'P'; expected '->', ')', '|', '(', ';'\n")
    assert "'..'" in _error("range R = 1 3\n").splitlines()[0]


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
