"""`fsmlang fmt`: canonical, idempotent, meaning-preserving layout of FSP, comments kept."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import fsmlang
from fsmlang.cli import main
from fsmlang.diagnostics import FsmlangError
from fsmlang.syntax.format import format_source, significant_tokens, tokenize
from tests.corpus import expected_rows

CORPUS = Path(__file__).resolve().parents[2] / ".." / "shared" / "corpus"
CORPUS_FILES = sorted(CORPUS.glob("*.lts")) if CORPUS.is_dir() else []
needs_corpus = pytest.mark.skipif(not CORPUS_FILES, reason="../shared/corpus is not present")

HOM_FOR = """\
HOM_FOR       = OFF,
OFF           = (on->WANDER),
WANDER        = (red_visible->ACQUIRE_RED
                |blue_visible->ACQUIRE_BLUE
                |off->OFF),   // the robot can be switched off here
ACQUIRE_RED   = (red_in_gripper->DELIVER_RED
                |not_red_visible->WANDER),
DELIVER_RED   = (close_to_red_bin->WANDER),
ACQUIRE_BLUE  = (blue_in_gripper->DELIVER_BLUE
                |not_blue_visible->WANDER),
DELIVER_BLUE  = (close_to_blue_bin->WANDER).
"""

HOM_FOR_CANONICAL = """\
HOM_FOR = OFF,
OFF = (on -> WANDER),
WANDER = (red_visible -> ACQUIRE_RED
         |blue_visible -> ACQUIRE_BLUE
         |off -> OFF), // the robot can be switched off here
ACQUIRE_RED = (red_in_gripper -> DELIVER_RED
              |not_red_visible -> WANDER),
DELIVER_RED = (close_to_red_bin -> WANDER),
ACQUIRE_BLUE = (blue_in_gripper -> DELIVER_BLUE
               |not_blue_visible -> WANDER),
DELIVER_BLUE = (close_to_blue_bin -> WANDER).
"""


def _meaning(text: str) -> list[str]:
    return [t.text for t in significant_tokens(text)]


def _comments(text: str) -> list[str]:
    return [t.text.rstrip() for t in tokenize(text) if t.kind == "comment"]


def test_hom_for_canonical_layout():
    assert format_source(HOM_FOR) == HOM_FOR_CANONICAL


@pytest.mark.parametrize("source, expected", [
    ("P=(a->P).", "P = (a -> P).\n"),
    ("const N=3 range R=0..N P=(a[i:R]->P).", "const N = 3\nrange R = 0..N\nP = (a[i:R] -> P).\n"),
    ("||S=(a:P||{x,y}::Q)/{b/a}\\{c}@{d}.", "||S = (a:P || {x, y}::Q)/{b/a}\\{c}@{d}.\n"),
    ("minimal\n||S(N=2)=forall[i:1..N] P(i).", "minimal ||S(N=2) = forall [i:1..N] P(i).\n"),
    ("C[i:0..2]=(when(i<2)inc->C[i+1]|when(i>0)dec->C[i-1]).",
     "C[i:0..2] = (when (i < 2) inc -> C[i+1]\n            |when (i > 0) dec -> C[i-1]).\n"),
    ("P=(a->STOP)+{b}.", "P = (a -> STOP) + {b}.\n"),
    ("fluent F=<{a},b> initially 1\nassert A=[](F->!<>b)",
     "fluent F = <{a}, b> initially 1\nassert A = [] (F -> !<>b)\n"),
    ("P=Q;R.", "P = Q; R.\n"),
    ("property S=(a->b->S).progress G={a}", "property S = (a -> b -> S).\nprogress G = {a}\n"),
])
def test_spacing_rules(source, expected):
    assert format_source(source) == expected
    assert format_source(expected) == expected


def test_blank_lines_and_comments_are_kept():
    src = "/* top */\n\n\n// defs\nP = (a -> P).   /* trailing */\n\n\nQ = (b\n  // inner\n  -> Q).\n"
    out = format_source(src)
    assert out == ("/* top */\n\n// defs\nP = (a -> P). /* trailing */\n\nQ = (b\n     // inner\n"
                   "     -> Q).\n")
    assert format_source(out) == out


def test_stray_character_is_a_positioned_error():
    with pytest.raises(FsmlangError) as e:
        format_source("P = (a -> P).\nQ = (b ` c).\n", "x.fsp")
    assert str(e.value).startswith("x.fsp:2:8: error: unexpected character '`'")


@needs_corpus
@pytest.mark.parametrize("path", CORPUS_FILES, ids=lambda p: p.name)
def test_corpus_idempotent_same_tokens_same_comments(path):
    src = path.read_text(encoding="utf-8", errors="replace")
    once = format_source(src)
    assert format_source(once) == once
    assert _meaning(once) == _meaning(src)
    assert _comments(once) == _comments(src)


def _parse(text: str):
    """The AST of `text` by fsmlang's parser (equality ignores positions)."""
    from fsmlang.syntax import parser

    return parser.parse(text, "<string>")


