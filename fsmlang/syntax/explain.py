"""lark's syntax errors -> fsmlang's: positioned, in words, with the likely fix.

What the parser expected is said as a person would (`'->'`, "a number", "the start of a
definition"), closers first; the commonest slips get a message of their own (a missing '.', an
unclosed comment or string, an MTSA-only construct, a suffix out of LTSA's order, a binary formula
without parentheses, a lower-case process name).
"""

from __future__ import annotations

import re

from ..diagnostics import FspSyntaxError, Span, error
from .source import line_col, strip_comments

# How a person would say the grammar's pattern terminals; a terminal that is a fixed string (a
# keyword or a symbol: `'->'`, `'..'`, `'assert'`) is said as that string, read off the grammar itself
# (`_terminal_words`), so no hand-written table can pair a name with the wrong symbol.
_WORDS = {
    "END_DOT": "'.'", "LABEL_DOT": "'.'", "UPPERID": "a name starting with an upper-case letter",
    "LOWERID": "an action label", "INT": "a number", "QUOTED": "a quoted label", "STRING": "a string",
}
# The symbols that close or continue a construct are listed first: they are the likely fix.
_FIRST = ("'->'", "'..'", "'.'", "')'", "']'", "'}'", "','", "'|'", "'='")
# Expected at the start of a definition: said as one phrase instead of a list of every keyword.
_DEFINITION_STARTS = frozenset({"CONST", "RANGE", "SET", "PROPERTY"})
_DEFINITION_WORDS = ("the start of a definition (a process name, '||', const, range, set, property, "
                     "progress, fluent, assert, ...)")

_DEF_HEAD = re.compile(
    r"(?m)^[ \t]*(?:(?:property|minimal|deterministic|compose)\s+)*(?:\|\|\s*)?([A-Z][A-Za-z0-9_]*)"
    r"(?:\s*\[[^\]\n]*\])*\s*(?:\([^)\n]*\))?\s*=")


def _definition_before(text: str, offset: int) -> str | None:
    """The name of the definition that the text at `offset` belongs to: a process's local
    definitions (`, COUNT[i:R] = ...`, after a comma) belong to the process that starts them."""
    blank = strip_comments(text)
    last = None
    for m in _DEF_HEAD.finditer(blank, 0, offset):
        j = m.start() - 1
        while j >= 0 and blank[j].isspace():  # each blank run is walked once: linear in all
            j -= 1
        if j < 0 or blank[j] != ",":
            last = m.group(1)
    return last


def _terminal_words() -> dict[str, str]:
    """Every terminal of the grammar -> its words: fixed strings quoted, patterns from _WORDS."""
    from .parser import grammar_parser

    words = {t.name: f"'{t.pattern.value}'" for t in grammar_parser().terminals
             if t.pattern.type == "str"}
    words.update(_WORDS)
    return words


def _describe_expected(expected) -> str:
    if _DEFINITION_STARTS <= set(expected):
        return "expected " + _DEFINITION_WORDS
    table = _terminal_words()
    words = sorted({table.get(t, "") for t in expected} - {""},
                   key=lambda w: (_FIRST.index(w) if w in _FIRST else len(_FIRST), w))
    if not words:
        return ""
    if len(words) > 6:
        words = words[:6] + ["..."]
    return "expected " + ", ".join(words)


def _token_text(tok) -> str:
    if tok.type == "$END":
        return "the end of the file"
    return f"'{tok}'"


def _unclosed_error(text: str, path: str, exc) -> FspSyntaxError | None:
    """The error for a block comment or string that is never closed, where `exc` stopped at its
    opening (the lexer cannot read it as a comment or string, so it sees a stray '/' or '"')."""
    tok = getattr(exc, "token", None)
    offset = getattr(exc, "pos_in_stream", None) if tok is None else getattr(tok, "start_pos", None)
    if offset is None or offset >= len(text):
        return None
    line, col = line_col(text, offset)
    if text.startswith("/*", offset) and "*/" not in text[offset + 2:]:
        return FspSyntaxError([error("syntax", "this comment is never closed: '/*' has no '*/' after it",
                                     Span(line, col, line, col + 2, path))])
    if text[offset] == '"' and '"' not in text[offset + 1:].split("\n", 1)[0]:
        return FspSyntaxError([error("syntax", "this string is not closed on its line: '\"' has no "
                                     "closing '\"'", Span(line, col, line, col + 1, path))])
    return None


def _mtsa_error(text: str, path: str, exc) -> FspSyntaxError | None:
    """The error for an MTSA-only construct where `exc` stopped (fsmlang.syntax.mtsa names it)."""
    from .mtsa import mtsa_construct

    tok = getattr(exc, "token", None)
    if tok is not None and tok.type == "$END":
        return None
    offset = getattr(exc, "pos_in_stream", None) if tok is None else getattr(tok, "start_pos", None)
    if offset is None or offset >= len(text):
        return None
    expected = set(getattr(exc, "expected", ()) or getattr(exc, "accepts", ()) or ())
    found = mtsa_construct(strip_comments(text), offset, _DEFINITION_STARTS <= expected)
    if found is None:
        return None
    line, col = line_col(text, found.start)
    end_line, end_col = line_col(text, found.end)
    return FspSyntaxError([error("syntax", found.message, Span(line, col, end_line, end_col, path),
                                 found.hint)])


