"""Pygments lexer for FSP (`fsp`), built on fsmlang's own tokenizer so highlighting matches parsing.

Pygments is optional: this module is imported only by Pygments' plugin lookup or by callers that have
it installed (`pip install pygments`).
"""

from __future__ import annotations

from typing import ClassVar

from pygments.lexer import Lexer
from pygments.token import (
    Comment,
    Error,
    Keyword,
    Name,
    Number,
    Operator,
    Punctuation,
    String,
    Text,
)

from .format import tokenize

_PUNCTUATION = {"(", ")", "[", "]", "{", "}", ",", ".", ";", ":"}
# Keywords that name a special process rather than introduce a construct.
_CONSTANTS = {"STOP", "END", "ERROR"}


class FspLexer(Lexer):
    """FSP, the process notation of Magee & Kramer's LTSA (files `.fsp` and `.lts`)."""

    name = "FSP"
    aliases: ClassVar[list[str]] = ["fsp", "lts"]
    filenames: ClassVar[list[str]] = ["*.fsp", "*.lts"]
    mimetypes: ClassVar[list[str]] = ["text/x-fsp"]
    url = "https://www.doc.ic.ac.uk/ltsa/"

    def get_tokens_unprocessed(self, text: str):
        """(offset, token type, text) for every lexeme; unknown characters are Error tokens."""
        for t in tokenize(text):
            yield t.offset, _token_type(t.kind, t.text), t.text


def _token_type(kind: str, text: str):
    """The Pygments token type of one fsmlang token."""
    if kind == "ws":
        return Text.Whitespace
    if kind == "comment":
        return Comment.Multiline if text.startswith("/*") else Comment.Single
    if kind == "keyword":
        return Keyword.Constant if text in _CONSTANTS else Keyword
    if kind == "process":
        return Name.Class
    if kind == "action":
        return Name.Function
    if kind == "number":
        return Number.Integer
    if kind == "string":
        return String.Double
    if kind == "op":
        return Punctuation if text in _PUNCTUATION else Operator
    return Error
