"""Canonical FSP layout (`fsmlang fmt`) on a small tokenizer shared with the Pygments lexer and the
language server.

The formatter changes only the whitespace between tokens, so a formatted spec is the same token
sequence as the original and means the same thing (verified_format checks it against the parser's
AST before anything is written); comments and blank lines between definitions are kept. The layout
is a function of the tokens, comments and kept blank lines alone, which makes formatting idempotent.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass

from ..diagnostics import Diagnostic, FspSyntaxError, Span
from .parser import grammar_keywords

# FSP's reserved words, from the grammar itself (fsp.lark), so the formatter, the highlighters and
# the language server know exactly the words the parser does.
KEYWORDS = grammar_keywords()
# Keywords that start a top-level definition.
DECLARATION_KEYWORDS = frozenset(
    ["const", "range", "set", "property", "progress", "menu", "fluent", "assert", "minimal",
     "deterministic", "animation", "import", "constraint", "ltl_property", "controllerSpec",
     "controller", "heuristic"])
# Definitions ended by '.' (processes and composites); the others end where the next one starts.
_DOT_TERMINATED_STARTS = frozenset({"property", "minimal", "deterministic", "controller", "heuristic",
                                    "||"})

# Operators, longest first so that the alternation takes the longest match.
OPERATORS = ("<->", "->", "::", "..", "||", "&&", "==", "!=", "<=", ">=", "<<", ">>", "<>",
             "+", "-", "*", "/", "%", "<", ">", "=", "!", "|", "&", "^", "~", "\\", "@", "#",
             "'", "?", ":", ";", ",", ".", "(", ")", "[", "]", "{", "}", "$")

_TOKEN_RE = re.compile(
    r"(?P<ws>[ \t\r\n\f\v]+)"
    r"|(?P<line_comment>//[^\n]*)"
    r"|(?P<block_comment>/\*.*?\*/)"
    r"|(?P<unclosed_comment>/\*.*)"
    r"|(?P<string>\"(?:[^\"\\\n]|\\.)*\")"
    r"|(?P<number>\d+)"
    r"|(?P<ident>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<op>" + "|".join(re.escape(o) for o in OPERATORS) + r")"
    r"|(?P<error>.)",
    re.DOTALL,
)


@dataclass(frozen=True)
class Token:
    """One lexeme: its kind, its text and where it starts (offset, 1-based line and column).

    Kinds: `ws`, `comment`, `string`, `number`, `keyword`, `process` (upper-case identifier),
    `action` (lower-case identifier), `op`, `error` (a character FSP does not use).
    """

    kind: str
    text: str
    offset: int
    line: int
    column: int


def tokenize(text: str) -> Iterator[Token]:
    """Every lexeme of `text`, whitespace and comments included, covering the text exactly."""
    line, line_start = 1, 0
    for m in _TOKEN_RE.finditer(text):
        kind = m.lastgroup
        value = m.group()
        if kind in ("line_comment", "block_comment", "unclosed_comment"):
            kind = "comment" if kind != "unclosed_comment" else "error"
        elif kind == "ident":
            kind = ("keyword" if value in KEYWORDS
                    else "process" if value[0].isupper() else "action")
        yield Token(kind, value, m.start(), line, m.start() - line_start + 1)
        newlines = value.count("\n")
        if newlines:
            line += newlines
            line_start = m.start() + value.rindex("\n") + 1


def significant_tokens(text: str, path: str = "<string>") -> list[Token]:
    """The tokens that carry meaning (no whitespace, no comments); raises on a stray character."""
    out = []
    for t in tokenize(text):
        if t.kind == "error":
            what = "unclosed comment" if t.text.startswith("/*") else f"unexpected character {t.text!r}"
            span = Span(t.line, t.column, t.line, t.column + 1, path)
            raise FspSyntaxError([Diagnostic("error", "syntax", what, span)])
        if t.kind not in ("ws", "comment"):
            out.append(t)
    return out


@dataclass
class _Lexeme:
    """A significant token or comment, with the layout facts of the original text before it."""

    token: Token
    blank_before: bool  # a blank line separated it from what came before
    newline_before: bool  # it started a line (for comments: own-line rather than trailing)
    label_dot: bool = False  # a '.' that joins label parts (the grammar's LABEL_DOT), not an end


def _lexemes(text: str, path: str) -> list[_Lexeme]:
    """Tokens and comments in order, each with the whitespace facts in front of it."""
    out: list[_Lexeme] = []
    newlines = 1  # the start of the file counts as the start of a line
    for t in tokenize(text):
        if t.kind == "error":  # a stray character: a positioned error (as significant_tokens)
            significant_tokens(text, path)
        if t.kind == "ws":
            newlines += t.text.count("\n")
            continue
        out.append(_Lexeme(t, blank_before=newlines >= 2 and bool(out), newline_before=newlines > 0,
                           label_dot=t.text == "." and t.kind == "op"
                           and _LABEL_DOT_AFTER.match(text, t.offset + 1) is not None))
        newlines = 0
    return out


# The grammar's LABEL_DOT: a '.' followed on the same line by a name, a brace, a bracket or a quote
# joins label parts; any other '.' ends a definition. The layout keeps each dot what it was.
_LABEL_DOT_AFTER = re.compile(r"[ \t]*[A-Za-z_{\[']")

BODY_INDENT = 4  # [columns] a body or relabelling that does not fit after its head
LONG_HEAD = 24  # [columns] a choice body starts on its own line when its head is longer
RELABEL_LIST_MIN = 4  # a relabelling of this many pairs or more is written one pair a line
# The clauses of a `controllerSpec G = {...}` body: each starts its own line, BODY_INDENT in.
SPEC_CLAUSES = frozenset({"safety", "assumption", "liveness", "controllable", "marking",
                          "nonblocking"})


def _broken_groups(lexemes: list[_Lexeme]) -> set[int]:
    """Indices of the opening brackets whose contents are laid out one item a line.

    A '(' holding a '|' directly (not in a nested bracket) is a choice, one alternative a line; a
    relabelling '/{...}' of RELABEL_LIST_MIN pairs or more is one pair a line.
    """
    broken: set[int] = set()
    commas: dict[int, int] = {}
    stack: list[int] = []
    for i, lx in enumerate(lexemes):
        text = lx.token.text if lx.token.kind == "op" else ""
        if text in ("(", "[", "{"):
            stack.append(i)
            commas[i] = 0
        elif text in (")", "]", "}") and stack:
            opener = stack.pop()
            if (text == "}" and commas[opener] + 1 >= RELABEL_LIST_MIN and opener > 0
                    and lexemes[opener - 1].token.text == "/"):
                broken.add(opener)
        elif text == "|" and stack and lexemes[stack[-1]].token.text == "(":
            broken.add(stack[-1])
        elif text == "," and stack:
            commas[stack[-1]] += 1
    return broken


_OPEN = {"(", "[", "{"}
_CLOSE = {")", "]", "}"}
_TIGHT_BOTH = {".", "..", ":", "::", "\\", "@", "#", "'", "*", "/", "%"}
_SPACED = {"->", "<->", "||", "&&", "==", "!=", "<=", ">=", "<<", ">>", "=", "<", ">", "&", "^",
           "|", "+", "-"}
_PREFIX = {"!", "<>", "~", "#", "'"}


class _Writer:
    """Builds the output line by line; breaks are requested and made when the next text arrives."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        # the current line as pieces, and the column after them: appending stays O(1) however
        # long a line grows (a 100,000-step prefix is one line)
        self._parts: list[str] = []
        self._column = 0
        self.pending_break = False
        self.pending_blank = False
        self.indent = 0

    @property
    def current(self) -> str:
        """The text of the current (unfinished) line."""
        return "".join(self._parts)

    def _append(self, text: str) -> None:
        """Add `text` to the current line, keeping the column after it."""
        if not text:
            return
        self._parts.append(text)
        nl = text.rfind("\n")
        self._column = len(text) - nl - 1 if nl >= 0 else self._column + len(text)

    def _flush(self) -> None:
        """End the current line (trailing blanks dropped)."""
        self.lines.append(self.current.rstrip())
        self._parts, self._column = [], 0

    @property
    def at_line_start(self) -> bool:
        """Whether nothing is written on the current line yet."""
        return not self._parts

    @property
    def column(self) -> int:
        """0-based column where the next character would go on the current line."""
        return self._column

    def request_break(self, indent: int, blank: bool = False) -> None:
        """Make the next text start a line at `indent` (after a blank line if `blank`)."""
        self.pending_break = True
        self.pending_blank = self.pending_blank or blank
        self.indent = indent

    def ensure_break(self, indent: int) -> None:
        """Request a break at `indent` unless one is already requested (keeping its indent)."""
        if not self.pending_break:
            self.request_break(indent)

    def write(self, text: str, space: bool) -> None:
        """Append text, first making any requested break; `space` puts one blank before it."""
        if self.pending_break and not self.at_line_start:
            self._flush()
        if self.at_line_start:
            if self.pending_blank and self.lines and self.lines[-1] != "":
                self.lines.append("")
            self._append(" " * self.indent)
        elif space:
            self._append(" ")
        self.pending_break = self.pending_blank = False
        self._append(text)

    def append_trailing(self, text: str) -> None:
        """Put a trailing comment on the current line, before any requested break."""
        if self.at_line_start and self.lines:
            self.lines[-1] += " " + text
        else:
            self._append(" " + text)

    def text(self) -> str:
        """The whole output: its lines, no trailing blank line, one newline at the end."""
        if self.current.strip():
            self.lines.append(self.current.rstrip())
        while self.lines and self.lines[-1] == "":
            self.lines.pop()
        return "\n".join(self.lines) + "\n" if self.lines else ""


