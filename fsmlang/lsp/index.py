"""Where each name of a spec is defined and used, read from fmt's tokens so half-typed text works too.

The parser stops at the first syntax error, yet an editor's text is mostly half-typed: navigation,
outline and completion need the definitions of every line, broken ones included. FSP's definition
heads are lexical (`const N`, `||C =`, `P =` at nesting depth 0, `, Q[i:R] =` for a local process), so
one pass over the project's tokenizer finds them; a name at the start of a line followed by `=` ends
an unclosed definition, so one missing `)` does not hide the rest of the file.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field

from ..syntax.format import Token, tokenize

# keyword -> kind of the definition it introduces (its name follows it)
_KEYWORD_KINDS = {
    "const": "const", "range": "range", "set": "set", "fluent": "fluent", "assert": "assertion",
    "progress": "progress", "menu": "menu", "constraint": "constraint",
    "ltl_property": "ltl_property", "animation": "animation",
}
# Modifiers written before a process or composite head.
_MODIFIERS = frozenset({"property", "minimal", "deterministic", "compose"})
# Definitions a `.` at depth 0 ends; the others end where the next definition starts.
DOT_TERMINATED = frozenset({"process", "composite", "property"})
# Kinds whose definitions live inside another (scoped to it).
LOCAL_KINDS = frozenset({"local", "parameter"})
# In a temporal definition a name means a fluent or an assertion first, elsewhere anything else first.
_TEMPORAL = frozenset({"fluent", "assertion", "constraint", "ltl_property"})
_OPEN, _CLOSE = "([{", ")]}"


@dataclass(frozen=True)
class Symbol:
    """A defined name: its kind, where its name is and where its whole definition is (offsets)."""

    name: str
    kind: str
    start: int
    end: int
    def_start: int
    def_end: int
    container: str | None = None  # the enclosing definition of a local process or a parameter


@dataclass(frozen=True)
class Occurrence:
    """One use or definition of an upper-case name, with the definition it resolves to in this file."""

    name: str
    start: int
    end: int
    symbol: Symbol | None
    is_definition: bool


@dataclass(frozen=True)
class ActionUse:
    """A lower-case name (an action label part or an index variable) and the definition it is in."""

    name: str
    label: str  # the dotted label it begins, indices left out: `pick.up` for `pick[i].up`
    start: int
    end: int
    container: str | None


@dataclass
class Index:
    """Definitions, uses and actions of one text; built by `index_text`."""

    text: str
    tokens: list[Token]
    symbols: list[Symbol] = field(default_factory=list)
    occurrences: list[Occurrence] = field(default_factory=list)
    actions: list[ActionUse] = field(default_factory=list)
    line_starts: list[int] = field(default_factory=list)

    def top_level(self) -> list[Symbol]:
        """The definitions not inside another, in text order."""
        return [s for s in self.symbols if s.kind not in LOCAL_KINDS]

    def occurrence_at(self, offset: int) -> Occurrence | None:
        """The upper-case name under `offset` (or just before it: the cursor ends a word)."""
        return _at(self.occurrences, offset)

    def action_at(self, offset: int) -> ActionUse | None:
        """The lower-case name under `offset`."""
        return _at(self.actions, offset)

    def enclosing_top(self, offset: int) -> Symbol | None:
        """The top-level definition whose text holds `offset`."""
        for s in self.top_level():
            if s.def_start <= offset <= s.def_end:
                return s
        return None

    def defined(self, name: str) -> list[Symbol]:
        """The top-level definitions of `name`."""
        return [s for s in self.top_level() if s.name == name]

    def references(self, symbol: Symbol) -> list[Occurrence]:
        """Every occurrence that resolves to `symbol`, its definition included."""
        return [o for o in self.occurrences if o.symbol == symbol]

    def position(self, offset: int) -> tuple[int, int]:
        """(0-based line, 0-based character column) of an offset."""
        return _position(self.line_starts, offset)

    def offset(self, line: int, column: int) -> int:
        """The offset of a 0-based (line, character column), clamped to the text."""
        return _offset(self.text, self.line_starts, line, column)


@dataclass(frozen=True)
class Lines:
    """Where the lines of a text start: all that placing a diagnostic needs (an Index is more)."""

    text: str
    line_starts: list[int]

    def position(self, offset: int) -> tuple[int, int]:
        """(0-based line, 0-based character column) of an offset."""
        return _position(self.line_starts, offset)

    def offset(self, line: int, column: int) -> int:
        """The offset of a 0-based (line, character column), clamped to the text."""
        return _offset(self.text, self.line_starts, line, column)


def lines_of(text: str) -> Lines:
    """The line starts of `text` (a hundredth of the time of indexing it)."""
    return Lines(text, _line_starts(text))


def _position(line_starts: list[int], offset: int) -> tuple[int, int]:
    line = bisect.bisect_right(line_starts, offset) - 1
    return line, offset - line_starts[line]


def _offset(text: str, line_starts: list[int], line: int, column: int) -> int:
    if line < 0:
        return 0
    if line >= len(line_starts):
        return len(text)
    start = line_starts[line]
    end = line_starts[line + 1] - 1 if line + 1 < len(line_starts) else len(text)
    return start + max(0, min(column, end - start))


def _at(items, offset: int):
    """The item of a list sorted by start whose [start, end] holds offset."""
    starts = [it.start for it in items]
    k = bisect.bisect_right(starts, offset) - 1
    if k >= 0 and items[k].start <= offset <= items[k].end:
        return items[k]
    return None


def _line_starts(text: str) -> list[int]:
    starts = [0]
    pos = text.find("\n")
    while pos >= 0:
        starts.append(pos + 1)
        pos = text.find("\n", pos + 1)
    return starts


class _Scanner:
    """One left-to-right pass over the significant tokens; `symbols` and `uses` fill as it goes."""

    def __init__(self, tokens: list[Token]):
        self.toks = tokens
        self.symbols: list[tuple[Symbol, int]] = []  # (symbol, index of the token of its name)
        self.def_tokens: set[int] = set()  # token indices that are definition names
        self.current: dict | None = None  # the open top-level definition
        self.depth = 0
        self.line_first: set[int] = set()
        prev_line = 0
        for i, t in enumerate(tokens):
            if t.line != prev_line:
                self.line_first.add(i)
                prev_line = t.line

    def text(self, i: int) -> str:
        return self.toks[i].text if 0 <= i < len(self.toks) else ""

    def kind(self, i: int) -> str:
        return self.toks[i].kind if 0 <= i < len(self.toks) else ""

    def head_at(self, i: int) -> tuple[str, int, int] | None:
        """(kind, index of the name token, index after the head) when a definition starts at token i."""
        t = self.text(i)
        if t in _KEYWORD_KINDS and self.kind(i + 1) in ("process", "action"):
            return _KEYWORD_KINDS[t], i + 1, i + 2
        j, kind = i, "process"
        while self.text(j) in _MODIFIERS:
            if self.text(j) == "property":
                kind = "property"
            j += 1
        if self.text(j) == "||" and self.kind(j + 1) == "process":
            return ("property" if kind == "property" else "composite"), j + 1, j + 2
        if self.kind(j) == "process" and (j > i or self.text(j + 1) == "=" or self._params_head(j + 1)):
            return kind, j, j + 1
        return None

    def _params_head(self, j: int) -> bool:
        """`(N=3, M=2) =` at token j: a parameterised head, not an instance `P(2)` in a body."""
        if self.text(j) != "(" or self.text(j + 2) != "=":
            return False
        depth = 0
        while j < len(self.toks):
            depth += {"(": 1, ")": -1}.get(self.toks[j].text, 0)
            j += 1
            if depth == 0:
                return self.text(j) == "="
        return False

    def close(self, end_token: int) -> None:
        """End the open definition at the token before `end_token`."""
        cur = self.current
        if cur is None:
            return
        last = self.toks[max(cur["first"], end_token - 1)]
        cur["end"] = last.offset + len(last.text)
        self.current = None

    def open(self, kind: str, name_i: int, first_i: int, container: str | None = None) -> dict:
        tok = self.toks[name_i]
        entry = {"name": tok.text, "kind": kind, "name_i": name_i, "first": first_i,
                 "end": None, "container": container}
        self.def_tokens.add(name_i)
        return entry

    def run(self) -> list[dict]:
        """Every definition as a dict (name, kind, token indices, end offset, container)."""
        defs: list[dict] = []
        i, n = 0, len(self.toks)
        after_comma = False
        while i < n:
            t = self.toks[i]
            cur = self.current
            fresh_line = i in self.line_first and t.column == 1
            head = None
            if self.depth == 0 and not (cur and cur["kind"] in DOT_TERMINATED and after_comma):
                head = self.head_at(i)
                if head and cur and cur["kind"] == "composite" and self.text(i) == "||":
                    head = None  # `||` inside a composite's body composes, it starts nothing
            elif self.depth > 0 and fresh_line and t.text not in _CLOSE:
                head = self.head_at(i)  # an unclosed bracket ends where a new definition starts
                if head and head[0] == "process" and self.text(head[2]) != "=":
                    head = None
            if head is not None:
                self.close(i)
                self.depth = 0
                kind, name_i, after = head
                self.current = self.open(kind, name_i, i)
                defs.append(self.current)
                after_comma = False
                i = self._params(after, defs)
                continue
            if cur and cur["kind"] in DOT_TERMINATED and self.depth == 0 and after_comma:
                after_comma = False
                if t.kind == "process" and self.text(self._skip_brackets(i + 1)) == "=":
                    defs.append(self.open("local", i, i, cur["name"]))
                    i += 1
                    continue
            if t.text in _OPEN:
                self.depth += 1
            elif t.text in _CLOSE:
                self.depth = max(0, self.depth - 1)
            elif self.depth == 0 and cur is not None:
                if t.text == "." and cur["kind"] in DOT_TERMINATED:
                    self.close(i + 1)
                elif t.text == ",":
                    after_comma = True
            i += 1
        self.close(n)
        return defs

    def _skip_brackets(self, j: int) -> int:
        """The token after a run of `[...]` groups starting at j."""
        while self.text(j) == "[":
            depth = 0
            while j < len(self.toks):
                if self.text(j) == "[":
                    depth += 1
                elif self.text(j) == "]":
                    depth -= 1
                    if depth == 0:
                        break
                j += 1
            j += 1
        return j

    def _params(self, j: int, defs: list[dict]) -> int:
        """After a head: `(N=3, M=2)` parameters become symbols; returns the index past them."""
        if self.text(j) != "(" or self.current is None or self.current["kind"] not in DOT_TERMINATED:
            return j
        depth = 0
        while j < len(self.toks):
            t = self.text(j)
            if t == "(":
                depth += 1
            elif t == ")":
                depth -= 1
                if depth == 0:
                    return j + 1
            elif depth == 1 and self.kind(j) == "process" and self.text(j + 1) == "=" \
                    and self.text(j - 1) in ("(", ","):
                defs.append(self.open("parameter", j, j, self.current["name"]))
            j += 1
        return j


def index_text(text: str) -> Index:
    """The definitions, name uses and actions of `text`; any text at all gives an index."""
    import gc

    # its half a million objects hold no cycles: a collection while they grow (which walks the
    # server's other objects too, a 1 MB spec's AST) frees nothing
    collecting = gc.isenabled()
    gc.disable()
    try:
        return _index_text(text)
    finally:
        if collecting:
            gc.enable()


def _index_text(text: str) -> Index:
    """index_text's work."""
    tokens = [t for t in tokenize(text) if t.kind not in ("ws", "comment", "error")]
    scanner = _Scanner(tokens)
    defs = scanner.run()
    _close_locals(defs, tokens, text)
    symbols = []
    by_token: dict[int, Symbol] = {}
    for d in defs:
        tok = tokens[d["name_i"]]
        first = tokens[d["first"]]
        end = d["end"] if d["end"] is not None else len(text)
        sym = Symbol(d["name"], d["kind"], tok.offset, tok.offset + len(tok.text), first.offset,
                     max(end, tok.offset + len(tok.text)), d["container"])
        symbols.append(sym)
        by_token[d["name_i"]] = sym
    index = Index(text, tokens, symbols, line_starts=_line_starts(text))
    _resolve(index, scanner, by_token)
    return index


