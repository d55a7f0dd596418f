"""SARIF 2.1.0 output of `fsmlang check`, for GitHub code scanning and other SARIF viewers.

One rule per code of the rule registry (fsmlang.rules: every check and every diagnostic); a finding's
counterexample is a code flow with one location per action, so viewers can step through the trace.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from pathlib import Path

from .._version import __version__
from ..analysis.findings import CHECKS, FileResult, Finding, TargetResult
from ..diagnostics import Diagnostic, Span
from ..rules import RULES, find_rule
from .jsonreport import jsonable

SARIF_SCHEMA = "https://docs.oasis-open.org/sarif/sarif/v2.1.0/errata01/os/schemas/sarif-schema-2.1.0.json"
INFORMATION_URI = "https://github.com/fsmlang/fsmlang"

# The SARIF rules are the registry's (fsmlang.rules), in its order: a result's ruleId is the code of
# its finding or diagnostic.
_RULE_INDEX = {code: i for i, code in enumerate(RULES)}
assert set(CHECKS) <= set(RULES), "every check kind needs a rule"
_LEVEL = {"error": "error", "warning": "warning", "note": "note"}
# The finding's own subject, which tells apart findings that share a trace (two progress
# properties violated by one terminal set, two assertions failing on one prefix).
_SUBJECT_KEYS = ("property", "progress", "assertion", "action", "process")


def artifact_uri(path: str) -> str:
    """The file's URI: relative to the working directory (forward slashes) when below it."""
    p = Path(path).resolve()
    try:
        return p.relative_to(Path.cwd().resolve()).as_posix()
    except ValueError:
        return p.as_uri()


def _artifact_location(uri: str) -> dict:
    """An artifactLocation; relative URIs are anchored at %SRCROOT% (the working directory)."""
    if uri.startswith("file:"):
        return {"uri": uri}
    return {"uri": uri, "uriBaseId": "%SRCROOT%"}


def _region(span: Span | None) -> dict | None:
    """A SARIF region for a known span (SARIF lines and columns are 1-based, end column exclusive)."""
    if span is None or span.line < 1:
        return None
    region = {"startLine": span.line, "startColumn": max(1, span.column)}
    if span.end_line >= span.line:
        region["endLine"] = span.end_line
        end_col = span.end_column if span.end_column > 0 else region["startColumn"] + 1
        if span.end_line == span.line:
            end_col = max(end_col, region["startColumn"] + 1)
        region["endColumn"] = end_col
    return region


def _location(uri: str, span: Span | None, message: str | None = None) -> dict:
    """A SARIF location in the spec file, with a region when the span is known."""
    physical: dict = {"artifactLocation": _artifact_location(uri)}
    region = _region(span)
    if region:
        physical["region"] = region
    loc: dict = {"physicalLocation": physical}
    if message:
        loc["message"] = {"text": message}
    return loc


def finding_subject(f: Finding) -> str:
    """What the finding is about beyond its trace: the property, progress property or assertion
    violated, the action of a nondeterministic choice, the process of a releaser conflict."""
    return "\x1f".join(f"{k}={f.details[k]}" for k in _SUBJECT_KEYS if k in f.details)


def fingerprint(uri: str, target: str, f: Finding) -> str:
    """A stable identity of a finding across runs: hash of the file's artifact URI (so `specs/a.fsp`
    and its absolute path agree), target, check, subject, state and trace (not the message, so
    rewording a message keeps the alert)."""
    key = "\x1f".join([uri, target, f.check, finding_subject(f), f.state or "",
                       *f.trace, "\x1e", *f.cycle])
    return hashlib.sha256(key.encode("utf-8")).hexdigest()[:32]


def _code_flow(uri: str, span: Span | None, f: Finding) -> dict:
    """The counterexample as one thread flow: each trace action, then each cycle action, each at the
    place its action is written (the finding's own place when the check could not follow the step)."""
    steps = [(a, a) for a in f.trace] + [(a, f"{a} (cycle)") for a in f.cycle]
    places = [s.span for s in f.steps] if len(f.steps) == len(steps) else [None] * len(steps)
    states = [s.state for s in f.steps] if len(f.steps) == len(steps) else [None] * len(steps)
    locations = []
    for i, ((action, text), place, state) in enumerate(zip(steps, places, states)):
        props: dict = {"action": action}
        if state is not None:
            props["state"] = state
        where = place if place is not None and place.line > 0 else span
        locations.append({"location": _location(uri, where, text), "executionOrder": i + 1,
                          "properties": props})
    return {
        "message": {"text": f"Counterexample for {f.check}"},
        "threadFlows": [{"locations": locations}],
    }


