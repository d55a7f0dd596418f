"""The lark facade: spec text -> AST, by the fast path or lark's parser (whose errors explain.py
puts in words); the pre-parse checks; FSP's reserved words.

The one seam, as `json` has `c_make_scanner or py_make_scanner`: `accelerator()` is the compiled
LALR driver (_cparse.pyx, over lark's own tables) where it is built, and lark's parser is the
reference, the error path and the whole of the pure configuration (FSMLANG_PURE_PARSER=1, or
nothing built), which imports no compiled module.
"""

from __future__ import annotations

import os
import re
import threading
from functools import lru_cache
from importlib import resources

from ..diagnostics import FspSyntaxError, Span, error
from ..nesting import MAX_NESTING, too_deep
from . import nodes as A
from .source import line_col, strip_comments

_LOCK = threading.Lock()


@lru_cache(maxsize=1)
def _parser_and_builder():
    """The LALR parser for FSP, built once per process, with the AST builder run inside it.

    Building the AST while parsing (lark's `transformer=` for LALR) means no parse tree and no
    second pass; positions come from the tokens. cache=True keeps lark's grammar analysis in a
    temporary file keyed by the grammar's hash, so the CLI does not rebuild the LALR tables.
    """
    from lark import Lark

    from .build import AstBuilder

    builder = AstBuilder("<string>")
    text = resources.files(__package__).joinpath("fsp.lark").read_text(encoding="utf-8")
    parser = Lark(text, parser="lalr", lexer="contextual", maybe_placeholders=True, cache=True,
                  transformer=builder,
                  lexer_callbacks={"LBRACE": builder.on_brace, "RBRACE": builder.on_brace})
    return parser, builder


def grammar_parser():
    """The cached LALR parser (its output is the AST)."""
    return _parser_and_builder()[0]


def _deepest_nesting(blank: str) -> int:
    """The deepest bracket nesting of `blank` (comments blanked), a closer without an opener read as
    none, as the parser's error walk reads it: one step per bracket, the other characters dropped
    first at C speed (bytes.translate), since they are the most of any spec."""
    marks = blank.encode("utf-8", "surrogatepass").translate(None, _NOT_BRACKETS)
    depth = deepest = 0
    for b in marks:
        if b in _OPENERS:
            depth += 1
            if depth > deepest:
                deepest = depth
        elif depth:
            depth -= 1
    return deepest


def _nesting_bound(blank: str) -> int:
    """A bound of _deepest_nesting(blank) at C speed: the height of its matched bracket pairs (the
    innermost pairs removed, a pass each) plus the openers left unmatched; deepest <= bound <=
    2 * deepest, since every bracket open at a place is one of those pairs or those openers."""
    marks = blank.encode("utf-8", "surrogatepass").translate(_AS_PARENS, _NOT_BRACKETS)
    height = 0
    while b"()" in marks and height <= MAX_NESTING:
        marks = marks.replace(b"()", b"")
        height += 1
    return height + marks.count(b"(")


_OPENERS = frozenset(b"([{")
_NOT_BRACKETS = bytes(c for c in range(256) if c not in b"([{)]}")
_AS_PARENS = bytes.maketrans(b"[{]}", b"(())")


def _check_nesting(text: str, path: str, blank: str) -> None:
    """Refuse absurd nesting before parsing, so no recursion limit can be hit later (`blank`: the
    text with its comments blanked, strip_comments)."""
    if _nesting_bound(blank) <= MAX_NESTING or _deepest_nesting(blank) <= MAX_NESTING:
        return
    depth = 0  # find the first bracket past the limit, for the message
    for m in _BRACKET.finditer(blank):
        if m.group() in "([{":
            depth += 1
            if depth > MAX_NESTING:
                line, col = line_col(text, m.start())
                raise FspSyntaxError([error("nesting", too_deep("brackets"),
                                            Span(line, col, line, col + 1, path),
                                            hint="split the definition into named local processes")])
        else:
            depth = max(0, depth - 1)


_BRACKET = re.compile(r"[(\[{)\]}]")


