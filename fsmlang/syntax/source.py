"""Spec source text: file bytes -> text (UTF-8, positioned errors for what is not), and the views of
it that the pre-parse scans and the syntax messages read (comments blanked, offsets as places)."""

from __future__ import annotations

import re
from pathlib import Path

from ..diagnostics import SourceError, Span, error, normalise_newlines, warning


def decode_source(data: bytes, path: str, warnings: list | None = None) -> str:
    """UTF-8 text from file bytes, or a SourceError naming the place of the first bad byte.

    Bytes that are not UTF-8 but stand only inside comments (LTSA reads files in the platform's
    encoding, and public specs carry such comments) are replaced by U+FFFD with a warning appended
    to `warnings`; anywhere else they are an error.
    """
    if b"\x00" in data:
        off = data.index(b"\x00")
        line = data.count(b"\n", 0, off) + 1
        col = off - (data.rfind(b"\n", 0, off) + 1) + 1
        raise SourceError([error("binary", "this is not a text file (it contains NUL bytes)",
                                 Span(line, col, line, col + 1, path))])
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        text = data.decode("utf-8", "surrogateescape")
        code = strip_comments(text)
        bad = [i for i, ch in enumerate(code) if "\udc80" <= ch <= "\udcff"]
        first = [i for i, ch in enumerate(text) if "\udc80" <= ch <= "\udcff"][0]
        line, col = line_col(text, bad[0] if bad else first)
        where = Span(line, col, line, col + 1, path)
        byte = data[e.start]
        if bad:
            raise SourceError([error("encoding", f"this file is not UTF-8 text (byte 0x{byte:02x} "
                                                 "cannot be decoded)", where,
                                     hint="save the file as UTF-8")]) from None
        text = "".join("\ufffd" if "\udc80" <= ch <= "\udcff" else ch for ch in text)
        if warnings is not None:
            warnings.append(warning("encoding", f"bytes that are not UTF-8 (first 0x{byte:02x}) "
                                                "in comments were replaced", where,
                                    hint="save the file as UTF-8"))
    return normalise_newlines(text[1:] if text.startswith("\ufeff") else text)


def read_source(path: str | Path, warnings: list | None = None) -> str:
    """The text of a spec file (UTF-8), with fsmlang's errors for unreadable, huge or non-text files."""
    from ..fileio import read_limited

    return decode_source(read_limited(path), str(path), warnings)


def line_col(text: str, offset: int) -> tuple[int, int]:
    """The 1-based line and column of `offset` in `text`."""
    line = text.count("\n", 0, offset) + 1
    return line, offset - (text.rfind("\n", 0, offset) + 1) + 1


def strip_comments(text: str) -> str:
    """The text with comments blanked out (same length, newlines kept) for the pre-parse scans."""
    def blank(m):
        found = m.group(0)
        if found[1] == "/":  # a line comment: no line break in it
            return " " * len(found)
        return re.sub(r"[^\n]", " ", found)
    return re.sub(r"//[^\n]*|/\*(?:.|\n)*?\*/", blank, text)