def _space_between(prev: Token | None, tok: Token, nxt: Token | None, in_parens: bool) -> bool:
    """Whether one space separates `prev` and `tok` on a line."""
    if prev is None:
        return False
    p, t = prev.text if prev.kind == "op" else None, tok.text if tok.kind == "op" else None
    if p in _OPEN:
        return False
    if t in _CLOSE or t in (",", ";"):
        return False
    if p == "@" and t == "=":
        return True  # an accepting state `P@ = ...`
    if p in _TIGHT_BOTH or t in _TIGHT_BOTH:
        return False
    if p in _PREFIX or (t == "~" and p == ")"):  # MTSA's `controller ||C = (ENV)~{G}.`
        return False
    if t == "=" or p == "=":
        return not in_parens
    if t in ("+", "-"):
        # arithmetic stays tight; alphabet extension '(...) + {x}' is spaced
        return t == "+" and nxt is not None and nxt.text == "{"
    if p in ("+", "-"):
        return p == "+" and t == "{"
    if t == "[":
        return prev.kind in ("keyword", "op") and p not in ("]", ")", "}") or p == ")"
    if t == "(":
        return not (prev.kind == "process" or p in ("(", "[", "!", "<>"))
    if t == "{":
        return p not in ("/", "\\", "@", ".", "+") or p == "+"
    return True


