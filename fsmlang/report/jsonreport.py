"""The `fsmlang.check/1` JSON report: the machine-readable form of `fsmlang check`, stable key order."""

from __future__ import annotations

import re
from collections.abc import Sequence

from ..analysis.findings import FileResult, TargetResult
from ..rules import FINDING_CODES, RULES

SCHEMA_ID = "fsmlang.check/1"

# The JSON Schema (draft 2020-12) of the report; docs/json-schema.md shows this same document and a
# test keeps the two equal.
SCHEMA: dict = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "$id": "https://fsmlang.invalid/schemas/fsmlang.check-1.json",
    "title": "fsmlang check report",
    "type": "object",
    "required": ["schema", "files", "summary"],
    "additionalProperties": False,
    "properties": {
        "schema": {"const": SCHEMA_ID},
        "files": {"type": "array", "items": {"$ref": "#/$defs/file"}},
        "summary": {"$ref": "#/$defs/summary"},
    },
    "$defs": {
        "position": {"type": ["integer", "null"], "minimum": 0},
        "file": {
            "type": "object",
            "required": ["path", "diagnostics", "targets"],
            "additionalProperties": False,
            "properties": {
                "path": {"type": "string"},
                "diagnostics": {"type": "array", "items": {"$ref": "#/$defs/diagnostic"}},
                "targets": {"type": "array", "items": {"$ref": "#/$defs/target"}},
            },
        },
        "diagnostic": {
            "type": "object",
            "required": ["severity", "code", "message", "line", "column", "end_line", "end_column"],
            "additionalProperties": False,
            "properties": {
                "severity": {"enum": ["error", "warning", "note"]},
                "code": {"enum": list(RULES)},
                "message": {"type": "string"},
                "line": {"type": "integer", "minimum": 0},
                "column": {"type": "integer", "minimum": 0},
                "end_line": {"type": "integer", "minimum": 0},
                "end_column": {"type": "integer", "minimum": 0},
                "hint": {"type": "string"},
            },
        },
        "target": {
            "type": "object",
            "required": ["name", "kind", "states", "transitions", "findings", "properties",
                         "not_checked"],
            "additionalProperties": False,
            "properties": {
                "name": {"type": "string"},
                "kind": {"enum": ["process", "composite", "property", "controller"]},
                "states": {"type": "integer", "minimum": 0},
                "transitions": {"type": "integer", "minimum": 0},
                "findings": {"type": "array", "items": {"$ref": "#/$defs/finding"}},
                "properties": {"type": "array", "items": {"$ref": "#/$defs/property"}},
                "not_checked": {"type": "array", "items": {"enum": list(FINDING_CODES)}},
            },
        },
        "property": {
            "type": "object",
            "required": ["name", "kind", "verdict", "line"],
            "additionalProperties": False,
            "properties": {
                "name": {"type": "string"},
                "kind": {"enum": ["safety", "progress", "assert"]},
                "verdict": {"enum": ["holds", "violated", "not_checked"]},
                "line": {"$ref": "#/$defs/position"},
                "note": {"type": "string"},
            },
        },
        "finding": {
            "type": "object",
            "required": ["check", "severity", "message", "trace", "cycle", "state", "line",
                         "column"],
            "additionalProperties": False,
            "properties": {
                "check": {"enum": list(FINDING_CODES)},
                "severity": {"enum": ["error", "warning", "note"]},
                "message": {"type": "string"},
                "trace": {"type": "array", "items": {"type": "string"}},
                "cycle": {"type": "array", "items": {"type": "string"}},
                "state": {"type": ["string", "null"]},
                "line": {"$ref": "#/$defs/position"},
                "column": {"$ref": "#/$defs/position"},
                "details": {"type": "object"},
                "steps": {"type": "array", "items": {"$ref": "#/$defs/step"}},
            },
        },
        "step": {
            "type": "object",
            "required": ["action", "state", "line", "column"],
            "additionalProperties": False,
            "properties": {
                "action": {"type": "string"},
                "state": {"type": "string"},
                "line": {"$ref": "#/$defs/position"},
                "column": {"$ref": "#/$defs/position"},
            },
        },
        "summary": {
            "type": "object",
            "required": ["files", "targets", "errors", "warnings", "failed"],
            "additionalProperties": False,
            "properties": {
                "files": {"type": "integer", "minimum": 0},
                "targets": {"type": "integer", "minimum": 0},
                "errors": {"type": "integer", "minimum": 0},
                "warnings": {"type": "integer", "minimum": 0},
                "notes": {"type": "integer", "minimum": 0},
                "failed": {"type": "boolean"},
            },
        },
    },
}


SEARCHES = ("deadlock", "property", "progress")  # the searches a target's report says were not run


def searches_not_run(t: TargetResult) -> list[str]:
    """The searches (deadlock, property, progress) left out by rule selection: the text report says
    them in one note, which the summary counts."""
    return [c for c in getattr(t, "not_checked", ()) if c in SEARCHES]


def assertion_notes(t: TargetResult) -> int:
    """How many asserts the report gives a note: not checked, or violated with a note."""
    return sum(1 for v in getattr(t, "properties", ()) if v.kind == "assert" and
               (v.verdict == "not_checked" or (v.verdict == "violated" and v.note)))


def summary(results: Sequence[FileResult], *, strict: bool = False) -> dict:
    """Counts over all files: errors, warnings and notes count findings and diagnostics alike, and
    notes also the text report's notes that are no finding (searches not run, asserts unchecked).

    `failed` is what the exit code follows (`fsmlang.check.exit_code` is non-zero exactly then): an
    error anywhere, or a warning when `strict`. Notes (e.g. which engine answered) never fail.
    """
    counts = {"error": 0, "warning": 0, "note": 0}
    targets = 0
    for fr in results:
        # a process listed only for its static findings is not a target (it is marked so)
        targets += sum(1 for t in fr.targets if getattr(t, "explored", True))
        for severity in [d.severity for d in fr.diagnostics] + \
                [f.severity for t in fr.targets for f in t.findings]:
            counts[severity] = counts.get(severity, 0) + 1
        # the notes the text report prints that are no finding: searches not run, asserts unchecked
        counts["note"] += sum(bool(searches_not_run(t)) + assertion_notes(t) for t in fr.targets)
    return {
        "files": len(results),
        "targets": targets,
        "errors": counts["error"],
        "warnings": counts["warning"],
        "notes": counts["note"],
        "failed": counts["error"] > 0 or (strict and counts["warning"] > 0),
    }


def report(results: Sequence[FileResult], *, strict: bool = False) -> dict:
    """The report as a JSON-ready dict, keys in the documented order."""
    return {
        "schema": SCHEMA_ID,
        "files": [
            {
                "path": fr.path,
                "diagnostics": [d.to_json() for d in fr.diagnostics],
                "targets": [t.to_json() for t in fr.targets],
            }
            for fr in results
        ],
        "summary": summary(results, strict=strict),
    }


def jsonable(value: object) -> object:
    """Finding details may hold sets or spans: sets become sorted lists, anything else its text."""
    if isinstance(value, (set, frozenset)):
        return sorted(value, key=str)
    return str(value)


def render(results: Sequence[FileResult], *, strict: bool = False) -> str:
    """The report as indented JSON text ending in a newline."""
    import json  # the text report reads summary() only

    text = json.dumps(report(results, strict=strict), indent=2, ensure_ascii=False,
                      default=jsonable) + "\n"
    # a lone surrogate (an undecodable byte of a path) is not UTF-8: it becomes U+FFFD
    return re.sub("[\ud800-\udfff]", "\ufffd", text)
