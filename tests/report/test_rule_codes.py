"""Every report carries the rule code of each finding and diagnostic, and a verdict for every declared
property: SARIF ruleId and its registry rule, JUnit failure type, JSON check/code and properties."""

import json
import xml.etree.ElementTree as ET

from fsmlang.check import check_paths
from fsmlang.report import jsonreport, junit, sarif, text
from fsmlang.rules import RULES

SPEC = """property SAFE = (a -> b -> SAFE).
P = (a -> b -> P | b -> STOP | c -> STOP).
||S = (P || SAFE).
assert B_AFTER_A = [](a -> X b)
assert ALWAYS_A = [] a
progress A = {a}
COIN = (toss -> heads -> COIN | toss -> tails -> COIN).
"""


def _results(tmp_path, **kwargs):
    (tmp_path / "m.fsp").write_text(SPEC)
    return check_paths([str(tmp_path / "m.fsp")], **kwargs)


def test_sarif_rule_ids_are_registry_codes_with_their_defaults(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    run = sarif.sarif_log(_results(tmp_path))["runs"][0]
    rules = run["tool"]["driver"]["rules"]
    assert [r["id"] for r in rules] == list(RULES)
    assert {r["id"]: r["defaultConfiguration"]["level"] for r in rules}["nondeterminism"] == "warning"
    ids = [(r["ruleId"], r["level"]) for r in run["results"]]
    assert ("property", "error") in ids and ("deadlock", "error") in ids
    assert ("nondeterminism", "warning") in ids and ("ltl", "error") in ids
    for r in run["results"]:
        assert rules[r["ruleIndex"]]["id"] == r["ruleId"]


def test_sarif_level_follows_the_users_severity(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    run = sarif.sarif_log(_results(tmp_path, error=["nondeterminism"], warning=["deadlock"]))["runs"][0]
    ids = {(r["ruleId"], r["level"]) for r in run["results"]}
    assert ("nondeterminism", "error") in ids and ("deadlock", "warning") in ids


def test_sarif_files_every_state_explosion_under_one_rule(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "big.fsp").write_text("P = (a -> b -> c -> P).\n")
    (tmp_path / "range.fsp").write_text("P = (a[i:0..20000000] -> P).\n")
    results = check_paths([str(tmp_path / "big.fsp")], max_states=2) + \
        check_paths([str(tmp_path / "range.fsp")])
    run = sarif.sarif_log(results)["runs"][0]
    assert [r["ruleId"] for r in run["results"]] == ["state_explosion", "state_explosion"]


def test_junit_failure_types_are_the_codes(tmp_path):
    root = ET.fromstring(junit.render(_results(tmp_path, controllers=True)))
    types = {f.get("type") for f in root.iter("failure")}
    assert {"deadlock", "property", "ltl", "nondeterminism"} <= types


def test_junit_marks_an_ignored_check_skipped(tmp_path):
    root = ET.fromstring(junit.render(_results(tmp_path, ignore=["progress"])))
    case = root.find("testsuite/testcase[@classname='S'][@name='progress']")
    assert case.find("skipped").get("message") == "the rule progress is not selected"
    assert root.get("skipped") == "1"


def test_json_carries_codes_and_a_verdict_for_every_declared_property(tmp_path):
    report = jsonreport.report(_results(tmp_path))
    (f,) = report["files"]
    s = next(t for t in f["targets"] if t["name"] == "S")
    assert {x["check"] for x in s["findings"]} == {"property", "deadlock", "progress", "ltl"}
    assert s["properties"] == [
        {"name": "SAFE", "kind": "safety", "verdict": "violated", "line": 1},
        {"name": "A", "kind": "progress", "verdict": "violated", "line": 6},
        {"name": "B_AFTER_A", "kind": "assert", "verdict": "holds", "line": 4},
        {"name": "ALWAYS_A", "kind": "assert", "verdict": "violated", "line": 5},
    ]
    assert s["not_checked"] == []


def test_a_suppressed_violation_stays_violated_with_a_note(tmp_path):
    (tmp_path / "m.fsp").write_text(SPEC.replace("assert ALWAYS_A = [] a",
                                                 "assert ALWAYS_A = [] a // fsmlang: ignore[ltl]"))
    report = jsonreport.report(check_paths([str(tmp_path / "m.fsp")]))
    s = next(t for t in report["files"][0]["targets"] if t["name"] == "S")
    assert "ltl" not in {x["check"] for x in s["findings"]}
    assert {"name": "ALWAYS_A", "kind": "assert", "verdict": "violated", "line": 5,
            "note": "its finding is suppressed"} in s["properties"]


def test_text_report_says_an_assert_holds_though_error_is_reachable(tmp_path):
    out = text.render(_results(tmp_path))
    assert "  Trace to property violation in SAFE: (line" in out
    assert "  LTL property B_AFTER_A holds (line 4)\n" in out
    assert "  Violation of LTL property: ALWAYS_A (line 5)\n" in out


def test_text_report_names_the_checks_not_run(tmp_path):
    out = text.render(_results(tmp_path, select=["property", "ltl"]))
    assert "  note: not checked (rules not selected): deadlock, progress\n" in out
    assert "No deadlocks/errors" not in out


def test_json_validates_with_properties_and_not_checked(tmp_path):
    import jsonschema

    data = json.loads(jsonreport.render(_results(tmp_path, ignore=["deadlock", "progress"])))
    jsonschema.validate(data, jsonreport.SCHEMA, cls=jsonschema.Draft202012Validator)
    s = next(t for t in data["files"][0]["targets"] if t["name"] == "S")
    assert s["not_checked"] == ["deadlock", "progress"]
    s["properties"][0]["verdict"] = "maybe"
    try:
        jsonschema.validate(data, jsonreport.SCHEMA, cls=jsonschema.Draft202012Validator)
    except jsonschema.ValidationError:
        return
    raise AssertionError("an unknown verdict must not validate")


def test_symbolic_engine_claims_no_verdict_it_did_not_reach(tmp_path):
    (tmp_path / "two.fsp").write_text("property SA = (a -> b -> SA).\nproperty SB = (b -> a -> SB).\n"
                                      "P = (a -> P | b -> P).\n||S = (P || SA || SB).\n")
    explicit = jsonreport.report(check_paths([str(tmp_path / "two.fsp")]))
    symbolic = jsonreport.report(check_paths([str(tmp_path / "two.fsp")], engine="symbolic"))
    assert [v["verdict"] for v in explicit["files"][0]["targets"][0]["properties"]] == \
        ["violated", "violated"]
    verdicts = symbolic["files"][0]["targets"][0]["properties"]
    assert sorted(v["verdict"] for v in verdicts) == ["not_checked", "violated"]
    assert all("note" in v for v in verdicts if v["verdict"] == "not_checked")