_MODIFIERS = frozenset({"property", "minimal", "deterministic", "compose", "controller", "heuristic"})


def format_source(text: str, path: str = "<string>") -> str:
    """The canonical layout of an FSP text (see the module docstring); raises on a stray character."""
    lexemes = _lexemes(text, path)
    broken = _broken_groups(lexemes)
    w = _Writer()
    # Open groups: (index of the opening lexeme, output column of the bracket, is a choice).
    groups: list[tuple[int, int, bool]] = []
    angle_depth = 0  # fluent brackets < ... >
    in_def = False  # inside a top-level definition
    dot_terminated = False  # that definition ends with '.'
    def_keyword = ""  # the keyword that started it ('' for a process or composite)
    in_head = False  # only modifiers (property, minimal, deterministic) seen so far in it
    prev: Token | None = None
    tight_next = False  # the previous token binds to the next one (a composite's '||', '<')
    after_comment = False  # an own-line comment or a '//' comment came just before
    spec_body = False  # inside the braces of a controllerSpec (its clauses), at any depth

    for i, lx in enumerate(lexemes):
        tok = lx.token
        if tok.kind == "comment":
            after_comment = _write_comment(w, lx, prev is None, groups, in_def)
            continue
        op = tok.text if tok.kind == "op" else None
        depth = len(groups) + angle_depth

        # Does this token start a new top-level definition?
        starts_def = depth == 0 and (
            not in_def
            or (tok.kind == "keyword" and tok.text in DECLARATION_KEYWORDS and not in_head)
            or (not dot_terminated and prev is not None and _ends_operand(prev, def_keyword)
                and _looks_like_definition_head(lexemes, i)))
        if starts_def:
            w.request_break(0, lx.blank_before)
            in_def, in_head = True, tok.text in _MODIFIERS or op == "||"
            def_keyword = tok.text if tok.kind == "keyword" and tok.text not in _MODIFIERS else ""
            dot_terminated = not def_keyword
            space = False
        else:
            in_parens = any(lexemes[g[0]].token.text == "(" for g in groups)
            nxt = lexemes[i + 1].token if i + 1 < len(lexemes) else None
            space = not tight_next and _space_between(prev, tok, nxt, in_parens)
            if op == "|" and groups and groups[-1][2]:
                w.request_break(groups[-1][1])
                space = False
            elif (op == "/" and not groups and dot_terminated and i + 1 < len(lexemes)
                  and i + 1 in broken):
                w.request_break(BODY_INDENT)  # a long relabelling starts its own line
                space = False
            elif def_keyword == "fluent" and op == ">" and angle_depth:
                space = False
            elif spec_body and len(groups) == 1 and (
                    tok.text in SPEC_CLAUSES or (op == "}" and prev.text != "{")):
                w.request_break(BODY_INDENT if op is None else 0)

            elif after_comment:
                w.ensure_break(_continuation_indent(groups, in_def))
        if lx.blank_before and w.pending_break:
            w.pending_blank = True
        if not space and prev is not None and not w.pending_break and _would_merge(prev, tok):
            space = True  # e.g. '.' '.' must not become '..', nor '/' '/' a comment
        w.write(tok.text, space)
        col = w.column - len(tok.text)
        after_comment = False

        # A composite's '||' binds to its name, a choice's '|' to its alternative.
        tight_next = (op == "||" and in_head) or (op == "|" and bool(groups) and groups[-1][2])
        if not starts_def:
            in_head = in_head and (tok.text in _MODIFIERS or op == "||")

        # Bracket bookkeeping ('<' and '>' are never in _OPEN or _CLOSE).
        spec_body = _track_group(groups, i, op, col, i in broken, def_keyword, spec_body)
        if def_keyword == "fluent" and op == "<":
            angle_depth += 1
            tight_next = True
        elif def_keyword == "fluent" and op == ">" and angle_depth:
            angle_depth -= 1

        in_def = _break_after(w, lexemes, i, groups, len(groups) + angle_depth, broken, in_def,
                              dot_terminated)
        prev = tok
    return w.text()


