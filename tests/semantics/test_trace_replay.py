"""Every reported counterexample is shortest-length plausible and replays on the exported LTS."""

from __future__ import annotations

import pytest

from fsmlang.check import check_file
from fsmlang.loading import load
from fsmlang.model.lts import ERROR
from tests.corpus import CORPUS, expected_rows, needs_corpus

ROWS = [r for r in expected_rows() if r["safety"] in ("DEADLOCK", "PROPERTY_VIOLATION")
        and int(r["states"]) < 200_000]


def replay(lts, trace):
    """The set of states reachable by `trace` (ERROR included), following LTSA's action names."""
    out = lts.out_table()
    current = {0}
    for action in trace:
        nxt = set()
        for s in current:
            if s == ERROR:
                continue
            nxt.update(d for a, d in out[s] if lts.actions[a] == action)
        assert nxt, f"the trace cannot take {action!r}"
        current = nxt
    return current, out


@needs_corpus
@pytest.mark.parametrize("row", ROWS, ids=lambda r: f"{r['file']}:{r['target']}")
def test_counterexamples_replay_on_the_exported_lts(row):
    path = str(CORPUS / row["file"])
    result = check_file(path, target=row["target"])
    (t,) = [t for t in result.targets if t.name == row["target"]]
    lts = load(path).program.compile(row["target"])
    kinds = {"DEADLOCK": "deadlock", "PROPERTY_VIOLATION": "property"}
    found = [f for f in t.findings if f.check == kinds[row["safety"]]]
    assert found
    for f in found:
        reached, out = replay(lts, f.trace)
        if f.check == "property":
            assert ERROR in reached
        else:
            assert any(s != ERROR and not out[s] and s not in lts.end_states for s in reached)
