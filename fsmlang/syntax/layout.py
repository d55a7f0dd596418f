"""fmt's whole transformation of a file's bytes, in one place for `fsmlang fmt` and the studio's Format.

The layout is `verified_format`'s (checked to parse to the same AST); the file keeps its line endings
(LF, CRLF or CR) and its UTF-8 byte-order mark; bytes that are not UTF-8 are refused, never lost.
"""

from __future__ import annotations

_BOM = b"\xef\xbb\xbf"


def layout(data: bytes, path: str) -> tuple[str, str]:
    """(original text, formatted text) of a file's bytes, keeping its BOM and line endings.

    Raises FsmlangError for a file that cannot be read as FSP, does not parse, holds bytes that are
    not UTF-8 (rewriting would lose them), or whose layout would change its meaning.
    """
    from ..diagnostics import SourceError
    from .format import verified_format
    from .source import decode_source

    warnings: list = []
    text = decode_source(data, path, warnings)
    if warnings:
        d = warnings[0]
        raise SourceError([d.__class__("error", d.code, d.message + "; fmt would lose them",
                                       d.span, d.hint)])
    newline = "\r\n" if b"\r\n" in data else "\r" if b"\r" in data else "\n"
    formatted = verified_format(text, path).replace("\n", newline)
    if data.startswith(_BOM):
        formatted = "\ufeff" + formatted
    return data.decode("utf-8"), formatted