def _continuation_indent(groups: list[tuple[int, int, bool]], in_def: bool) -> int:
    """The indent of a line that continues the current one: inside the innermost open bracket, else
    the body's indent inside a definition (0 between definitions)."""
    if groups:
        return groups[-1][1] + 1
    return BODY_INDENT if in_def else 0


def _write_comment(w: _Writer, lx: _Lexeme, first: bool, groups: list[tuple[int, int, bool]],
                   in_def: bool) -> bool:
    """Write a comment on its own line (as it stood) or trailing the current one; returns whether
    the next token must start a new line (after an own-line comment or a '//' one)."""
    text = lx.token.text
    own_line = lx.newline_before or first
    if own_line:
        w.request_break(groups[-1][1] + 1 if groups else 0, lx.blank_before)
        w.write(text, False)
    else:
        w.append_trailing(text)
    after_comment = own_line or text.startswith("//")
    if after_comment:
        w.ensure_break(_continuation_indent(groups, in_def))
    return after_comment


def _track_group(groups: list[tuple[int, int, bool]], i: int, op: str | None, col: int, broken: bool,
                 def_keyword: str, spec_body: bool) -> bool:
    """Push the bracket lexeme i opens on `groups` (pop the one it closes); returns whether the
    tokens after it are inside a controllerSpec's braces."""
    if op in _OPEN:
        # a controllerSpec's body is one clause a line: its contents sit at BODY_INDENT
        opens_spec = def_keyword == "controllerSpec" and not groups
        groups.append((i, BODY_INDENT - 1, False) if opens_spec else (i, col, broken))
        return spec_body or opens_spec
    if op in _CLOSE and groups:
        groups.pop()
        return spec_body and bool(groups)
    return spec_body


