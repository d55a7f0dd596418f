"""The JSON report follows its schema, documented in docs/json-schema.md, in a fixed key order."""

import json
import re
from pathlib import Path

import pytest

from fsmlang.report import jsonreport

DOC = Path(__file__).resolve().parents[2] / "docs" / "json-schema.md"


def test_report_shape_and_key_order(clean, violating, bad_syntax):
    data = json.loads(jsonreport.render([clean, violating, bad_syntax]))
    assert list(data) == ["schema", "files", "summary"]
    assert data["schema"] == "fsmlang.check/1"
    assert list(data["files"][0]) == ["path", "diagnostics", "targets"]
    assert data["summary"] == {"files": 3, "targets": 2, "errors": 4, "warnings": 1, "notes": 0,
                               "failed": True}
    deadlock = data["files"][1]["targets"][0]["findings"][0]
    assert deadlock["check"] == "deadlock" and deadlock["trace"] == ["on", "red_visible"]
    assert deadlock["line"] == 2
    assert data["files"][2]["diagnostics"][0]["hint"].startswith("a process definition")


def test_output_is_deterministic(violating):
    assert jsonreport.render([violating]) == jsonreport.render([violating])


def test_strict_fails_on_warnings_only(violating):
    warn = violating.targets[0].findings[-1]
    target = violating.targets[0].__class__("W", "process", 1, 0, (warn,))
    result = violating.__class__("w.fsp", "", (), (target,))
    assert jsonreport.summary([result])["failed"] is False
    assert jsonreport.summary([result], strict=True)["failed"] is True


def test_output_validates_against_schema(clean, violating, bad_syntax):
    jsonschema = pytest.importorskip("jsonschema")
    jsonschema.Draft202012Validator.check_schema(jsonreport.SCHEMA)
    data = json.loads(jsonreport.render([clean, violating, bad_syntax]))
    jsonschema.validate(data, jsonreport.SCHEMA, cls=jsonschema.Draft202012Validator)
    data["summary"]["failed"] = "yes"
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(data, jsonreport.SCHEMA, cls=jsonschema.Draft202012Validator)


def test_documented_schema_is_the_code_schema():
    if not DOC.exists():
        pytest.fail(f"{DOC} is missing")
    blocks = re.findall(r"```json\n(.*?)```", DOC.read_text(encoding="utf-8"), re.DOTALL)
    documented = [json.loads(b) for b in blocks]
    assert jsonreport.SCHEMA in documented