def _finding_result(fr: FileResult, t: TargetResult, f: Finding, uri: str) -> dict:
    """A SARIF result for a finding, located at its own span or, failing that, its target's."""
    span = f.span if f.span and f.span.line > 0 else t.span
    text = f"{t.name}: {f.message}"
    if f.trace:  # LTSA's headings ("Trace to DEADLOCK:") already announce the trace
        text += (" " if f.message.endswith(":") else " Trace: ") + " -> ".join(f.trace)
    if f.cycle:
        text += " Cycle: " + " -> ".join(f.cycle)
    result = {
        "ruleId": f.check,
        "ruleIndex": _RULE_INDEX[f.check],
        "level": _LEVEL.get(f.severity, "warning"),
        "message": {"text": text},
        "locations": [_location(uri, span)],
        "partialFingerprints": {"fsmlangFinding/v1": fingerprint(uri, t.name, f)},
        "properties": {"target": t.name, "targetKind": t.kind, "state": f.state,
                       "trace": list(f.trace), "cycle": list(f.cycle)},
    }
    related = [(text, where) for text, where in f.related if where is not None and where.line > 0]
    if related:
        result["relatedLocations"] = [dict(_location(uri, where, text), id=i + 1)
                                      for i, (text, where) in enumerate(related)]
    if f.details:
        result["properties"]["details"] = json.loads(json.dumps(f.details, default=jsonable))
    if f.trace or f.cycle:
        result["codeFlows"] = [_code_flow(uri, span, f)]
    return result


def diagnostic_rule(d: Diagnostic) -> str:
    """The SARIF rule of a diagnostic: its code's rule in the registry (`semantic` for a code the
    registry lacks, which tests/test_rules.py keeps from happening)."""
    found = find_rule(d.code)
    return found.code if found is not None else "semantic"


def _diagnostic_result(fr: FileResult, d: Diagnostic, uri: str) -> dict:
    """A SARIF result for a diagnostic about the spec text."""
    rule = diagnostic_rule(d)
    text = d.message + (f" ({d.hint})" if d.hint else "")
    key = f"{uri}\x1f{rule}\x1f{d.code}\x1f{d.message}"
    return {
        "ruleId": rule,
        "ruleIndex": _RULE_INDEX[rule],
        "level": _LEVEL.get(d.severity, "error"),
        "message": {"text": text},
        "locations": [_location(uri, d.span)],
        "partialFingerprints": {
            "fsmlangDiagnostic/v1": hashlib.sha256(key.encode("utf-8")).hexdigest()[:32]},
        "properties": {"code": d.code},
    }


def sarif_log(results: Sequence[FileResult], *, strict: bool = False) -> dict:
    """The SARIF log as a dict: one run of fsmlang over every file.

    With `strict`, warnings are reported at level error, as they fail the run.
    """
    sarif_results: list[dict] = []
    artifacts: list[dict] = []
    for fr in results:
        uri = artifact_uri(fr.path)
        artifacts.append({"location": _artifact_location(uri),
                          "roles": ["analysisTarget"], "sourceLanguage": "fsp"})
        sarif_results += [_diagnostic_result(fr, d, uri) for d in fr.diagnostics]
        for t in fr.targets:
            sarif_results += [_finding_result(fr, t, f, uri) for f in t.findings]
    if strict:
        for r in sarif_results:
            if r["level"] == "warning":
                r["level"] = "error"
    rules = [{
        "id": r.code,
        "name": r.title.title().replace(" ", "").replace("-", ""),
        "shortDescription": {"text": r.title},
        "fullDescription": {"text": r.summary},
        "defaultConfiguration": {"level": r.severity},
        "helpUri": f"{INFORMATION_URI}/blob/main/docs/rules.md#{r.code}",
        "properties": {"category": r.category, "tunable": r.tunable},
    } for r in RULES.values()]
    return {
        "$schema": SARIF_SCHEMA,
        "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {"name": "fsmlang", "version": __version__,
                                "informationUri": INFORMATION_URI, "rules": rules}},
            "originalUriBaseIds": {"%SRCROOT%": {"uri": Path.cwd().resolve().as_uri() + "/"}},
            "artifacts": artifacts,
            "columnKind": "unicodeCodePoints",
            "results": sarif_results,
        }],
    }


def render(results: Sequence[FileResult], *, strict: bool = False) -> str:
    """The SARIF log as indented JSON text ending in a newline."""
    return json.dumps(sarif_log(results, strict=strict), indent=2, ensure_ascii=False) + "\n"

