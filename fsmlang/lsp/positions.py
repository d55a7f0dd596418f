"""Offsets and 1-based spans of fsmlang <-> LSP positions (0-based lines, UTF-16 code units)."""

from __future__ import annotations

from lsprotocol import types as T

from .index import Index, Lines


def utf16_len(s: str) -> int:
    """How many UTF-16 code units `s` takes (characters past U+FFFF take two)."""
    return len(s) + sum(1 for ch in s if ord(ch) > 0xFFFF) if not s.isascii() else len(s)


def _line_text(index: Index | Lines, line: int) -> str:
    starts = index.line_starts
    if line < 0 or line >= len(starts):
        return ""
    end = starts[line + 1] - 1 if line + 1 < len(starts) else len(index.text)
    return index.text[starts[line]:end]


def position(index: Index | Lines, offset: int) -> T.Position:
    """The LSP position of an offset."""
    offset = max(0, min(offset, len(index.text)))
    line, col = index.position(offset)
    return T.Position(line, utf16_len(_line_text(index, line)[:col]))


def offset(index: Index | Lines, pos: T.Position) -> int:
    """The offset of an LSP position (clamped to the text)."""
    text = _line_text(index, pos.line)
    if pos.line >= len(index.line_starts):
        return len(index.text)
    col, units = 0, 0
    while col < len(text) and units < pos.character:
        units += 2 if ord(text[col]) > 0xFFFF else 1
        col += 1
    return index.offset(pos.line, col)


def span_range(index: Index | Lines, line: int, column: int, end_line: int, end_column: int) -> T.Range:
    """The LSP range of a 1-based span (end column exclusive); an unknown span is the first line."""
    if line <= 0:
        return T.Range(T.Position(0, 0), T.Position(0, utf16_len(_line_text(index, 0))))
    start = index.offset(line - 1, column - 1)
    if end_line < line or (end_line == line and end_column <= column):
        end = start + 1 if start < len(index.text) and index.text[start] != "\n" else start
    else:
        end = index.offset(end_line - 1, end_column - 1)
    return T.Range(position(index, start), position(index, end))


def offsets_range(index: Index | Lines, start: int, end: int) -> T.Range:
    """The LSP range of [start, end) offsets."""
    return T.Range(position(index, start), position(index, end))
