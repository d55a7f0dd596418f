"""JUnit XML: a suite per file, a case per target and check, failures with traces."""

import xml.etree.ElementTree as ET

from fsmlang.report import junit


def test_parses_and_counts(clean, violating, bad_syntax):
    root = ET.fromstring(junit.render([clean, violating, bad_syntax]))
    assert root.tag == "testsuites"
    suites = root.findall("testsuite")
    assert [s.get("name") for s in suites] == ["specs/hom_for.fsp", "specs/broken.fsp",
                                               "specs/typo.fsp"]
    assert (root.get("tests"), root.get("failures"), root.get("errors")) == ("8", "3", "1")


def test_clean_file_has_passing_cases_for_base_checks(clean):
    suite = ET.fromstring(junit.render([clean])).find("testsuite")
    cases = suite.findall("testcase")
    assert [c.get("name") for c in cases] == ["deadlock", "property", "progress"]
    assert all(c.find("failure") is None for c in cases)


def test_failure_carries_message_and_trace(violating):
    suite = ET.fromstring(junit.render([violating])).find("testsuite")
    deadlock = suite.find("testcase[@name='deadlock']")
    failure = deadlock.find("failure")
    assert failure.get("message") == "Trace to DEADLOCK:"
    assert "Trace to DEADLOCK:" in failure.text and "red_visible" in failure.text
    unreachable = suite.find("testcase[@name='unreachable']")
    assert unreachable.find("failure") is None
    assert "unreachable" in unreachable.find("system-out").text


def test_strict_turns_warnings_into_failures(violating):
    suite = ET.fromstring(junit.render([violating], strict=True)).find("testsuite")
    assert suite.find("testcase[@name='unreachable']/failure") is not None
    assert suite.get("failures") == "4"


def test_file_error_is_an_error_case(bad_syntax):
    case = ET.fromstring(junit.render([bad_syntax])).find("testsuite/testcase")
    assert case.get("name") == "compile"
    assert case.find("error").get("type") == "syntax"
    assert "^^" in case.find("error").text