def _close_locals(defs: list[dict], tokens: list[Token], text: str) -> None:
    """A local process runs from its name to just before the next local or the end of its process."""
    parent_end = None  # the end of the process whose locals are being walked
    nxt: dict | None = None  # the next definition after k that is not a parameter (walking back)
    ends: dict[int, int | None] = {}
    for k in range(len(defs) - 1, -1, -1):
        d = defs[k]
        if d["kind"] == "local":
            end = len(text)
            if nxt is not None and nxt["kind"] == "local" and nxt["container"] == d["container"]:
                end = tokens[nxt["name_i"] - 1].offset  # the comma before the next local
            ends[k] = end
        if d["kind"] != "parameter":
            nxt = d
    for k, d in enumerate(defs):
        if d["kind"] in DOT_TERMINATED:
            parent_end = d["end"]
        elif d["kind"] == "local":
            d["end"] = min(ends[k], parent_end) if parent_end is not None else ends[k]


def _resolve(index: Index, scanner: _Scanner, by_token: dict[int, Symbol]) -> None:
    """Each upper-case name token becomes an occurrence resolved in its scope; actions are listed."""
    tops: dict[str, list[Symbol]] = {}
    for s in index.top_level():
        tops.setdefault(s.name, []).append(s)
    tops_sorted = sorted(index.top_level(), key=lambda s: s.def_start)
    starts = [s.def_start for s in tops_sorted]
    scoped: dict[tuple[str, int], dict[str, Symbol]] = {}
    for s in index.symbols:
        if s.kind in LOCAL_KINDS:
            parent = _container_of(tops_sorted, starts, s.start)
            if parent is not None:
                scoped.setdefault((parent.name, parent.def_start), {}).setdefault(s.name, s)
    toks = index.tokens
    for i, t in enumerate(toks):
        if t.kind == "process":
            if i in by_token:
                index.occurrences.append(Occurrence(t.text, t.offset, t.offset + len(t.text),
                                                    by_token[i], True))
                continue
            parent = _container_of(tops_sorted, starts, t.offset)
            local = scoped.get((parent.name, parent.def_start), {}) if parent else {}
            sym = local.get(t.text) or _prefer(tops.get(t.text, []), parent)
            index.occurrences.append(Occurrence(t.text, t.offset, t.offset + len(t.text), sym, False))
        elif t.kind == "action" and i not in by_token:
            parent = _container_of(tops_sorted, starts, t.offset)
            index.actions.append(ActionUse(t.text, _label(toks, i), t.offset, t.offset + len(t.text),
                                           parent.name if parent else None))


def _container_of(tops: list[Symbol], starts: list[int], offset: int) -> Symbol | None:
    k = bisect.bisect_right(starts, offset) - 1
    if k >= 0 and tops[k].def_start <= offset <= tops[k].def_end:
        return tops[k]
    return None


def _prefer(candidates: list[Symbol], parent: Symbol | None) -> Symbol | None:
    """Of several top-level definitions of one name, the one this context means."""
    if not candidates:
        return None
    temporal = parent is not None and parent.kind in _TEMPORAL
    for s in candidates:
        if (s.kind in _TEMPORAL) == temporal:
            return s
    return candidates[0]


def _label(toks: list[Token], i: int) -> str:
    """The dotted label that starts at action token i, its index brackets left out."""
    parts = [toks[i].text]
    j = i + 1
    while j < len(toks):
        if toks[j].text == "[":
            depth = 0
            while j < len(toks):
                depth += {"[": 1, "]": -1}.get(toks[j].text, 0)
                j += 1
                if depth == 0:
                    break
            continue
        if toks[j].text == "." and j + 1 < len(toks) and toks[j + 1].kind == "action":
            parts.append(toks[j + 1].text)
            j += 2
            continue
        break
    return ".".join(parts)
