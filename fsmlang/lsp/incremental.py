"""Re-parse only the definitions an edit touched: the parser on each definition's own text, cached.

A one-character edit in a 1 MB spec would otherwise parse the whole file again. A parsed version is
split into pieces, one per top-level definition, where the parser's definitions say they are: a
piece runs from just after the closing brackets and `.` of the definition before it (blanks and
comments after those belong to the next piece; the first piece starts at 0, the last ends with the
text). The next version keeps the pieces before and after the edit (those after it shifted) and
makes one piece of the edited ones and their neighbours; only that piece is parsed, alone but padded
with the newlines and spaces before it, so that every span is the one a whole-file parse gives;
the pieces' definitions, in order, are the file's. A piece that does not parse alone sends the text
to the whole-file parse, so errors read exactly as `check` gives them. No index of the text is made
(that is four times the parse): the pieces come from the definitions' spans.
"""

from __future__ import annotations

import bisect

from ..diagnostics import FsmlangError
from ..syntax import nodes as A
from ..syntax.format import tokenize
from .index import Lines

MIN_PIECES = 8  # files of fewer definitions are parsed whole: splitting them saves nothing
_Key = tuple[str, int, int]  # (the piece's text, 0-based line, column where it starts)
_ENDS = frozenset(").]}>")  # the tokens that end a definition after its span (and `.`)


class ChunkCache:
    """The parsed definitions of the pieces of one document's latest parsed version."""

    def __init__(self) -> None:
        self._parsed: dict[_Key, tuple] = {}
        self._text: str | None = None  # the latest version parsed (or tried)
        self._pieces: list[tuple[int, int]] | None = None  # its pieces, [start, end) offsets

    def parse(self, lines: Lines, path: str) -> A.Spec:
        """The file's AST, as `parse(lines.text, path)` gives it; raises its FspSyntaxError."""
        text = lines.text
        pieces = self._split(text)
        self._text, self._pieces = text, pieces
        if pieces is None:
            return self._whole(lines, path)
        keys = [(text[a:b], *lines.position(a)) for a, b in pieces]
        if sum(k in self._parsed for k in keys) * 2 < len(keys):
            return self._whole(lines, path)
        definitions: list = []
        for key in keys:
            found = self._parsed.get(key)
            if found is None:
                found = _parse_piece(key, path)
                if found is None:
                    return self._whole(lines, path)
            definitions.extend(found)
        return A.Spec(self._keep(definitions, lines), path)

    def _whole(self, lines: Lines, path: str) -> A.Spec:
        """The whole-file parse, its definitions kept by piece for the next version."""
        from ..syntax.parser import parse

        spec = parse(lines.text, path)
        return A.Spec(self._keep(list(spec.definitions), lines), path)

    def _keep(self, definitions: list, lines: Lines) -> tuple:
        """Cache each definition under its piece (nothing when the spans do not split the text);
        returns the definitions, each that was cached before as the object it was (lsp.compiled
        knows an unchanged definition by its identity)."""
        pieces = _pieces_of(definitions, lines)
        self._pieces = pieces
        if pieces is None:
            self._parsed = {}
            return tuple(definitions)
        text, before = lines.text, self._parsed
        keys = [(text[a:b], *lines.position(a)) for a, b in pieces]
        self._parsed = {k: before.get(k) or (d,) for k, d in zip(keys, definitions)}
        return tuple(self._parsed[k][0] for k in keys)

    def _split(self, text: str) -> list[tuple[int, int]] | None:
        """The pieces of `text`: the last version's, with those an edit touched made one."""
        old, pieces = self._text, self._pieces
        if old is None or pieces is None:
            return None
        if old == text:
            return pieces
        p = _common_prefix(old, text)
        s = _common_suffix(old, text, min(len(old), len(text)) - p)
        delta = len(text) - len(old)
        starts = [a for a, _ in pieces]
        first = max(0, bisect.bisect_right(starts, p) - 1 - 1)  # (and the one before: a `.` ends it)
        last = min(len(pieces) - 1, bisect.bisect_right(starts, max(p, len(old) - s - 1)) - 1 + 1)
        region = (pieces[first][0], pieces[last][1] + delta)
        after = [(a + delta, b + delta) for a, b in pieces[last + 1:]]
        return [*pieces[:first], region, *after]


def _common_prefix(a: str, b: str) -> int:
    """The length of the longest common prefix of a and b (a binary search of slice compares)."""
    lo, hi = 0, min(len(a), len(b))
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if a[:mid] == b[:mid]:
            lo = mid
        else:
            hi = mid - 1
    return lo


def _common_suffix(a: str, b: str, most: int) -> int:
    """The length of the longest common suffix of a and b, at most `most`."""
    lo, hi = 0, max(0, most)
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if a[len(a) - mid:] == b[len(b) - mid:]:
            lo = mid
        else:
            hi = mid - 1
    return lo


def _pieces_of(definitions: list, lines: Lines) -> list[tuple[int, int]] | None:
    """[start, end) of each definition's piece (the first from 0, the last to the end), or None
    when there are few, or their spans are unknown or out of order."""
    if len(definitions) < MIN_PIECES:
        return None
    text = lines.text
    spans = []
    for d in definitions:
        span = d.span
        if span.line <= 0 or span.end_line <= 0:
            return None
        spans.append((lines.offset(span.line - 1, span.column - 1),
                      lines.offset(span.end_line - 1, span.end_column - 1)))
    cuts = [0]
    for (_, end), (start, _) in zip(spans, spans[1:]):
        if not cuts[-1] <= end <= start:
            return None
        cuts.append(end + _closed(text[end:start]))
    return list(zip(cuts, [*cuts[1:], len(text)]))


def _closed(gap: str) -> int:
    """Where in the text between two definitions the first one's brackets and `.` end."""
    if "/" not in gap and '"' not in gap:  # (no comment: the common case, without the tokenizer)
        return max(gap.rfind(c) for c in _ENDS) + 1
    cut = 0
    for t in tokenize(gap):
        if t.kind == "op" and t.text in _ENDS:
            cut = t.offset + 1
    return cut


def _parse_piece(key: _Key, path: str) -> tuple | None:
    """The definitions of one piece parsed alone at its place, or None when it does not parse."""
    from ..syntax.parser import parse

    text, line, col = key
    try:
        return parse("\n" * line + " " * col + text, path).definitions
    except (FsmlangError, RecursionError):
        return None
