"""Re-parse only the definitions an edit touched: the parser on each definition's own text, cached.

A one-character edit in a 1 MB spec would otherwise parse the whole file again. The index splits the
text into top-level definitions (pieces). A whole-file parse fills the cache: each definition goes to
the piece its span lies in, and a definition that crosses a piece's edge means the split is not to be
trusted, so nothing is kept. Later versions parse only their new pieces, each alone but padded with
the newlines and spaces before it, so that every span is the one a whole-file parse gives; the
pieces' definitions, in order, are the file's. A new piece that does not parse alone sends the text
to the whole-file parse, so errors read exactly as `check` gives them.
"""

from __future__ import annotations

import bisect

from ..diagnostics import FsmlangError
from ..syntax import nodes as A
from .index import Index

MIN_PIECES = 8  # files of fewer definitions are parsed whole: splitting them saves nothing
_Key = tuple[str, int, int]  # (the piece's text, 0-based line, column where it starts)


class ChunkCache:
    """The parsed definitions of the pieces of one document's latest parsed version."""

    def __init__(self) -> None:
        self._parsed: dict[_Key, tuple] = {}

    def parse(self, index: Index, path: str) -> A.Spec:
        """The file's AST, as `parse(index.text, path)` gives it; raises its FspSyntaxError."""
        from ..syntax.parser import parse

        pieces = _pieces(index)
        if pieces is None:
            return parse(index.text, path)
        keys = [(index.text[a:b], *index.position(a)) for a, b in pieces]
        if sum(k in self._parsed for k in keys) * 2 >= len(keys):
            definitions: list = []
            for key in keys:
                found = self._parsed.get(key)
                if found is None:
                    found = _parse_piece(key, path)
                    if found is None:
                        break
                definitions.extend(found)
            else:
                self._parsed = {k: self._parsed.get(k) or () for k in keys}
                self._keep(keys, definitions, index, pieces)
                return A.Spec(tuple(definitions), path)
        spec = parse(index.text, path)
        self._keep(keys, list(spec.definitions), index, pieces)
        return spec

    def _keep(self, keys: list[_Key], definitions: list, index: Index,
              pieces: list[tuple[int, int]]) -> None:
        """Cache each piece's definitions, or nothing when one lies across two pieces."""
        starts = [a for a, _ in pieces]
        by_piece: list[list] = [[] for _ in pieces]
        for d in definitions:
            span = d.span
            if span.line <= 0:
                self._parsed = {}
                return
            start = index.offset(span.line - 1, span.column - 1)
            end = index.offset(span.end_line - 1, span.end_column - 1)
            k = bisect.bisect_right(starts, start) - 1
            if k < 0 or end > pieces[k][1]:
                self._parsed = {}
                return
            by_piece[k].append(d)
        self._parsed = {key: tuple(defs) for key, defs in zip(keys, by_piece)}


def _pieces(index: Index) -> list[tuple[int, int]] | None:
    """[start, end) of each top-level definition's piece (the first from offset 0), None if few."""
    starts = [s.def_start for s in index.top_level()]
    if len(starts) < MIN_PIECES:
        return None
    starts[0] = 0  # the first piece also holds what comes before the first definition
    return list(zip(starts, [*starts[1:], len(index.text)]))


def _parse_piece(key: _Key, path: str) -> tuple | None:
    """The definitions of one piece parsed alone at its place, or None when it does not parse."""
    from ..syntax.parser import parse

    text, line, col = key
    try:
        return parse("\n" * line + " " * col + text, path).definitions
    except (FsmlangError, RecursionError):
        return None