def _formula_suffix_error(text: str, path: str, tok, expected: set) -> FspSyntaxError | None:
    """The error for a process suffix (`\\`, `@`, `/`) inside or after an assertion's formula, or
    a set difference where an action stands.

    LTSA reads after a formula only `+ {extra alphabet}`; a label set in a formula or in a prefix
    may be a set difference, which fsmlang reads inside braces (`{{a, b}\\{b}}`, as in sets)."""
    if tok is None or tok.type == "$END" or str(tok) not in ("\\", "@", "/"):
        return None
    offset = tok.start_pos
    in_formula = _in_assertion(text, offset)
    as_action = (not in_formula and str(tok) == "\\"
                 and "'->'" in {_terminal_words().get(t) for t in expected})
    if not (as_action or in_formula):
        return None
    line, col = line_col(text, offset)
    where = Span(line, col, line, col + 1, path)
    before = strip_comments(text)[:offset].rstrip()
    if str(tok) == "\\" and (before.endswith("}") or as_action):
        opened = _opening_brace(before) if before.endswith("}") else None
        name = re.search(r"[A-Za-z_][A-Za-z0-9_]*$", before)
        left = before[opened:] if opened is not None else name.group(0) if name else "{...}"
        after = strip_comments(text)[offset + 1:].lstrip()
        closed = _closing_brace(after) if after.startswith("{") else None
        right = after[:closed + 1] if closed is not None else "{...}"
        place = "an action" if as_action else "a formula"
        return FspSyntaxError([error("syntax", f"a set difference in {place} stands inside braces "
                                               "in fsmlang", where,
                                     f"write {{{left}\\{right}}} (LTSA also reads {left}\\{right}; "
                                     "fsmlang reads a difference inside braces, as in sets and fluents)")])
    what = {"\\": "", "@": " (an interface)", "/": " (a relabelling)"}[str(tok)]
    return FspSyntaxError([error("syntax", f"'{tok}'{what} cannot follow a formula or a name in it",
                                 where, "as in LTSA, an assertion takes only + {extra alphabet} after "
                                        "its formula; a set difference is written inside braces: "
                                        "{S\\{a}}")])


def _closing_brace(text: str) -> int | None:
    """The offset of the '}' that closes the '{' starting `text`."""
    depth = 0
    for i, ch in enumerate(text):
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
            if depth == 0:
                return i
    return None


def _opening_brace(text: str) -> int | None:
    """The offset of the '{' that the '}' ending `text` closes."""
    depth = 0
    for i in range(len(text) - 1, -1, -1):
        if text[i] == "}":
            depth += 1
        elif text[i] == "{":
            depth -= 1
            if depth == 0:
                return i
    return None


def _acceptable(exc) -> set[str]:
    """The terminals the parser could shift where `exc` stopped. lark's `expected` is the LALR
    state's lookahead set, which merges contexts (END_DOT after `a[2]` inside a choice); its
    `accepts` replays the parser on each one, so a message never asks for what cannot follow."""
    try:
        accepts = getattr(exc, "accepts", None)
    except Exception:  # the replay needs the interactive parser; without it, the state's set
        accepts = None
    return set(accepts or getattr(exc, "expected", ()) or ())


