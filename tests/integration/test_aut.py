"""Aldebaran `.aut` files both ways: `lts -f aut` output reads back as the same automaton, mCRL2 and
CADP spellings are understood, `equiv` and `lts` take .aut files, and bad ones are positioned errors."""

from __future__ import annotations

import pytest

from fsmlang.analysis.equivalence import equivalent
from fsmlang.cli import main
from fsmlang.diagnostics import SourceError
from fsmlang.model.aut import parse_aut, to_aut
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
    text = 'des (2, 4, 3)\n(2, "on", 0)\n(0, i, 1)\n(1,tau,2)\n(0, "say \\"hi\\"", 2)\n'
    lts = parse_aut(text, "m.aut")
    assert lts.name == "m"
    assert [(s, a, d) for s, a, d in lts.iter_labelled()] == [(0, "on", 1), (1, "tau", 2),
                                                              (1, 'say "hi"', 0), (2, "tau", 0)]


@pytest.mark.parametrize("text, where, message", [
    ("", "1:1", "the .aut file is empty"),
    ("hello\n", "1:1", "an .aut file starts with `des (initial, transitions, states)`"),
    ("des (0, 1, 2)\n(0 \"a\" 1)\n", "2:1", "expected a transition `(from, \"label\", to)`"),
    ("des (0, 1, 2)\n(0, \"a\", 7)\n", "2:10", "state 7 is past the 2 states the header declares"),
    ("des (0, 2, 2)\n(0, \"a\", 1)\n", "1:1", "the header declares 2 transitions but the file has 1"),
    ("des (5, 0, 2)\n", "1:1", "the initial state 5 is not one of the 2 states"),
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
