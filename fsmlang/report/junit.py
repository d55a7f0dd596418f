"""JUnit XML output of `fsmlang check`: CI systems show each target's checks as test cases.

A testsuite per file; a testcase per target and check (deadlock, property and progress always, any other
check that reported something too); a file with diagnostics has a `compile` testcase: an error when it
cannot be read or compiled, a failure for warnings under --strict, passing (notes as its output) else.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence

from ..analysis.findings import CHECKS, FileResult, Finding, TargetResult
from .text import diagnostic_text, finding_lines, is_explored

# The checks every target answers, whether or not they found anything.
BASE_CHECKS = ("deadlock", "property", "progress")


def _fails(f: Finding, strict: bool) -> bool:
    """Whether a finding fails its test case: an error, or a warning under --strict."""
    return f.severity == "error" or (strict and f.severity == "warning")


def _case(suite: ET.Element, fr: FileResult, t: TargetResult, check: str, strict: bool) -> int:
    """Add the testcase of one check on one target; returns 1 when it fails."""
    case = ET.SubElement(suite, "testcase", classname=t.name, name=check, file=fr.path, time="0")
    if t.span is not None and t.span.line > 0:
        case.set("line", str(t.span.line))
    if check in getattr(t, "not_checked", ()):
        ET.SubElement(case, "skipped", message=f"the rule {check} is not selected")
        return 0
    findings = [f for f in t.findings if f.check == check]
    failing = [f for f in findings if _fails(f, strict)]
    if failing:
        failure = ET.SubElement(case, "failure", message=failing[0].message, type=check)
        failure.text = "\n".join(line for f in failing for line in finding_lines(f))
    others = [f for f in findings if not _fails(f, strict)]
    if others:
        ET.SubElement(case, "system-out").text = "\n".join(
            line for f in others for line in finding_lines(f))
    return 1 if failing else 0


def _file_case(suite: ET.Element, fr: FileResult, strict: bool) -> tuple[int, int]:
    """The `compile` testcase of a file with diagnostics; returns (failures, errors) it adds.

    Error diagnostics make it an error (the file could not be checked); warnings fail it under
    --strict, as they fail the run; notes (and warnings without --strict) are its system-out.
    """
    case = ET.SubElement(suite, "testcase", classname=fr.path, name="compile", file=fr.path,
                         time="0")
    if fr.has_errors:
        first = next(d for d in fr.diagnostics if d.severity == "error")
        err = ET.SubElement(case, "error", message=first.message, type=first.code)
        err.text = "\n\n".join(diagnostic_text(d, fr) for d in fr.diagnostics)
        return 0, 1
    failing = [d for d in fr.diagnostics if strict and d.severity == "warning"]
    if failing:
        failure = ET.SubElement(case, "failure", message=failing[0].message, type=failing[0].code)
        failure.text = "\n\n".join(diagnostic_text(d, fr) for d in failing)
    others = [d for d in fr.diagnostics if d not in failing]
    if others:
        ET.SubElement(case, "system-out").text = "\n\n".join(diagnostic_text(d, fr) for d in others)
    return (1 if failing else 0), 0


def _suite(root: ET.Element, fr: FileResult, strict: bool) -> None:
    """Add the testsuite of one file, with its counts."""
    suite = ET.SubElement(root, "testsuite", name=fr.path, file=fr.path)
    tests = failures = errors = skipped = 0
    if fr.diagnostics:
        failures, errors = _file_case(suite, fr, strict)
        tests = 1
    for t in fr.targets:
        present = {f.check for f in t.findings}
        base = BASE_CHECKS if is_explored(t) else ()  # no passing case for a search not run
        checks = [c for c in CHECKS if c in base or c in present]
        checks += sorted(present - set(CHECKS))  # kinds a newer analysis may add
        off = tuple(getattr(t, "not_checked", ()))
        for check in checks:
            tests += 1
            skipped += check in off
            failures += _case(suite, fr, t, check, strict)
    suite.set("tests", str(tests))
    suite.set("failures", str(failures))
    suite.set("errors", str(errors))
    suite.set("skipped", str(skipped))
    suite.set("time", "0")


def junit_tree(results: Sequence[FileResult], *, strict: bool = False) -> ET.Element:
    """The `<testsuites>` element for all files."""
    root = ET.Element("testsuites", name="fsmlang check")
    for fr in results:
        _suite(root, fr, strict)
    for attr in ("tests", "failures", "errors", "skipped"):
        root.set(attr, str(sum(int(s.get(attr)) for s in root)))
    return root


def render(results: Sequence[FileResult], *, strict: bool = False) -> str:
    """The JUnit XML document, indented, with an XML declaration."""
    root = junit_tree(results, strict=strict)
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
