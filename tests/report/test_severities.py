"""Notes never fail and are not counted as errors or warnings; every report agrees with the exit code."""

import json
import xml.etree.ElementTree as ET

import pytest

from fsmlang.analysis.findings import FileResult, Finding, TargetResult
from fsmlang.check import exit_code
from fsmlang.diagnostics import Diagnostic, Span
from fsmlang.report import jsonreport, junit, sarif, text


def _warning_diagnostic(path: str = "specs/c.fsp") -> FileResult:
    """A file that compiles with a warning (an index outside its range) and a clean target."""
    d = Diagnostic("warning", "undefined_state", "C[2] is not defined", Span(2, 20, 2, 25, path))
    t = TargetResult("C", "process", 2, 4, (), Span(1, 1, 1, 2, path))
    return FileResult(path, "C = C[0],\nC[i:0..1] = (up -> C[i+1] | down -> C[0]).\n", (d,), (t,))


def _only_warning_finding(violating: FileResult) -> FileResult:
    """A file whose one target has only the unreachable-state warning."""
    warn = violating.targets[-1].findings[-1]
    assert warn.severity == "warning"
    return FileResult("w.fsp", "", (), (TargetResult("W", "process", 1, 0, (warn,)),))


def test_note_is_counted_apart_and_never_fails(noted):
    for strict in (False, True):
        s = jsonreport.summary([noted], strict=strict)
        assert (s["errors"], s["warnings"], s["notes"], s["failed"]) == (0, 0, 1, False)
        assert exit_code([noted], strict) == 0


def test_note_in_text_report(noted):
    out = text.render([noted], strict=True)
    assert "specs/team.fsp:1:3: note: TEAM: checked with BDDs" in out
    assert out.splitlines()[-1] == "OK: 1 file, 1 target, 0 errors, 0 warnings, 1 note"


def test_note_in_sarif_is_level_note_under_its_own_rule(noted):
    (result,) = json.loads(sarif.render([noted], strict=True))["runs"][0]["results"]
    assert (result["ruleId"], result["level"]) == ("symbolic", "note")
    rules = json.loads(sarif.render([noted]))["runs"][0]["tool"]["driver"]["rules"]
    assert rules[result["ruleIndex"]]["defaultConfiguration"]["level"] == "note"


def test_note_in_junit_is_output_not_failure(noted):
    root = ET.fromstring(junit.render([noted], strict=True))
    case = root.find("testsuite/testcase[@name='compile']")
    assert case.find("failure") is None and case.find("error") is None
    assert "note: TEAM: checked with BDDs" in case.find("system-out").text
    assert (root.get("failures"), root.get("errors")) == ("0", "0")


def test_warning_diagnostic_fails_junit_only_under_strict():
    fr = _warning_diagnostic()
    lax = ET.fromstring(junit.render([fr])).find("testsuite/testcase[@name='compile']")
    assert lax.find("failure") is None and "C[2] is not defined" in lax.find("system-out").text
    strict = ET.fromstring(junit.render([fr], strict=True))
    assert strict.find("testsuite/testcase[@name='compile']/failure").get("type") == "undefined_state"
    assert strict.get("failures") == "1"


def test_unlocated_diagnostic_is_said_of_the_file():
    d = Diagnostic("error", "io", "no such file or folder", Span(0, 0, 0, 0, "gone.fsp"))
    out = text.render([FileResult("gone.fsp", None, (d,), ())])
    assert "gone.fsp: error: no such file or folder\n" in out and ":0:0" not in out


@pytest.mark.parametrize("code, severity, rule", [
    ("syntax", "error", "syntax"), ("nesting", "error", "nesting"), ("io", "error", "io"),
    ("encoding", "warning", "encoding"), ("state_explosion", "error", "state_explosion"),
    ("state-explosion", "error", "state_explosion"),
    ("undefined_state", "warning", "undefined_state"), ("symbolic", "note", "symbolic"),
])
def test_diagnostic_rule_is_its_code_in_the_registry(code, severity, rule):
    assert sarif.diagnostic_rule(Diagnostic(severity, code, "m", Span.unknown())) == rule