@lru_cache(maxsize=1)
def grammar_keywords() -> frozenset[str]:
    """FSP's reserved words, read off fsp.lark's terminals (as fsp_tables.json holds them, so lark is
    not loaded): its fixed strings that look like names (`const`, `when`, `STOP`) and its
    alternations of such words (`controller | heuristic`). LTL's U, W and X are words only inside a
    formula (elsewhere they are process names), so they are left out."""
    from .tables import data

    word = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
    out: set[str] = set()
    for _regexp, _order, kind, value in data().LEXER_TERMINALS.values():
        if kind == "str" and word.fullmatch(value):
            out.add(value)
        elif kind == "re":
            alternatives = re.fullmatch(r"\(\?:([A-Za-z_|]+)\)", value)
            if alternatives and all(word.fullmatch(w) for w in alternatives.group(1).split("|")):
                out.update(alternatives.group(1).split("|"))
    return frozenset(out - {"U", "W", "X"})


def parse(text: str, path: str = "<string>") -> A.Spec:
    """Parse FSP text into an AST; raises FspSyntaxError (positioned) on the first syntax error."""
    blank = strip_comments(text)  # (once: both pre-checks read it)
    if blank.isspace() or not blank:
        raise FspSyntaxError([error("empty", "the file has no definitions", Span(1, 1, 1, 2, path),
                                    hint="a spec defines at least one process, e.g. P = (a -> P).")])
    if re.match(r"\s*des\s*\(", text):
        raise FspSyntaxError([error("syntax", "this is an Aldebaran .aut automaton (mCRL2, CADP), "
                                              "not an FSP spec", Span(1, 1, 1, 4, path),
                                    hint="`fsmlang lts FILE.aut` and `fsmlang equiv` read it; "
                                         "`fsmlang lts FILE.aut -f dot` converts it")])
    _check_nesting(text, path, blank)
    spec = fast_parse(text, path)
    if spec is None:
        spec = lark_parse(text, path)
    from .definition_spans import close_definitions

    return close_definitions(spec, text)


@lru_cache(maxsize=1)
def accelerator():
    """The compiled driver's `parse_with(builder, text)`, or None in the pure configuration: the
    module is not built, or FSMLANG_PURE_PARSER is set (read once per process)."""
    if os.environ.get("FSMLANG_PURE_PARSER"):
        return None
    try:
        from ._cparse import parse_with  # type: ignore[import-not-found]
    except ImportError:  # built without a C compiler: lark's parser alone
        return None
    return parse_with


def fast_parse(text: str, path: str) -> A.Spec | None:
    """The AST (before close_definitions) from the fast path, or None where lark's parser must
    decide (the input is not valid, lexes by context, or the pure configuration runs)."""
    import gc

    from .build import AstBuilder, BuildError
    from .scan import Unsupported

    parse_with = accelerator()
    if parse_with is None:
        return None
    builder = AstBuilder(path)
    builder.reset(path, text)
    collecting = gc.isenabled()
    gc.disable()  # the AST has no cycles: collections while it grows only cost (a third of the time)
    try:
        return parse_with(builder, text)
    except (Unsupported, BuildError):  # lark's path gives the message, at its position
        return None
    finally:
        if collecting:
            gc.enable()


def lark_parse(text: str, path: str) -> A.Spec:
    """The AST (before close_definitions) from lark's parser, or its error as an FspSyntaxError:
    the path of every input the fast one defers, and the reference the tests compare it with."""
    from lark.exceptions import LarkError, VisitError

    from .build import BuildError
    from .explain import syntax_error

    parser, builder = _parser_and_builder()
    try:
        with _LOCK:  # the builder's path is per parse
            builder.reset(path, text)
            spec = parser.parse(text)
    except BuildError as e:
        raise syntax_error(text, path, e) from None
    except VisitError as e:
        if isinstance(e.orig_exc, BuildError):
            raise syntax_error(text, path, e.orig_exc) from None
        raise
    except LarkError as e:
        raise syntax_error(text, path, e) from None
    return spec
