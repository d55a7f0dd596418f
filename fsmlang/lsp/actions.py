"""Quick fixes from the diagnostics' hints: add the missing '.', take the did-you-mean, suppress a rule."""

from __future__ import annotations

import re

from lsprotocol import types as T

from .index import Index
from .positions import position

_DID_YOU_MEAN = re.compile(r"did you mean '([^']+)'\?")
_MISSING_DOT = re.compile(r"missing '\.'")
_SUPPRESSION = re.compile(r"//\s*fsmlang:\s*ignore\[([^\]]*)\]")


def _hint(d: T.Diagnostic) -> str:
    data = d.data if isinstance(d.data, dict) else {}
    return str(data.get("hint") or "") + "\n" + d.message


def code_actions(uri: str, index: Index, diagnostics: list[T.Diagnostic]) -> list[T.CodeAction]:
    """The fixes the given diagnostics allow, preferred ones first."""
    out: list[T.CodeAction] = []
    for d in diagnostics:
        code = str(d.code or "")
        if code == "syntax" and _MISSING_DOT.search(d.message):
            out.append(_fix(uri, "Add the missing '.'", d, T.Range(d.range.start, d.range.start), ".",
                            preferred=True))
        m = _DID_YOU_MEAN.search(_hint(d))
        if m:
            out.append(_fix(uri, f"Change to '{m.group(1)}'", d, d.range, m.group(1), preferred=True))
        if code and _suppressible(code):
            edit = suppression_edit(index, d.range.start.line, code)
            if edit is not None:
                out.append(_fix(uri, f"Suppress {code} on this line", d, edit.range, edit.new_text))
    return out


def _suppressible(code: str) -> bool:
    """Whether a `// fsmlang: ignore[...]` comment can silence the rule (the rule registry says:
    errors that stop the check, such as a syntax error, cannot be tuned)."""
    from ..rules import find_rule

    found = find_rule(code)
    return found is not None and found.tunable


def _fix(uri: str, title: str, d: T.Diagnostic, where: T.Range, text: str,
         preferred: bool = False) -> T.CodeAction:
    return T.CodeAction(title=title, kind=T.CodeActionKind.QuickFix, diagnostics=[d],
                        is_preferred=preferred or None,
                        edit=T.WorkspaceEdit(changes={uri: [T.TextEdit(where, text)]}))


def suppression_edit(index: Index, line: int, rule: str) -> T.TextEdit | None:
    """`// fsmlang: ignore[RULE]` at the end of the line, or RULE added to the comment already there."""
    if line >= len(index.line_starts):
        return None
    start = index.line_starts[line]
    end = index.line_starts[line + 1] - 1 if line + 1 < len(index.line_starts) else len(index.text)
    text = index.text[start:end].rstrip("\r")
    m = _SUPPRESSION.search(text)
    if m:
        rules = [r.strip() for r in m.group(1).split(",") if r.strip()]
        if rule in rules:
            return None
        new = f"{m.group(0)[:m.start(1) - m.start(0)]}{', '.join([*rules, rule])}]"
        return T.TextEdit(T.Range(position(index, start + m.start()), position(index, start + m.end())), new)
    stripped = text.rstrip()
    at = position(index, start + len(stripped))
    return T.TextEdit(T.Range(at, position(index, start + len(text))), f"  // fsmlang: ignore[{rule}]")
