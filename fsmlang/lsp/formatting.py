"""Formatting with `fsmlang fmt`: the whitespace between tokens that changes, as minimal edits.

The layout is fmt's own, checked as fmt checks it (`verified_format`): a text fmt refuses (it does not
parse, or its layout would change its meaning) gets no edits here either.
"""

from __future__ import annotations

from lsprotocol import types as T

from ..syntax.format import tokenize, verified_format
from .index import Index, index_text
from .positions import offsets_range


def _layout(text: str) -> list[tuple[str, int, int]]:
    """(lexeme text, start, end) of every non-whitespace lexeme."""
    return [(t.text, t.offset, t.offset + len(t.text)) for t in tokenize(text) if t.kind != "ws"]


def format_edits(index: Index, path: str, start: int = 0, end: int | None = None) -> list[T.TextEdit]:
    """Edits that give fmt's layout to the whitespace runs in [start, end) (default: everywhere).

    fmt changes only whitespace between tokens, so the two texts' lexemes pair up one to one and
    each differing gap is one edit; should a future fmt change more, the edit is the whole text.
    Raises fmt's FsmlangError on text it refuses.
    """
    text = index.text
    end = len(text) if end is None else end
    formatted = verified_format(text, path)
    if formatted == text:
        return []
    old, new = _layout(text), _layout(formatted)
    if [t for t, _, _ in old] != [t for t, _, _ in new]:
        if start > 0 or end < len(text):
            return []  # a range cannot be formatted apart from the rest here
        return [T.TextEdit(offsets_range(index, 0, len(text)), formatted)]
    edits = []
    bounds_old = [0] + [e for _, _, e in old], [s for _, s, _ in old] + [len(text)]
    bounds_new = [0] + [e for _, _, e in new], [s for _, s, _ in new] + [len(formatted)]
    for (a, b), (c, d) in zip(zip(*bounds_old), zip(*bounds_new)):
        gap_old, gap_new = text[a:b], formatted[c:d]
        if gap_old != gap_new and a <= end and b >= start:  # the gap touches the range
            edits.append(T.TextEdit(offsets_range(index, a, b), gap_new))
    return edits


def formatted_text(text: str, edits: list[T.TextEdit]) -> str:
    """`text` with `edits` applied (for tests and the benchmark: what a client does)."""
    from .positions import offset

    index = index_text(text)
    spans = sorted(((offset(index, e.range.start), offset(index, e.range.end), e.new_text)
                    for e in edits), reverse=True)
    for a, b, new in spans:
        text = text[:a] + new + text[b:]
    return text