def _result_sets(clean, violating, bad_syntax, noted):
    """Result sets covering every severity, alone and mixed."""
    only_warning = _only_warning_finding(violating)
    warned = _warning_diagnostic()
    return {
        "clean": [clean], "violating": [violating], "bad syntax": [bad_syntax], "note": [noted],
        "warning finding": [only_warning], "warning diagnostic": [warned],
        "note and warning": [noted, warned, only_warning], "all": [clean, violating, bad_syntax,
                                                                   noted, warned],
    }


@pytest.mark.parametrize("strict", [False, True])
def test_summary_failed_agrees_with_exit_code(clean, violating, bad_syntax, noted, strict):
    for name, results in _result_sets(clean, violating, bad_syntax, noted).items():
        failed = jsonreport.summary(results, strict=strict)["failed"]
        assert failed == (exit_code(results, strict) != 0), name
        verdict = text.render(results, strict=strict).splitlines()[-1].split(":")[0]
        assert verdict == ("FAILED" if failed else "OK"), name
        root = ET.fromstring(junit.render(results, strict=strict))
        assert (int(root.get("failures")) + int(root.get("errors")) > 0) == failed, name
        levels = {r["level"] for r in json.loads(sarif.render(results, strict=strict))
                  ["runs"][0]["results"]}
        assert ("error" in levels) == failed, name


def test_findings_sharing_a_trace_get_distinct_fingerprints():
    def violated(name: str) -> Finding:
        return Finding("progress", "error", f"Progress violation: {name}", ("c",), ("c",), "Q",
                       details={"progress": name, "terminal_set_states": 1,
                                "actions_in_terminal_set": ["c"]})

    t = TargetResult("P", "process", 3, 4, (violated("A"), violated("B")))
    results = json.loads(sarif.render([FileResult("p.fsp", "", (), (t,))]))["runs"][0]["results"]
    assert len({r["partialFingerprints"]["fsmlangFinding/v1"] for r in results}) == 2


def test_ltl_and_nondeterminism_read_their_details():
    ltl = Finding("ltl", "error", "Violation of LTL property: NEVER_ON", ("on",), state="LIT",
                  details={"assertion": "NEVER_ON", "kind": "safety"})
    assert text.finding_lines(ltl) == ["Violation of LTL property: NEVER_ON",
                                       "Trace to property violation in NEVER_ON:", "    on"]
    nd = Finding("nondeterminism", "error", "state P has two transitions on a: to P and to R",
                 state="P", details={"action": "a", "successors": ["P", "R", "Q"]})
    assert "    on a to: P, R, Q" in text.finding_lines(nd)


def test_safety_first_progress_warning_is_one_line():
    f = Finding("progress", "warning", "Safety property violation detected - check safety.",
                details={"reason": "error-reachable"})
    assert text.finding_lines(f) == ["warning: Safety property violation detected - check safety."]


def test_default_progress_lists_the_missing_actions():
    f = Finding("progress", "error", "Progress violation for actions: {on}", ("on",), ("tick",),
                details={"missing": ["on"], "terminal_set_states": 1,
                         "actions_in_terminal_set": ["tick"]})
    assert text.finding_lines(f) == [
        "Progress violation for actions:", "    {on}", "Trace to terminal set of states:", "    on",
        "Cycle in terminal set:", "    tick", "Actions in terminal set:", "    {tick}"]


def test_process_listed_for_static_findings_claims_no_search(violating):
    """A result marked `explored=False` (a process that is not a target) gets no verdict it did not
    earn: no "No deadlocks/errors" line, no passing deadlock/property/progress cases."""
    from dataclasses import dataclass

    @dataclass(frozen=True)
    class StaticOnly(TargetResult):
        explored: bool = False

    warn = violating.targets[0].findings[-1]
    fr = FileResult("s.fsp", "", (), (StaticOnly("W", "process", 4, 3, (warn,)),))
    out = text.render([fr])
    assert "No deadlocks/errors" not in out and "only its own static checks ran" in out
    names = [c.get("name") for c in ET.fromstring(junit.render([fr])).iter("testcase")]
    assert names == ["unreachable"]
