"""Messages of one kind at one place are said once with their count; --all (or JSON) gives each."""

from __future__ import annotations

import json
from pathlib import Path

from fsmlang import cli
from fsmlang.diagnostics import Span, error, grouped

SPECS = Path(__file__).resolve().parents[2] / "specs"
# 41 states, each with two transitions on a: one nondeterminism finding (and conflict) a state
MANY = "P = P[0], P[i:0..40] = (a -> P[i] | a -> P[(i+1)%41] | b -> Q[i]), Q[j:0..40] = (c -> STOP).\n"


def test_grouped_counts_runs_of_one_kind_at_one_place_in_order():
    here, there = Span(1, 1, 1, 2, "f"), Span(2, 1, 2, 2, "f")
    ds = [error("x", "one", here), error("y", "other", here), error("x", "two", here),
          error("x", "three", there)]
    assert [(d.message, n) for d, n in grouped(ds)] == [("one", 2), ("other", 1), ("three", 1)]


def test_compile_of_unsafe_team_says_its_error_once_with_the_count(tmp_path, capsys):
    args = ["compile", str(SPECS / "team_forage.fsp"), "-t", "UNSAFE_TEAM", "-o", str(tmp_path / "x.py")]
    assert cli.main(args) == cli.EXIT_INPUT
    err = capsys.readouterr().err.splitlines()
    assert [line for line in err if ": error: " in line][0].endswith(
        "reaches ERROR on r.2.enter_bin; a controller must never enter ERROR")
    assert sum(": error: " in line for line in err) == 1
    assert err[-1] == "  ... and 191 more controller_error errors at this place (--all prints each)"
    assert len(err) == 5
    assert not (tmp_path / "x.py").exists()
    assert cli.main([*args, "--all"]) == cli.EXIT_INPUT
    assert sum(": error: " in line for line in capsys.readouterr().err.splitlines()) == 192


def test_check_groups_a_states_findings_and_json_keeps_each(tmp_path, capsys):
    spec = tmp_path / "many.fsp"
    spec.write_text(MANY)
    assert cli.main(["check", str(spec)]) == 1  # its deadlock and progress violation
    out = capsys.readouterr().out.splitlines()
    assert sum("nondeterminism:" in line for line in out) == 1
    assert "    ... and 40 more nondeterminism warnings at line 1 (--all or --format json lists each)" in out
    assert out[-1] == "FAILED: 1 file, 1 target, 2 errors, 41 warnings"  # each is counted
    cli.main(["check", str(spec), "--all"])
    assert sum("nondeterminism:" in line for line in capsys.readouterr().out.splitlines()) == 41
    cli.main(["check", str(spec), "-f", "json"])
    findings = json.loads(capsys.readouterr().out)["files"][0]["targets"][0]["findings"]
    assert sum(f["check"] == "nondeterminism" for f in findings) == 41


def test_synthesize_groups_its_unknown_actions(tmp_path, capsys):
    spec = tmp_path / "sy.fsp"
    spec.write_text("P = (a -> P).\ncontrollerSpec G = {controllable = {b[0..30]}}\n"
                    "controller ||C = (P)~{G}.\n")
    assert cli.main(["synthesize", str(spec)]) == cli.EXIT_INPUT
    err = capsys.readouterr().err.splitlines()
    assert sum(": error: " in line for line in err) == 1
    assert err[-1] == "  ... and 30 more unknown_action errors at this place (--all prints each)"
