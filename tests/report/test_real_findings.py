"""The reports on findings the real checks produce: their wording, their details keys, the exit code."""

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from fsmlang.check import check_paths, exit_code
from fsmlang.report import jsonreport, junit, sarif, text

SPECS = Path(__file__).resolve().parents[2] / "specs"

SOURCES = {
    "stuck.fsp": "STUCK = (on -> WANDER),\nWANDER = (red_visible -> STOP).\n",
    "two_progress.fsp": ("progress A = {a}\nprogress B = {b}\n"
                         "P = (a -> b -> P | c -> Q),\nQ = (c -> Q).\n"),
    "lamp.fsp": ("fluent ON = <on, off>\nassert NEVER_ON = []!ON\n"
                 "LAMP = (on -> LIT),\nLIT = (tick -> LIT | off -> LAMP).\n"),
    "outside.fsp": "C = C[0],\nC[i:0..1] = (up -> C[i+1] | down -> C[0]).\n",
    "choice.fsp": "P = (a -> Q | a -> R),\nQ = (b -> P),\nR = (c -> P).\n",
    # MTSA's failedTest/ltlProperty_constraintProperty.lts: the target is the property itself
    "ltl_target.lts": "assert F = [](p -> X q)\nltl_property FLTLP = F\n||ExpectedC = FLTLP.\n",
}


@pytest.fixture
def spec(tmp_path, monkeypatch):
    """Write one of SOURCES into a temporary folder (the working directory) and return its name."""
    monkeypatch.chdir(tmp_path)

    def write(name: str) -> str:
        Path(name).write_text(SOURCES[name], encoding="utf-8")
        return name
    return write


def test_deadlock_and_default_progress_in_ltsa_words(spec):
    results = check_paths([spec("stuck.fsp")])
    out = text.render(results)
    assert "  Trace to DEADLOCK: (line 2)\n      on\n      red_visible\n" in out
    assert "  Progress violation for actions:\n      {on, red_visible}\n" in out
    assert "  Actions in terminal set:\n      {}\n" in out
    assert exit_code(results) == 1 and jsonreport.summary(results)["failed"]


def test_named_progress_properties_each_reported_and_fingerprinted(spec):
    results = check_paths([spec("two_progress.fsp")])
    out = text.render(results)
    assert "Progress violation: A (line 1)" in out and "Progress violation: B (line 2)" in out
    assert out.count("  Actions in terminal set:\n      {c}\n") == 2
    found = json.loads(sarif.render(results))["runs"][0]["results"]
    assert [r["ruleId"] for r in found] == ["progress", "progress"]
    assert found[0]["partialFingerprints"] != found[1]["partialFingerprints"]
    assert [r["locations"][0]["physicalLocation"]["region"]["startLine"] for r in found] == [1, 2]


def test_ltl_violation_named_by_its_assertion(spec):
    results = check_paths([spec("lamp.fsp")])
    (finding,) = [f for t in results[0].targets for f in t.findings if f.check == "ltl"]
    assert finding.details["assertion"] == "NEVER_ON"
    out = text.render(results)
    assert "Violation of LTL property: NEVER_ON (line 2)" in out
    assert "Trace to property violation in NEVER_ON:\n      on\n" in out


@pytest.mark.parametrize("engine", ["explicit", "symbolic"])
def test_ltl_read_over_a_property_target_as_ltsa_does(spec, engine):
    # LTSA: F is violated on ExpectedC by p, p, the trace that also leads FLTLP into ERROR
    results = check_paths([spec("ltl_target.lts")], engine=engine)
    (finding,) = [f for t in results[0].targets for f in t.findings if f.check == "ltl"]
    assert (finding.details["assertion"], finding.trace, finding.state) == ("F", ("p", "p"), "ERROR")
    (verdict,) = [v for v in results[0].targets[0].properties if v.name == "F"]
    assert verdict.verdict == "violated"


def test_nondeterminism_names_action_and_successors(spec):
    results = check_paths([spec("choice.fsp")])
    (finding,) = results[0].targets[0].findings
    assert finding.details["action"] == "a" and sorted(finding.details["successors"]) == ["Q", "R"]
    out = text.render(results)
    assert "warning: nondeterminism: state P has two transitions on a: to " in out
    suite = ET.fromstring(junit.render(results)).find("testsuite")
    assert suite.find("testcase[@name='nondeterminism']/system-out") is not None
    raised = check_paths([spec("choice.fsp")], controllers=True)
    suite = ET.fromstring(junit.render(raised)).find("testsuite")
    assert suite.find("testcase[@name='nondeterminism']/failure").get("type") == "nondeterminism"


def test_warning_diagnostic_follows_strict_in_every_report(spec):
    results = check_paths([spec("outside.fsp")])
    assert any(d.severity == "warning" for d in results[0].diagnostics)
    for strict in (False, True):
        failed = jsonreport.summary(results, strict=strict)["failed"]
        assert failed == (exit_code(results, strict) != 0)
        root = ET.fromstring(junit.render(results, strict=strict))
        assert (int(root.get("failures")) + int(root.get("errors")) > 0) == failed


def test_symbolic_engine_note_never_fails():
    results = check_paths([str(SPECS / "team_forage.fsp")], target="SAFE_TEAM", engine="symbolic")
    notes = [d for d in results[0].diagnostics if d.severity == "note"]
    assert notes, "the symbolic engine says what it leaves to the explicit engine"
    for strict in (False, True):
        s = jsonreport.summary(results, strict=strict)
        assert (s["notes"], s["failed"], exit_code(results, strict)) == (len(notes), False, 0)
    assert {r["level"] for r in json.loads(sarif.render(results))["runs"][0]["results"]} == {"note"}


def test_reports_on_the_shipped_specs_are_stable_and_valid():
    jsonschema = pytest.importorskip("jsonschema")
    results = check_paths([str(SPECS)])
    data = json.loads(jsonreport.render(results))
    jsonschema.validate(data, jsonreport.SCHEMA, cls=jsonschema.Draft202012Validator)
    assert data["summary"]["failed"] == (exit_code(results) != 0)
    again = check_paths([str(SPECS)])
    assert sarif.render(results) == sarif.render(again)
    assert junit.render(results) == junit.render(again)
