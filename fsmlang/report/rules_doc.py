"""docs/rules.md from the rule registry: every rule, its default, and an example with what fsmlang says.

Each example is checked (or compiled) here, in a scratch folder, so the page shows real output and
cannot drift from the registry: `python -m fsmlang.report.rules_doc > docs/rules.md`.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from ..rules import RULES, Rule

EXAMPLE_FILE = "example.fsp"


def example_output(r: Rule) -> list[str]:
    """What fsmlang reports for the rule's example: the lines of its findings and diagnostics with the
    rule's code (empty for a prose example)."""
    if not r.example or not r.example_args:
        return []
    from ..diagnostics import FsmlangError, render

    with tempfile.TemporaryDirectory() as folder:
        old = os.getcwd()
        os.chdir(folder)
        try:
            Path(EXAMPLE_FILE).write_text(r.example + "\n", encoding="utf-8")
            verb, *options = r.example_args
            if verb == "compile":
                from ..controller import compile_controller
                from ..loading import load_lts

                try:
                    compile_controller(load_lts(EXAMPLE_FILE))
                except FsmlangError as e:
                    return [render(d, r.example + "\n") for d in e.diagnostics if d.code == r.code]
                return []
            return _check_output(r, options)
        finally:
            os.chdir(old)


def _check_output(r: Rule, options: list[str]) -> list[str]:
    """The report lines of `fsmlang check example.fsp OPTIONS` that carry the rule's code."""
    from ..check import check_paths
    from .text import diagnostic_text, finding_lines

    kwargs: dict = {}
    it = iter(options)
    for opt in it:
        if opt == "--controllers":
            kwargs["controllers"] = True
        elif opt == "--max-states":
            kwargs["max_states"] = int(next(it))
        elif opt == "--engine":
            kwargs["engine"] = next(it)
        elif opt == "--target":
            kwargs["target"] = next(it)
        elif opt == "--ignore":
            kwargs.setdefault("ignore", []).append(next(it))
    out = []
    for fr in check_paths([EXAMPLE_FILE], **kwargs):
        out += [diagnostic_text(d, fr) for d in fr.diagnostics if d.code == r.code]
        for t in fr.targets:
            out += ["\n".join(finding_lines(f)) for f in t.findings if f.check == r.code]
    return out


def rules_markdown() -> str:
    """The whole page: a table of the rules, then a section per rule with its example and output."""
    out = [
        "# Rules",
        "",
        "Every finding and diagnostic of fsmlang carries one of these codes: the JSON report's",
        "`check` (findings) and `code` (diagnostics), the SARIF `ruleId`, the JUnit failure `type`.",
        "Tunable rules can be selected off, ignored or given another severity in `[tool.fsmlang]`",
        "(`pyproject.toml`), in `fsmlang.toml`, on the command line, or for one line with a",
        "`// fsmlang: ignore[CODE]` comment; see [cli.md](cli.md#configuration). The others are",
        "faults of the input: the file cannot be checked until they are fixed.",
        "This page is generated from `fsmlang/rules.py` by running each example",
        "(`python -m fsmlang.report.rules_doc > docs/rules.md`); a test keeps the two equal.",
        "",
        "| code | title | default | tunable |",
        "| --- | --- | --- | --- |",
    ]
    out += [f"| [`{r.code}`](#{r.code}) | {r.title} | {r.severity} | {'yes' if r.tunable else 'no'} |"
            for r in RULES.values()]
    for r in RULES.values():
        out += ["", f"## {r.code}", "", f"{r.title} ({r.category}, {r.severity} by default). {r.summary}"]
        if r.example and r.example_args:
            out += ["", f"Example, `{EXAMPLE_FILE}` (`fsmlang {r.example_args[0]} {EXAMPLE_FILE}"
                    + "".join(f" {a}" for a in r.example_args[1:]) + "`):", "", "```fsp",
                    r.shown or r.example, "```"]
            said = example_output(r)
            if said:
                out += ["", "```text", *"\n".join(said).splitlines(), "```"]
        elif r.example_args:
            out += ["", f"Example: `fsmlang {' '.join(r.example_args)}`."]
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    import sys

    sys.stdout.write(rules_markdown())
