"""The rule registry is the one list of codes: every code the package emits is in it, docs/rules.md is
generated from it, and every rule's example triggers that rule."""

import json
import re
from pathlib import Path

import pytest

from fsmlang.cli import main
from fsmlang.diagnostics import FsmlangError
from fsmlang.report.rules_doc import example_output, rules_markdown
from fsmlang.rules import FINDING_CODES, RULES, find_rule, normalise, rule

ROOT = Path(__file__).resolve().parents[1]

# Every way the package names a code: error("x", ...), warning("x", ...), Diagnostic("sev", "x", ...),
# fail(..., code="x"), Finding(check="x" ...) / Finding("x", ...).
_CODE_PATTERNS = [
    re.compile(r"\b(?:error|warning)\(\s*\"([A-Za-z_-]+)\""),
    re.compile(r"Diagnostic\(\s*\"(?:error|warning|note)\",\s*\"([A-Za-z_-]+)\""),
    re.compile(r"\bcode=\"([A-Za-z_-]+)\""),
    re.compile(r"Finding\(\s*(?:check=)?\"([A-Za-z_-]+)\""),
    re.compile(r"\.(?:code|check)\s*[!=]=\s*\"([A-Za-z_-]+)\""),
]


def _codes_in_source() -> dict[str, str]:
    found = {}
    for path in sorted((ROOT / "fsmlang").rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        for pattern in _CODE_PATTERNS:
            for m in pattern.finditer(text):
                line = text.count("\n", 0, m.start()) + 1
                found.setdefault(m.group(1), f"{path.relative_to(ROOT)}:{line}")
    return found


def test_every_code_the_package_emits_is_a_registered_rule_spelt_its_way():
    found = _codes_in_source()
    assert {"syntax", "undefined", "state_explosion", "deadlock", "nondeterminism"} <= set(found)
    unknown = {code: where for code, where in found.items() if code not in RULES}
    assert unknown == {}, "register these codes in fsmlang/rules.py (underscores, one spelling)"


def test_docs_rules_md_is_generated_from_the_registry():
    doc = (ROOT / "docs" / "rules.md").read_text(encoding="utf-8")
    assert doc == rules_markdown(), "regenerate: python -m fsmlang.report.rules_doc > docs/rules.md"
    for code in RULES:
        assert f"\n## {code}\n" in doc


def test_lookup_accepts_hyphens_and_case():
    assert find_rule("Releaser-Conflict") is RULES["releaser_conflict"]
    assert normalise(" State-Explosion ") == "state_explosion"
    assert find_rule("nondeterministic") is None
    with pytest.raises(KeyError):
        rule("no_such_rule")


def test_findings_come_first_and_are_the_checks():
    assert FINDING_CODES == ("deadlock", "property", "progress", "ltl", "nondeterminism",
                             "unreachable", "releaser_conflict", "synthesis")
    assert all(RULES[c].tunable for c in FINDING_CODES)


def _codes_of_check(tmp_path, capsys, args) -> set[str]:
    rc = main([*args, "--format", "json"])
    report = json.loads(capsys.readouterr().out)
    assert rc in (0, 1, 2)
    codes = set()
    for f in report["files"]:
        codes |= {d["code"] for d in f["diagnostics"]}
        codes |= {x["check"] for t in f["targets"] for x in t["findings"]}
    return codes


_SPEC_EXAMPLES = [r for r in RULES.values() if r.example and r.example_args]


@pytest.mark.parametrize("r", _SPEC_EXAMPLES, ids=[r.code for r in _SPEC_EXAMPLES])
def test_every_example_triggers_its_rule(r, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "example.fsp").write_text(r.example + "\n", encoding="utf-8")
    verb, *options = r.example_args
    if verb == "compile":
        from fsmlang import compile_controller

        with pytest.raises(FsmlangError) as e:
            compile_controller("example.fsp")
        assert r.code in {d.code for d in e.value.diagnostics}
        return
    assert r.code in _codes_of_check(tmp_path, capsys, [verb, "example.fsp", *options])
    assert example_output(r), "docs/rules.md shows what fsmlang says about the example"


def test_the_io_example_and_the_byte_level_rules(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert "io" in _codes_of_check(tmp_path, capsys, list(RULES["io"].example_args))
    (tmp_path / "bin.fsp").write_bytes(b"P = (a -> P).\x00\n")
    assert "binary" in _codes_of_check(tmp_path, capsys, ["check", "bin.fsp"])
    (tmp_path / "latin.fsp").write_bytes(b"P = (a\xe9 -> P).\n")
    assert "encoding" in _codes_of_check(tmp_path, capsys, ["check", "latin.fsp"])
    (tmp_path / "comment.fsp").write_bytes(b"// caf\xe9\nP = (a -> P).\n")
    assert "encoding" in _codes_of_check(tmp_path, capsys, ["check", "comment.fsp"])


def test_rules_verb_lists_and_explains(capsys):
    assert main(["rules"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split() == ["code", "default", "tunable", "title"]
    assert [line.split()[0] for line in lines[1:]] == list(RULES)
    assert main(["rules", "Releaser-Conflict"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("releaser_conflict: Releaser conflict\n\nfinding, warning by default, tunable.\n")
    assert "    R = (on -> W), W = (red -> R | blue -> R).\n" in out


def test_rules_verb_unknown_rule_is_a_usage_error(capsys):
    assert main(["rules", "dedlock"]) == 2
    assert capsys.readouterr().err == ("fsmlang rules: error: unknown rule 'dedlock'; did you mean "
                                       "'deadlock'? (`fsmlang rules` lists them)\n")