def _break_after(w: _Writer, lexemes: list[_Lexeme], i: int, groups: list[tuple[int, int, bool]],
                 depth: int, broken: set[int], in_def: bool, dot_terminated: bool) -> bool:
    """Request the line break that follows lexeme i, if any (`depth`: the brackets open after it);
    returns whether its definition goes on after it."""
    lx = lexemes[i]
    op = lx.token.text if lx.token.kind == "op" else None
    if (op == "=" and not groups and dot_terminated and i + 1 in broken
            and w.column > LONG_HEAD):
        w.request_break(BODY_INDENT)  # a long head puts its choice on the next line
    if op == "," and groups and groups[-1][2]:  # a relabelling laid out one pair a line
        w.request_break(groups[-1][1] + 1)
    if depth == 0 and in_def:
        if op == "," and dot_terminated:
            w.request_break(0)
        elif op == "." and not lx.label_dot and (dot_terminated
                                                 or _next_starts_definition(lexemes, i)):
            w.request_break(0)
            return False
    return in_def


def _ends_operand(tok: Token, def_keyword: str) -> bool:
    """Whether `tok` can end an expression, so that a name after it starts something new."""
    if tok.kind in ("number", "string", "process", "action"):
        return not (def_keyword == "assert" and tok.text == "X")
    if tok.kind == "keyword":
        return tok.text in ("STOP", "END", "ERROR")
    return tok.text in (")", "]", "}", ">")


def _would_merge(prev: Token, tok: Token) -> bool:
    """Whether writing the two tokens with nothing between them would read as other tokens."""
    m = _TOKEN_RE.match(prev.text + tok.text)
    return m is None or m.end() != len(prev.text)


def _looks_like_definition_head(lexemes: list[_Lexeme], i: int) -> bool:
    """Whether lexemes[i:] read `NAME [..](..) =` or `||NAME ... =`: the head of a process.

    Reads only as far as the head can reach (no copy of the rest: linear formatting overall).
    """
    toks = (lexemes[j].token for j in range(i, len(lexemes)) if lexemes[j].token.kind != "comment")
    tok = next(toks, None)
    if tok is not None and tok.text == "||":
        tok = next(toks, None)
    if tok is None or tok.kind != "process":
        return False
    tok = next(toks, None)
    while tok is not None and tok.text in ("[", "("):
        depth = 0
        while tok is not None:
            depth += tok.text in ("[", "(", "{") and 1 or 0
            depth -= tok.text in ("]", ")", "}") and 1 or 0
            tok = next(toks, None)
            if depth == 0:
                break
    return tok is not None and tok.text == "="


def _next_starts_definition(lexemes: list[_Lexeme], i: int) -> bool:
    """Whether the lexeme after a '.' at depth 0 begins a definition (or the file ends)."""
    for j in range(i + 1, len(lexemes)):
        lx = lexemes[j]
        if lx.token.kind == "comment":
            continue
        t = lx.token
        return (t.kind == "process" or t.text == "||"
                or (t.kind == "keyword" and t.text in DECLARATION_KEYWORDS))
    return True


def same_ast(a, b) -> bool:
    """Whether two ASTs are equal, positions aside; iterative, so 100,000-element specs compare."""
    import dataclasses

    stack = [(a, b)]
    while stack:
        x, y = stack.pop()
        if type(x) is not type(y):
            return False
        if dataclasses.is_dataclass(x):
            stack.extend((getattr(x, f.name), getattr(y, f.name))
                         for f in dataclasses.fields(x) if f.compare)
        elif isinstance(x, (tuple, list)):
            if len(x) != len(y):
                return False
            stack.extend(zip(x, y))
        elif x != y:
            return False
    return True


def verified_format(text: str, path: str = "<string>") -> str:
    """The canonical layout of `text`, checked to parse to the same AST as `text` itself.

    Raises the original's FsmlangError when it does not parse (a layout cannot be checked against
    nothing), and an FspSyntaxError naming the first changed line when the layout would change the
    meaning: then nothing must be written.
    """
    from .parser import parse

    original = parse(text, path)
    formatted = format_source(text, path)
    try:
        again = parse(formatted, path)
    except FspSyntaxError as e:
        again, why = None, e.diagnostics[0].message
    if again is None or not same_ast(original, again):
        line = next((k for k, (p, q) in enumerate(zip(text.split("\n"), formatted.split("\n")), 1)
                     if p.strip() != q.strip()), 1)
        reason = why if again is None else "it parses to a different spec"
        raise FspSyntaxError([Diagnostic(
            "error", "format", f"the canonical layout would change this spec's meaning ({reason}); "
            "the file is left as it is", Span(line, 1, line, 2, path),
            "this is a bug in fsmlang's formatter; please report it with the file")])
    return formatted