@needs_corpus
@pytest.mark.parametrize("path", CORPUS_FILES, ids=lambda p: p.name)
def test_corpus_formatted_parses_to_same_ast(path):
    src = path.read_text(encoding="utf-8", errors="replace")
    try:
        before = _parse(src)
    except FsmlangError:
        # only a file LTSA rejects too may fail to parse; its formatted text must fail the same way
        assert {r["safety"] for r in expected_rows() if r["file"] == path.name} == {"LTSA_FAILED"}
        with pytest.raises(FsmlangError):
            _parse(format_source(src))
        return
    assert _parse(format_source(src)) == before


def test_formatted_hom_for_compiles_to_same_lts():
    before, after = fsmlang.compile_lts(HOM_FOR), fsmlang.compile_lts(format_source(HOM_FOR))
    assert (after.state_names, after.actions, after.transitions) == (
        before.state_names, before.actions, before.transitions)
    assert before.n_states == 6 and before.n_transitions == 10


_atoms = st.sampled_from(["P", "Q", "a", "b.c", "x[i]", "STOP", "(a -> P | b -> Q)", "{a, b}",
                          "N", "1", "// note\n", "/* c */", "\n\n", "when (i < N)", "||", "->",
                          ",", ".", "=", "|", "(", ")", "+", "{", "}", "const", "range", ":",
                          "/", "*", "-", ">", "<", "fluent", "assert", "X"])


@settings(max_examples=150, deadline=None)
@given(st.lists(_atoms, max_size=30), st.lists(st.sampled_from([" ", "", "\n", "  \n "]),
                                                min_size=30, max_size=30))
def test_fmt_is_idempotent_on_token_soup(atoms, gaps):
    src = "".join(a + g for a, g in zip(atoms, gaps))
    try:
        significant_tokens(src)
    except FsmlangError:
        assume(False)  # e.g. '/' then '*' with no gap: an unclosed comment, not FSP
    once = format_source(src)
    assert format_source(once) == once
    assert _meaning(once) == _meaning(src)
    assert _comments(once) == _comments(src)


def test_cli_check_lists_files_and_rewrites(tmp_path, capsys):
    messy = tmp_path / "messy.fsp"
    messy.write_text(HOM_FOR)
    tidy = tmp_path / "tidy.fsp"
    tidy.write_text(HOM_FOR_CANONICAL)
    assert main(["fmt", "--check", str(messy), str(tidy)]) == 1
    out = capsys.readouterr().out
    assert str(messy) in out and str(tidy) not in out
    assert messy.read_text() == HOM_FOR  # --check never writes
    assert main(["fmt", str(messy), str(tidy)]) == 0
    assert messy.read_text() == HOM_FOR_CANONICAL
    assert main(["fmt", "--check", str(messy)]) == 0
    assert list(tmp_path.iterdir()) == sorted(tmp_path.iterdir()) and len(list(tmp_path.iterdir())) == 2


def test_cli_bad_file_exits_2(tmp_path, capsys):
    assert main(["fmt", str(tmp_path / "missing.fsp")]) == 2
    bad = tmp_path / "bad.fsp"
    bad.write_text("P = (a ` P).\n")
    assert main(["fmt", str(bad)]) == 2
    assert "bad.fsp:1:8: error: unexpected character" in capsys.readouterr().err
