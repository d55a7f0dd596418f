"""The token index: every definition kind, scopes of locals and parameters, and recovery in broken text."""

from __future__ import annotations

import pytest

from fsmlang.diagnostics import FsmlangError
from fsmlang.lsp.formatting import format_edits, formatted_text
from fsmlang.lsp.index import index_text
from fsmlang.lsp.navigation import document_symbols

SPEC = """\
const N = 2
range R = 0..N
set S = {a, b}
P(M=N) = Q[0],
Q[i:R] = (when (i < M) s[i] -> Q[i+1] | reset -> P).
property SAFE = (a -> b -> SAFE).
||SYS = (p:P || SAFE).
fluent F = <a, b>
assert A = []<>F
progress G = {a}
menu U = {a}
"""


def kinds(text: str) -> list[tuple[str, str, str | None]]:
    return [(s.kind, s.name, s.container) for s in index_text(text).symbols]


def test_every_kind_of_definition_is_found():
    assert kinds(SPEC) == [
        ("const", "N", None), ("range", "R", None), ("set", "S", None), ("process", "P", None),
        ("parameter", "M", "P"), ("local", "Q", "P"), ("property", "SAFE", None),
        ("composite", "SYS", None), ("fluent", "F", None), ("assertion", "A", None),
        ("progress", "G", None), ("menu", "U", None)]


def test_names_resolve_in_their_scope():
    ix = index_text(SPEC)
    resolved = {(o.name, ix.position(o.start)[0]): o.symbol.kind for o in ix.occurrences
                if o.symbol and not o.is_definition}
    assert resolved[("M", 4)] == "parameter"  # M inside P's local Q is P's parameter
    assert resolved[("Q", 4)] == "local"
    assert resolved[("R", 4)] == "range"
    assert resolved[("SAFE", 6)] == "property"
    assert resolved[("F", 8)] == "fluent"


def test_a_local_name_of_one_process_does_not_resolve_in_another():
    ix = index_text("A = X,\nX = (a -> X).\nB = (b -> X).\n")
    [use_in_b] = [o for o in ix.occurrences if o.name == "X" and ix.position(o.start)[0] == 2]
    assert use_in_b.symbol is None


def test_a_missing_dot_or_paren_hides_no_later_definition():
    assert [n for _, n, _ in kinds("P = (a -> P)\nQ = (b -> Q).\n")] == ["P", "Q"]
    assert [n for _, n, _ in kinds("P = (a -> (b -> P\nQ = (b -> Q).\nconst K = 1\n")] == ["P", "Q", "K"]
    assert [n for _, n, _ in kinds("||C = (A || B)\nR = (r -> R).\n")] == ["C", "R"]


def test_the_outline_nests_locals_and_parameters():
    outline = document_symbols(index_text(SPEC))
    p = next(s for s in outline if s.name == "P")
    assert [c.name for c in p.children] == ["M", "Q"]
    assert (p.range.start.line, p.range.end.line) == (3, 4)


def test_format_edits_touch_only_whitespace_and_give_fmts_text():
    from fsmlang.syntax.format import format_source

    text = "P=(a->b->P).\n\n\n||S=(P||P)."
    edits = format_edits(index_text(text), "x.fsp")
    assert all(e.new_text.strip() == "" for e in edits)
    assert formatted_text(text, edits) == format_source(text)
    assert format_edits(index_text(format_source(text)), "x.fsp") == []


def test_formatting_refuses_what_fmt_refuses():
    with pytest.raises(FsmlangError):
        format_edits(index_text("P = (a -> .\n"), "x.fsp")
