"""`assert`s lowered from the spec and checked by the pipeline agree with LTSA's verdicts."""

from __future__ import annotations

import csv

import pytest

import fsmlang
from fsmlang.check import check_file
from tests.corpus import CORPUS, needs_corpus


def _rows():
    path = CORPUS / "ltl_expected.tsv"
    if not path.exists():
        return []
    lines = [ln for ln in path.read_text().splitlines() if ln and not ln.startswith("#")]
    return list(csv.DictReader(lines, delimiter="\t"))


def _by_target():
    grouped: dict[tuple[str, str], dict[str, str]] = {}
    for r in _rows():
        grouped.setdefault((r["file"], r["target"]), {})[r["assert"]] = r["verdict"]
    return grouped


@needs_corpus
@pytest.mark.parametrize("key", sorted(_by_target()), ids=lambda k: f"{k[0]}:{k[1]}")
def test_assertion_verdicts_equal_ltsa(key):
    file, target = key
    expected = _by_target()[key]
    result = check_file(str(CORPUS / file), target=target)
    assert not result.has_errors, result.diagnostics
    (t,) = [t for t in result.targets if t.name == target]
    violated = {f.details["assertion"] for f in t.findings if f.check == "ltl"}
    for name, verdict in expected.items():
        assert (name in violated) == (verdict == "VIOLATION"), name


def test_fluents_quantifiers_and_assert_references():
    spec = """
range ID = 1..2
CAR(I=1) = (enter[I] -> exit[I] -> CAR).
||CARS = (CAR(1) || CAR(2)).
fluent IN[i:ID] = <enter[i], exit[i]>
assert NEVER_BOTH = [](!(IN[1] && IN[2]))
assert SOMEONE = []<>exists[i:ID] IN[i]
assert BOTH_LIVE = forall[i:ID] []<>enter[i]
assert ALL = (SOMEONE && BOTH_LIVE)
"""
    from fsmlang.explored import ltl_findings

    loaded = fsmlang.load(spec)
    lts = loaded.program.compile("CARS")
    found = {f.details["assertion"]: f for f in ltl_findings(loaded, lts)}
    assert set(found) == {"NEVER_BOTH"}
    assert len(found["NEVER_BOTH"].trace) == 2
