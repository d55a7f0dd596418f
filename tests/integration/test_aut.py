"""Aldebaran `.aut` files both ways: `lts -f aut` output reads back as the same automaton, mCRL2 and
CADP spellings are understood, `equiv` and `lts` take .aut files, and bad ones are positioned errors."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmlang.analysis.equivalence import equivalent
from fsmlang.cli import main
from fsmlang.diagnostics import SourceError
from fsmlang.model.aut import parse_aut, read_aut_text, to_aut
from fsmlang.model.lts import ERROR, lts_from_labelled
from tests.corpus import SPECS


@pytest.mark.parametrize("spec, target", [("hom_for.fsp", None), ("team_forage.fsp", "SAFE_TEAM"),
                                          ("formation.fsp", None)])
def test_exported_aut_reads_back_strongly_bisimilar(spec, target):
    import fsmlang

    lts = fsmlang.compile_lts(SPECS / spec, target)
    back = parse_aut(to_aut(lts), "x.aut")
    assert (back.n_states, back.n_transitions) == (lts.n_states, lts.n_transitions)
    assert equivalent(lts, back, "strong").equivalent


def test_mcrl2_and_cadp_spellings():
    text = 'des (2, 4, 3)\n(2, "on", 0)\n(0, i, 1)\n(1,tau,2)\r\n(0, "say "hi"", 2)\n'
    lts = parse_aut(text, "m.aut")
    assert lts.name == "m"
    assert [(s, a, d) for s, a, d in lts.iter_labelled()] == [(0, "on", 1), (1, "tau", 2),
                                                              (1, 'say "hi"', 0), (2, "tau", 0)]


# CADP's rules: the label lies between the line's first comma and its last; quotes come off and
# keep all between them (no escape character); an unquoted label is trimmed
@pytest.mark.parametrize("line, label", [
    ('(0, "a\\"b", 0)', 'a\\"b'),                 # no escapes: the backslash stays
    ('(0, "lock(p2, f2)", 0)', "lock(p2, f2)"),     # mCRL2's multi-actions: commas, parentheses
    ("(0, G !1 !(2, 3), 0)", "G !1 !(2, 3)"),       # CADP's unquoted LOTOS offers
    ('(0,"  padded  ",0)', "  padded  "),           # blanks inside quotes are the label's
    ("( 0 ,\tbare label\t, 0 )", "bare label"),
    ('(0, "", 0)', ""),
])
def test_labels_read_by_cadps_rules(line, label):
    lts = parse_aut(f"des (0, 1, 1)\n{line}\n", "m.aut")
    assert [a for _, a, _ in lts.iter_labelled()] == [label]


def test_import_and_lts_read_one_file_alike(tmp_path):
    import fsmlang

    text = 'des (0, 3, 2)\n(0, "a\\"b", 1)\n(1, lock(p, f), 0)\n(1, "x, y", 1)\n'
    (tmp_path / "m.aut").write_text(text)
    (tmp_path / "s.lts").write_text('import M = "m.aut"\n')
    imported = fsmlang.load(tmp_path / "s.lts").program.compile("M")
    read = parse_aut(text, "m.aut")
    assert sorted(imported.iter_labelled()) == sorted(read.iter_labelled())
    assert set(imported.alphabet) == {'a\\"b', "lock(p, f)", "x, y"}


@pytest.mark.parametrize("text, where, message", [
    ("", "1:1", "the .aut file is empty"),
    ("hello\n", "1:1", "an .aut file starts with `des (initial, transitions, states)`"),
    ("des (0, 1, 2)\n(0 \"a\" 1)\n", "2:1", "expected a transition `(from, \"label\", to)`"),
    ("des (0, 1, 2)\n(0, \"a\", 7)\n", "2:10", "state 7 is past the 2 states the header declares"),
    ("des (0, 2, 2)\n(0, \"a\", 1)\n", "1:1", "the header declares 2 transitions but the file has 1"),
    ("des (5, 0, 2)\n", "1:1", "the initial state 5 is not one of the 2 states"),
    ("des (0, 1, 2)\n(x, \"a\", 1)\n", "2:1", "expected a transition `(from, \"label\", to)`"),
    ("des (0, 1, 2)\n(0, \"a\", 1\n", "2:1", "expected a transition `(from, \"label\", to)`"),
    ("des (0, 1, 2)\n(0, \"open, 1)\n", "2:5", "this quoted label has no closing double quote"),
    ("des (0, 1, 2)\n(0, say \"hi\", 1)\n", "2:9", "an unquoted label cannot hold a double quote"),
    ("des (0, 1, 2)\n(0, , 1)\n", "2:4", "this transition has an empty label"),
    ("des (0, 1, 2)\n(9, a, 1)\n", "2:2", "state 9 is past the 2 states the header declares"),
])
def test_malformed_files_are_positioned_errors(text, where, message):
    with pytest.raises(SourceError) as e:
        parse_aut(text, "bad.aut")
    d = e.value.diagnostics[0]
    assert (f"{d.span.line}:{d.span.column}", d.message) == (where, message)


def test_equiv_and_lts_read_aut_files(tmp_path, capsys):
    spec = tmp_path / "eq.fsp"
    spec.write_text("A = (on -> (red -> A | blue -> A)).\nB = (on -> red -> B | on -> blue -> B).\n")
    aut = tmp_path / "a.aut"
    assert main(["lts", str(spec), "-t", "A", "-f", "aut", "-o", str(aut)]) == 0
    assert aut.read_text() == 'des (0, 3, 2)\n(0, "on", 1)\n(1, "red", 0)\n(1, "blue", 0)\n'
    assert main(["equiv", str(spec), "A", f"{aut}:a"]) == 0
    assert main(["equiv", str(aut), "a", f"{spec}:B"]) == 1
    out = capsys.readouterr().out
    assert "A and " in out and "distinguishing formula: <on>(<blue>true & <red>true)" in out
    assert main(["lts", str(aut), "-f", "json"]) == 0
    assert '"alphabet": [\n  "on",\n  "red",\n  "blue"\n ]' in capsys.readouterr().out
    bad = tmp_path / "bad.aut"
    bad.write_text("des (0, 1, 1)\n(0, a)\n")
    assert main(["lts", str(bad)]) == 2
    assert f"{bad}:2:1: error: expected a transition" in capsys.readouterr().err


def test_check_says_what_an_aut_file_is(tmp_path, capsys):
    aut = tmp_path / "model.lts"  # even under an FSP suffix
    aut.write_text('des (0, 1, 1)\n(0, "a", 0)\n')
    assert main(["check", str(aut)]) == 2
    err = capsys.readouterr().out
    assert f"{aut}:1:1: error: this is an Aldebaran .aut automaton (mCRL2, CADP), not an FSP spec" in err


def test_a_malformed_import_is_an_error_at_the_import_naming_the_aut_place(tmp_path):
    import fsmlang
    from fsmlang.diagnostics import FsmlangError

    (tmp_path / "m.aut").write_text('des (0, 1, 2)\n(0, say "hi", 1)\n')
    (tmp_path / "s.lts").write_text('P = (a -> P).\nimport M = "m.aut"\n||C = (P || M).\n')
    with pytest.raises(FsmlangError) as info:
        fsmlang.load(tmp_path / "s.lts").program.system("C")
    d = info.value.diagnostics[0]
    assert d.code == "import" and d.span.line == 2
    assert d.message == ("m.aut:2:9: not an Aldebaran (.aut) file: an unquoted label cannot hold a "
                         "double quote")


# ---- write then read: every label but a line break comes back exactly -------------------------
_LABEL_CHARS = st.characters(blacklist_categories=("Cs",), blacklist_characters="\n\r")


@settings(max_examples=80, deadline=None)
@given(st.integers(1, 5).flatmap(lambda n: st.tuples(
    st.just(n),
    st.lists(st.tuples(st.integers(0, n - 1), st.text(_LABEL_CHARS, max_size=8),
                       st.integers(-1, n - 1)), max_size=12, unique=True))))
def test_written_aut_reads_back_exactly(case):
    n, moves = case
    moves = [(s, a, d) for s, a, d in moves if a not in ("tau", "i")]  # those read as the internal action
    lts = lts_from_labelled("W", [str(i) for i in range(n)], moves)
    aut = read_aut_text(to_aut(lts), "w.aut")
    error_state = lts.n_states
    written = {(s, lts.actions[a], error_state if d == ERROR else d) for s, a, d in lts.transitions}
    assert (aut.initial, aut.n_states) == (0, lts.n_states + (1 if lts.has_error else 0))
    assert set(aut.edges) == written and len(aut.edges) == lts.n_transitions


@settings(max_examples=60, deadline=None)
@given(st.text(max_size=40))
def test_any_text_reads_or_is_a_positioned_error(text):
    try:
        read_aut_text("des (0, 1, 2)\n" + text.replace("\n", " ") + "\n", "x.aut")
    except SourceError as e:
        d = e.diagnostics[0]
        assert d.span.path == "x.aut" and d.span.line >= 1 and d.span.column >= 1
