"""fsp.lark's LALR tables and lexer, read from fsp_tables.json when a parse first needs them, in the
forms the compiled driver (_cparse.pyx) reads: dense arrays, per-rule callbacks, the token class.

The data file is written by `python -m fsmlang.syntax.gentables` from lark's serialised parser
(a test fails while it is stale), so fsp.lark stays the one source of the grammar.
"""

from __future__ import annotations

import json
from array import array
from functools import lru_cache
from pathlib import Path
from types import SimpleNamespace

# An error entry of the dense action table: no state or rule has this number.
ERROR_ACTION = 1 << 30


class Token(str):
    """A token: its text, with lark's Token fields (terminal name, offsets, 1-based line and column)."""

    __slots__ = ("type", "start_pos", "end_pos", "line", "column", "end_line", "end_column")


@lru_cache(maxsize=1)
def data() -> SimpleNamespace:
    """The generated tables (names as gentables writes them), with JSON's string keys and lists
    turned back into the state numbers and tuples they stand for."""
    raw = json.loads(Path(__file__).with_name("fsp_tables.json").read_text(encoding="utf-8"))
    t = SimpleNamespace(**raw)
    t.ACTIONS = [{int(k): v for k, v in acts.items()} for acts in t.ACTIONS]
    t.GOTOS = [{int(k): v for k, v in gos.items()} for gos in t.GOTOS]
    t.CHILD_PLANS = [None if p is None else (None if p[0] is None else tuple(p[0]), p[1])
                     for p in t.CHILD_PLANS]
    return t


@lru_cache(maxsize=1)
def prepared() -> tuple:
    """(lexers per character, keyword ids per retyped terminal id, kind per terminal id, the end's
    id, the dense tables, the scan plans). The lexer of a character code (128: any other
    character) is filled on first use by scan.character_lexer."""
    from .scan import scan_plans

    T = data()
    tid = {name: i for i, name in enumerate(T.TERMINALS)}
    keywords = [None] * len(T.TERMINALS)
    for r, words in T.KEYWORDS.items():
        keywords[tid[r]] = {w: tid[k] for w, k in words.items()}
    # per terminal id: 0 kept out of the AST, 1 kept, 2 kept and passed to on_brace, 3 ignored,
    # 4 ignored and may hold line breaks
    kind = [0] * len(T.TERMINALS)
    for names, k in ((T.KEPT, 1), (T.CALLBACK_TERMINALS, 2), (T.IGNORE, 3), (T.NEWLINE_TYPES, 4)):
        for n in names:
            kind[tid[n]] = k if k != 4 or n in T.IGNORE else kind[tid[n]]
    return [None] * 129, keywords, kind, tid["$END"], _dense(T), scan_plans()


def _dense(T) -> tuple:
    """(actions, gotos, lhs, size): the LALR tables as flat arrays of C ints, entry
    [state * width + symbol] (ERROR_ACTION where the table has none), and per rule its left side
    and length."""
    nt, nn = len(T.TERMINALS), len(T.NONTERMINALS)
    actions = array("i", [ERROR_ACTION]) * (len(T.ACTIONS) * nt)
    for state, acts in enumerate(T.ACTIONS):
        for t, act in acts.items():
            actions[state * nt + t] = act
    gotos = array("i", [ERROR_ACTION]) * (len(T.GOTOS) * nn)
    for state, gos in enumerate(T.GOTOS):
        for n, to in gos.items():
            gotos[state * nn + n] = to
    return (actions, gotos, array("i", [lhs for lhs, _size, _name in T.RULES]),
            array("i", [size for _lhs, size, _name in T.RULES]))


def callbacks(builder) -> list:
    """Per rule: None for a unit rule, else (its callback, the builder's method, or None for an
    inlined rule (`_definition`, `x*`), whose value is the list of children its parent splices
    in; its child plan's ops; whether a lone child is its value)."""
    T = data()
    return [None if plan is None else (getattr(builder, name) if name else None, *plan)
            for plan, (_lhs, _size, name) in zip(T.CHILD_PLANS, T.RULES)]
