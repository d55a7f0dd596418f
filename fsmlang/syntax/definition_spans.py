"""Spans of the analysis definitions run to their closing brackets (`progress P = {a}` keeps its `}`).

The builder runs inside the parser and never sees anonymous punctuation, so a node's span ends at its
last named token; a report that marks the whole construct needs the brackets that close it too.
"""

from __future__ import annotations

import re
from dataclasses import replace

from ..diagnostics import Span
from . import nodes as A

_CLOSERS = re.compile(r"(?:\s|//[^\n]*|/\*(?:.|\n)*?\*/)*[)}\]>]")
# The top-level definitions whose last characters are closing brackets the builder cannot see.
_KINDS = (A.ProgressDef, A.AssertDef, A.FluentDef, A.MenuDef)
# The keyword before a definition's name, which the span starts after.
_KEYWORD = re.compile(r"\b(?:progress|assert|ltl_property|constraint|fluent|menu)\s+$")


def _offsets(text: str) -> list[int]:
    """The offset of the first character of each line (index 0 is line 1)."""
    return [0, *(m.end() for m in re.finditer("\n", text))]


def closed_span(span: Span, text: str, starts: list[int]) -> Span:
    """`span` extended over the closing brackets (and blanks and comments between them) after it."""
    if span.end_line < 1 or span.end_line > len(starts):
        return span
    pos = starts[span.end_line - 1] + span.end_column - 1
    end = pos
    while (m := _CLOSERS.match(text, end)) is not None:
        end = m.end()
    line = text.count("\n", 0, end - 1) + 1 if end > pos else span.end_line
    column = end - starts[line - 1] + 1 if end > pos else span.end_column
    start = starts[span.line - 1] + span.column - 1
    kw = _KEYWORD.search(text, starts[span.line - 1], start)
    first = kw.start() - starts[span.line - 1] + 1 if kw else span.column
    return replace(span, column=first, end_line=line, end_column=column)


def close_definitions(spec: A.Spec, text: str) -> A.Spec:
    """The spec with each progress, assert, fluent and menu definition spanning its closing brackets."""
    starts = _offsets(text)
    defs = tuple(replace(d, span=closed_span(d.span, text, starts))
                 if isinstance(d, _KINDS) and d.span.line > 0 else d for d in spec.definitions)
    return replace(spec, definitions=defs)