def syntax_error(text: str, path: str, exc) -> FspSyntaxError:
    """Translate a lark exception into a positioned FspSyntaxError with a message in words."""
    from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedToken

    from .build import BuildError

    if isinstance(exc, BuildError):
        span = Span(exc.line, exc.column, exc.end_line, exc.end_column, path)
        return FspSyntaxError([error("syntax", exc.message, span)])
    unclosed = _unclosed_error(text, path, exc)
    if unclosed is not None:
        return unclosed
    mtsa = _mtsa_error(text, path, exc)
    if mtsa is not None:
        return mtsa
    in_formula = _formula_suffix_error(text, path, getattr(exc, "token", None),
                                       set(getattr(exc, "expected", ()) or ()))
    if in_formula is not None:
        return in_formula
    if isinstance(exc, UnexpectedCharacters):
        line, col = exc.line, exc.column
        ch = text[exc.pos_in_stream] if exc.pos_in_stream < len(text) else "?"
        return FspSyntaxError([error("syntax", f"unexpected character '{ch}'",
                                     Span(line, col, line, col + 1, path))])
    if isinstance(exc, (UnexpectedToken, UnexpectedEOF)):
        tok = getattr(exc, "token", None)
        expected = set(getattr(exc, "expected", ()) or ())  # the state's lookaheads
        acceptable = _acceptable(exc)
        at_end = tok is None or tok.type == "$END"
        offset = len(text) if at_end else tok.start_pos
        if "END_DOT" in expected and tok is not None and tok.type == "LABEL_DOT":
            line, col = line_col(text, offset)
            before = text[:offset].rsplit("\n", 1)[-1]
            hint = ("a set is declared with one pair of braces: write set S = {{a, b}.c}"
                    if re.match(r"\s*set\b", before) else
                    "a definition ends with '.' and a line break; a '.' followed by a name joins labels")
            return FspSyntaxError([error("syntax", "a '.' that joins labels cannot follow here",
                                         Span(line, col, line, col + 1, path), hint)])
        if "END_DOT" in acceptable:
            # the definition before this token is not finished: point just after its last character
            back = len(strip_comments(text)[:offset].rstrip())
            name = _definition_before(text, back)
            line, col = line_col(text, back)
            what = f"the definition of {name}" if name else "the definition"
            found = "the end of the file" if at_end else f"'{tok}'"
            hint = None
            if not at_end and str(tok) in ("+", "/", "\\", "@", ">>", "<<"):
                line, col = line_col(text, offset)
                hint = ("a process's suffixes come in LTSA's order: + {extra alphabet}, then "
                        "/{relabelling}, then \\{hidden} or @{interface}; a composite's: "
                        "/{relabelling}, then << or >> {priority}, then \\ or @")
                return FspSyntaxError([error("syntax", f"'{tok}' is out of place at the end of {what}",
                                             Span(line, col, line, col + len(str(tok)), path), hint)])
            return FspSyntaxError([error("syntax", f"missing '.' at the end of {what} (found {found})",
                                         Span(line, col, line, col + 1, path))])
        if at_end:  # point just after the last character, so the source line can be shown
            offset = len(strip_comments(text).rstrip())
        line, col = line_col(text, offset)
        found = "end of file" if at_end else _token_text(tok)
        width = 1 if at_end else max(1, len(str(tok)))
        msg = f"unexpected {found}"
        exp = _describe_expected(expected & acceptable or acceptable)
        if exp:
            msg += f"; {exp}"
        hint = None
        if not at_end and tok.type == "LOWERID" and "UPPERID" in expected:
            name = str(tok)
            hint = (f"process names start with an upper-case letter: did you mean "
                    f"'{name[0].upper()}{name[1:]}'?")
        if not at_end and str(tok) in _LTL_BINARY and _in_assertion(text, offset) \
                or _formula_split(text, offset):
            hint = ("as in LTSA, the formula of an assertion is a unary one ([]..., <>..., !..., a "
                    "name): put a binary formula in parentheses, e.g. assert A = (p -> q)")
        return FspSyntaxError([error("syntax", msg, Span(line, col, line, col + width, path),
                                     hint)])
    return FspSyntaxError([error("syntax", str(exc).splitlines()[0], Span(1, 1, 1, 2, path))])


_LTL_BINARY = {"->", "<->", "&&", "||", "U", "W"}
_DEF_START = re.compile(r"(?m)^[ \t]*(assert|constraint|ltl_property|[A-Za-z|]+)")


_FORMULA_PIECE = re.compile(r"<->|->|&&|\|\||\b[UW]\b|[()\[\]{}]")


def _binary_at_top(text: str, offset: int) -> bool:
    """Whether the formula of the assertion being read at `offset` has a binary operator outside
    brackets before `offset` (`assert A = F || G` reads `|| G` as the start of a composite)."""
    blank = strip_comments(text)[:offset]
    starts = [m for m in _DEF_START.finditer(blank) if m.group(1) in ("assert", "constraint",
                                                                        "ltl_property")]
    if not starts:
        return False
    eq = blank.find("=", starts[-1].end())
    depth = 0
    for m in _FORMULA_PIECE.finditer(blank, eq + 1 if eq >= 0 else len(blank)):
        piece = m.group()
        if piece in "([{":
            depth += 1
        elif piece in ")]}":
            depth = max(0, depth - 1)
        elif depth == 0:
            return True
    return False


def _formula_split(text: str, offset: int) -> bool:
    """Whether the error at `offset` follows an assertion whose formula went on past a binary
    operator at its top level: `|| G` after `assert A = F` is read as a composite `||G = ...`."""
    bar = strip_comments(text).rfind("||", 0, offset)
    return any(_in_assertion(text, p) and _binary_at_top(text, p)
               for p in {offset, bar + 2} if p >= 2)


def _in_assertion(text: str, offset: int) -> bool:
    """Whether the definition being read at `offset` is an assertion (its line starts one)."""
    starts = list(_DEF_START.finditer(strip_comments(text)[:offset]))
    return bool(starts) and starts[-1].group(1) in ("assert", "constraint", "ltl_property")
