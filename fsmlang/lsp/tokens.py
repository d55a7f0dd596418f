"""Semantic tokens: each lexeme coloured by what its name is defined as, not only by its case."""

from __future__ import annotations

from lsprotocol import types as T

from ..syntax.format import tokenize
from .index import Index
from .positions import utf16_len

TOKEN_TYPES = ["keyword", "class", "method", "variable", "enum", "type", "event", "number", "string",
               "comment", "operator", "parameter", "property", "function", "namespace"]
TOKEN_MODIFIERS = ["declaration", "readonly"]
LEGEND = T.SemanticTokensLegend(token_types=TOKEN_TYPES, token_modifiers=TOKEN_MODIFIERS)
_TYPE = {t: i for i, t in enumerate(TOKEN_TYPES)}
# definition kind -> token type of its name
_BY_KIND = {"process": "class", "property": "class", "local": "method", "composite": "namespace",
            "const": "variable", "parameter": "parameter", "range": "enum", "set": "type",
            "fluent": "property", "assertion": "function", "constraint": "function",
            "ltl_property": "class", "progress": "function", "menu": "type", "animation": "type"}
_BY_LEXEME = {"keyword": "keyword", "number": "number", "string": "string", "comment": "comment",
              "op": "operator", "action": "event", "process": "class"}


def semantic_tokens(index: Index) -> T.SemanticTokens:
    """The tokens of the whole text, LSP's relative encoding (one line per token: comments split)."""
    occ = {o.start: o for o in index.occurrences}
    data: list[int] = []
    prev_line, prev_col = 0, 0
    toks = [t for t in tokenize(index.text) if t.kind != "ws"]
    for k, t in enumerate(toks):
        kind = _BY_LEXEME.get(t.kind)
        if kind is None:
            continue
        modifiers = 0
        o = occ.get(t.offset)
        if o is not None and o.symbol is not None:
            kind = _BY_KIND.get(o.symbol.kind, "class")
            modifiers |= 1 if o.is_definition else 0
            modifiers |= 2 if o.symbol.kind in ("const", "range", "set", "parameter") else 0
        elif t.kind == "action" and _binds_index(toks, k):
            kind, modifiers = "parameter", 1
        start = t.offset
        for piece in t.text.split("\n"):
            if piece:
                line, col = index.position(start)
                col = utf16_len(index.text[index.line_starts[line]:start])
                data += [line - prev_line, col - prev_col if line == prev_line else col,
                         utf16_len(piece), _TYPE[kind], modifiers]
                prev_line, prev_col = line, col
            start += len(piece) + 1
    return T.SemanticTokens(data=data)


def _binds_index(toks, k: int) -> bool:
    """`i` in `[i:R]` or `forall[i:R]`: an index variable being bound."""
    return 0 < k < len(toks) - 1 and toks[k - 1].text == "[" and toks[k + 1].text == ":"
