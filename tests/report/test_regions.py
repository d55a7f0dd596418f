"""Every finding kind is reported at its cause, and each code-flow step at its own action.

The regions are SARIF's (1-based, end column exclusive), pinned on small specs whose columns can be
counted by eye; the deadlock case is the tutorial's broken spec (docs/tutorial.md, section 3).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from fsmlang.check import check_paths
from fsmlang.report import sarif

TUTORIAL = Path(__file__).resolve().parents[2] / "docs" / "tutorial.md"

KINDS = """\
A = (a.pass -> A | a.wait -> A).
N = (x -> N | x -> STOP).
property P = (enter -> leave -> P).
U = (enter -> enter -> leave -> U).
||S = (U || P).
W = (a.pass -> W | a.wait -> WAIT),
WAIT = (a.wait -> WAIT).
progress A_PASSES = {a.pass}
M = (b -> M),
NEVER_HERE = (c -> M).
fluent F = <a.pass, a.wait>
assert NEVER = (!(F)
               )
"""


def _broken_tutorial_spec() -> str:
    """The tutorial's spec with its one-line break, as section 3 tells the reader to make it."""
    text = TUTORIAL.read_text(encoding="utf-8")
    spec = re.search(r"\$ cat hom_for.fsp\n(.*?)```", text, re.DOTALL).group(1)
    assert "DELIVER_RED = (close_to_red_bin -> WANDER)," in spec
    return spec.replace("DELIVER_RED = (close_to_red_bin -> WANDER),",
                        "DELIVER_RED = (close_to_red_bin -> STOP),")


def _region(loc: dict) -> tuple[int, int, int, int]:
    r = loc["physicalLocation"]["region"]
    return r["startLine"], r["startColumn"], r["endLine"], r["endColumn"]


def _results(tmp_path, monkeypatch, text: str, **options) -> list[dict]:
    monkeypatch.chdir(tmp_path)
    Path("spec.fsp").write_text(text, encoding="utf-8")
    log = json.loads(sarif.render(check_paths(["spec.fsp"], **options)))
    return log["runs"][0]["results"]


def _one(results, rule, target=None) -> dict:
    found = [r for r in results if r["ruleId"] == rule
             and (target is None or r["properties"]["target"] == target)]
    assert len(found) == 1, [r["message"]["text"] for r in found]
    return found[0]


def _flow(result) -> list[tuple[str, tuple[int, int, int, int]]]:
    locs = result["codeFlows"][0]["threadFlows"][0]["locations"]
    return [(x["properties"]["action"], _region(x["location"])) for x in locs]


def test_tutorial_deadlock_is_on_the_stop_line_and_each_step_on_its_action(tmp_path, monkeypatch):
    spec = _broken_tutorial_spec()
    lines = spec.splitlines()
    results = _results(tmp_path, monkeypatch, spec)
    dl = _one(results, "deadlock")
    line = next(i for i, t in enumerate(lines, 1) if "-> STOP" in t)
    assert line == 8
    start = lines[7].index("close_to_red_bin") + 1
    assert _region(dl["locations"][0]) == (8, start, 8, start + len("close_to_red_bin"))

    def at(action, n):  # the place of the action's n-th prefix in the text
        hits = [(i, t.index(action + " ->") + 1) for i, t in enumerate(lines, 1)
                if re.search(rf"\b{action} ->", t)]
        i, c = hits[n]
        return (i, c, i, c + len(action))

    assert _flow(dl) == [("on", at("on", 0)), ("red_visible", at("red_visible", 0)),
                         ("red_in_gripper", at("red_in_gripper", 0)),
                         ("close_to_red_bin", at("close_to_red_bin", 0))]
    assert [x["location"]["physicalLocation"]["region"]["startLine"]
            for x in dl["codeFlows"][0]["threadFlows"][0]["locations"]] == [2, 3, 6, 8]


@pytest.fixture
def kinds(tmp_path, monkeypatch):
    return _results(tmp_path, monkeypatch, KINDS, controllers=True)


def test_property_violation_is_at_the_action_that_enters_error(kinds):
    r = _one(kinds, "property")
    assert _region(r["locations"][0]) == (4, 15, 4, 20)  # U's second enter
    assert _flow(r) == [("enter", (4, 6, 4, 11)), ("enter", (4, 15, 4, 20))]
    related = r["relatedLocations"]
    assert [_region(x) for x in related] == [(3, 15, 3, 20)]  # where P speaks of enter
    assert related[0]["message"]["text"] == "enter in P"


def test_nondeterminism_is_at_the_second_alternative(kinds):
    r = _one(kinds, "nondeterminism")
    assert _region(r["locations"][0]) == (2, 15, 2, 16)


def test_named_progress_covers_the_whole_definition_with_its_brace(tmp_path, monkeypatch):
    r = _one(_results(tmp_path, monkeypatch, KINDS, target="W"), "progress", "W")
    assert _region(r["locations"][0]) == (8, 1, 8, 29)
    assert _flow(r) == [("a.wait", (6, 20, 6, 26)), ("a.wait", (7, 9, 7, 15))]


def test_default_progress_is_at_the_target(tmp_path, monkeypatch):
    text = "Q = (b -> Q | c -> R),\nR = (d -> R).\n"
    r = _one(_results(tmp_path, monkeypatch, text), "progress", "Q")
    assert _region(r["locations"][0]) == (1, 1, 1, 2)
    assert _flow(r) == [("c", (1, 15, 1, 16)), ("d", (2, 6, 2, 7))]


def test_check_safety_remark_is_a_note_at_the_target(kinds):
    r = _one(kinds, "progress", "S")
    assert r["level"] == "note"
    assert _region(r["locations"][0]) == (5, 3, 5, 4)


def test_assertion_covers_its_keyword_and_closing_brackets(kinds):
    r = _one(kinds, "ltl", "S")
    assert _region(r["locations"][0]) == (12, 1, 13, 17)


def test_unreachable_is_at_the_state_never_reached(kinds):
    r = _one(kinds, "unreachable")
    assert _region(r["locations"][0]) == (10, 1, 10, 21)


def test_releaser_conflict_is_at_its_state_and_its_trace_at_its_actions(kinds):
    found = [r for r in kinds if r["ruleId"] == "releaser_conflict"
             and r["properties"]["target"] == "W"]
    assert found
    first = found[0]
    assert _region(first["locations"][0]) == (6, 1, 6, 2)
    wait = [r for r in found if r["properties"]["state"] == "WAIT"]
    for r in wait:
        assert _flow(r) == [("a.wait", (6, 20, 6, 26))]


def test_summaries_count_targets_and_one_bug_once(tmp_path, monkeypatch):
    """A process listed only for its static findings is no target; a property violation is one
    error, the progress check's "check safety" remark a note."""
    from fsmlang.report import jsonreport, text

    monkeypatch.chdir(tmp_path)
    Path("s.fsp").write_text("N = (x -> N | x -> STOP).\nproperty P = (enter -> leave -> P).\n"
                             "U = (enter -> enter -> leave -> U).\n||S = (U || P).\n")
    results = check_paths(["s.fsp"], target="S")
    assert [t.name for t in results[0].targets] == ["N", "S"]
    summary = jsonreport.summary(results)
    # N's nondeterminism is a warning by default; U || P's violation the one error
    assert (summary["targets"], summary["errors"], summary["warnings"], summary["notes"]) == (1, 1, 1, 1)
    out = text.render(results)
    assert "  (not a target: only its own static checks ran)" in out
    assert "  note: Safety property violation detected - check safety." in out
    assert out.endswith("FAILED: 1 file, 1 target, 1 error, 1 warning, 1 note\n")
