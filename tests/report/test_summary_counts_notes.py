"""The summary line counts every note the report prints, the "not checked" ones included."""

from __future__ import annotations

from pathlib import Path

import pytest

from fsmlang.check import check_paths
from fsmlang.report import text
from fsmlang.report.jsonreport import summary

SPECS = Path(__file__).resolve().parents[2] / "specs"
ASSERTING = "P = (a -> b -> P).\nassert A = []<> a\nassert B = [] !c\n"


@pytest.mark.parametrize("ignore", [("deadlock", "progress"), ("ltl",), ("ltl", "deadlock"), ()])
def test_each_printed_note_is_counted(tmp_path, ignore):
    spec = tmp_path / "p.fsp"
    spec.write_text(ASSERTING)
    results = check_paths([str(spec), str(SPECS / "hom_for.fsp")], ignore=ignore)
    report = text.render(results)
    printed = sum(1 for line in report.splitlines() if line.lstrip().startswith("note:")
                  or ": note: " in line)
    assert summary(results)["notes"] == printed
    assert report.splitlines()[-1].endswith(f", {printed} note" + ("s" if printed != 1 else "")) \
        or printed == 0


def test_ignoring_deadlock_and_progress_says_one_note():
    results = check_paths([str(SPECS / "hom_for.fsp")], ignore=("deadlock", "progress"))
    assert text.render(results).splitlines()[-2:] == [
        "", "OK: 1 file, 1 target, 0 errors, 0 warnings, 1 note"]
