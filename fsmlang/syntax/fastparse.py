"""FSP text -> AST without lark at run time: lark's own LALR tables and lexer (fsp_tables.py).

The result is the lark path's, node for node and span for span, because every piece is lark's:
 * the tokens: those of lark's contextual lexer, read as scan.py reads them (the root lexer's
   token at each place, read again by the parser state's own lexer where the state lexes by
   context);
 * the parse: lark's LALR table, states and rules renumbered canonically (dense arrays here);
 * the children each callback receives: lark's child filter of each rule, as data (CHILD_PLANS:
   anonymous tokens left out, `_rules` inlined, None for an absent `[optional]`, `?rule` of one
   child is that child);
 * the callbacks: the AstBuilder that lark's path uses (through `AstBuilder.callback`, which gives
   a NODE_RULES rule's node maker where it is compiled: the node its method makes), with the brace
   callback at the same point of the token stream (lark lexes one token ahead of the parser, as
   this does).
Any error (a syntax error, a character no terminal matches, a shape error of the builder) raises
Unsupported or BuildError, and the caller parses again with lark, so every message and position
stays lark's.
This module is the parser and its reference; _cparse.pyx is its compiled accelerator (the same
tables and steps, tokens and nodes made in C), which runs where it is built (compiled.py), and a
test compares the two on every shipped spec, the corpus and generated specs.
"""

from __future__ import annotations

from array import array
from functools import lru_cache

from . import fsp_tables as T
from .scan import SCAN_REGEX, TID_BASE, Unsupported, character_lexer, relex, scan, scan_plans


class Token(str):
    """A token: its text, with lark's Token fields (terminal name, offsets, 1-based line and column)."""

    __slots__ = ("type", "start_pos", "end_pos", "line", "column", "end_line", "end_column")


def _plain_token(cls: type, value: str, kind: str, start_pos: int, end_pos: int, line: int,
                 column: int, end_line: int, end_column: int) -> Token:
    """A token as _cnew.token makes it (the compiled one stores the slots from C)."""
    tok = cls(value)
    tok.type, tok.start_pos, tok.end_pos = kind, start_pos, end_pos
    tok.line, tok.column, tok.end_line, tok.end_column = line, column, end_line, end_column
    return tok


try:
    from ._cnew import token as _token
except ImportError:  # not compiled
    _token = _plain_token


def _callbacks(builder) -> list:
    """Per rule: None for a unit rule, else (its callback, from `builder.callback`, or None for
    an inlined rule (`_definition`, `x*`), whose value is the list of children its parent splices
    in; its child plan's ops; whether a lone child is its value)."""
    return [None if plan is None else (builder.callback(name) if name else None, *plan)
            for plan, (_lhs, _size, name) in zip(T.CHILD_PLANS, T.RULES)]


def _children(ops: tuple, c: list, base: int, none_child: int) -> list:
    """The children a rule's callback receives, by its plan `ops` (fsp_tables.CHILD_PLANS, where
    `none_child` stands for None) from those it parsed, `c[base:]` (read in place, not copied): as
    lark's child filter passes them."""
    k = 0
    if ops and ops[0] < 0:  # an inlined list first: grown in place, as lark does (x* costs n, not n^2)
        f = c[base + ~ops[0]]
        k = 1
    else:
        f = []
    for j in range(k, len(ops)):
        op = ops[j]
        if op == none_child:
            f.append(None)
        elif op >= 0:
            f.append(c[base + op])
        else:
            f.extend(c[base + ~op])
    return f


# An error entry of the dense action table: no state or rule has this number.
ERROR_ACTION = 1 << 30


@lru_cache(maxsize=1)
def _lexer():
    """(lexers per character, keyword ids per retyped terminal id, kind per terminal id, the end's
    id, the dense tables, the scan plans). The lexer of a character code (128: any other
    character) is filled on first use by character_lexer."""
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
    return [None] * 129, keywords, kind, tid["$END"], _dense(), scan_plans()


@lru_cache(maxsize=1)
def _dense():
    """(actions, gotos, lhs, size): the LALR tables as flat arrays of C ints, entry
    [state * width + symbol] (ERROR_ACTION where the table has none), and per rule its left side
    and length (compiled, the driver reads them as C arrays)."""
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


def _after_units(key: tuple, callbacks: list) -> int:
    """The top state after the unit reductions that (below, top, lookahead) starts: a unit rule
    pops one state and pushes the goto of the state below, which it leaves in place."""
    below, top, tid = key
    while True:
        act = T.ACTIONS[top].get(tid)
        if act is None or act >= 0 or callbacks[~act] is not None:
            return top
        top = T.GOTOS[below][T.RULES[~act][0]]


def _grown(states: array) -> array:
    """A copy of the state stack `states` with room for as many states again (64 at least)."""
    grown = array("i", states)
    grown.extend(array("i", [0]) * max(64, len(states)))
    return grown


def parse_with(builder, text: str):
    """The value lark's parser returns for `text` with `builder` as its transformer (a Spec), or
    Unsupported where the fast path cannot vouch for the result."""
    lexers, keywords, kind, end_id, (actions, gotos, rule_lhs, rule_size), (plan, members) = _lexer()
    names = T.TERMINALS
    nt, nn = len(T.TERMINALS), len(T.NONTERMINALS)
    callbacks = _callbacks(builder)
    units: dict = {}
    on_brace = builder.on_brace
    ns, error_action, none_child = len(T.ACTIONS), ERROR_ACTION, T.NONE_CHILD
    states = _grown(array("i"))  # the state stack: states[0..sp], C ints (no object per push)
    sp = 0
    states[0] = T.START
    end_state = T.END
    values: list = []
    line, line_start, pos = 1, 0, 0
    line_box = line
    n = len(text)
    while True:
        if pos == n:
            tid, tok = end_id, None
        else:
            code = ord(text[pos])
            if code > 128:
                code = 128
            start = pos
            found = scan(text, pos, n, code, plan, members)
            if found >= 0:
                pos_end = pos = found // TID_BASE
                tid = found % TID_BASE
            else:
                lexer = lexers[code]
                if lexer is None:
                    lexer = character_lexer(lexers, code)
                m = lexer[0](text, pos) if found == SCAN_REGEX else None
                if m is None:  # a character that no terminal matches
                    raise Unsupported(pos)
                pos_end = pos = m.end()
                tid = lexer[1][m.lastindex]
            k = kind[tid]
            if k >= 3:  # ignored: only the line count moves
                if k == 4 and (pos_end - start > 1 or text[start] == "\n"):
                    breaks = text.count("\n", start, pos_end)
                    if breaks:
                        line += breaks
                        line_box = line  # (one int object per line, not two per token)
                        line_start = text.rindex("\n", start, pos_end) + 1
                continue
            retype = keywords[tid]
            value = None
            if retype is not None:
                value = text[start:pos_end]  # (hashed once: the token reuses it)
                tid = retype.get(value, tid)
                k = kind[tid]
            top = states[sp]
            if actions[top * nt + tid] == error_action:  # lexed by context here, or an error
                tid, pos = relex(text, start, top)
                if actions[top * nt + tid] == error_action:
                    raise Unsupported(start)
                pos_end = pos
                k = kind[tid]
                value = None
            if k:  # a token the builder reads: its text and place
                if value is None:
                    value = text[start:pos_end]
                tok = _token(Token, value, names[tid], start, pos_end, line_box,
                             start - line_start + 1, line_box, pos_end - line_start + 1)
                if k == 2:
                    on_brace(tok)
            else:
                tok = None
        state = states[sp]
        while True:
            act = actions[state * nt + tid]
            if act >= 0:
                if act == error_action:
                    raise Unsupported(pos)
                sp += 1
                if sp == len(states):
                    states = _grown(states)
                states[sp] = act
                values.append(tok)
                break
            rule = ~act
            entry = callbacks[rule]
            if entry is None:  # unit rules: the value stays, the top state moves (memoised)
                below = states[sp - 1]
                key = (below * ns + state) * nt + tid
                state = units.get(key, -1)
                if state < 0:
                    state = units[key] = _after_units((below, states[sp], tid), callbacks)
                states[sp] = state
                continue
            size = rule_size[rule]
            call, ops, expand1 = entry
            base = len(values) - size  # the rule's children are values[base:]
            if ops is None:
                children = values[base:]
            else:
                children = _children(ops, values, base, none_child)
            for _popped in range(size):  # (one by one: cheaper than a slice deletion)
                values.pop()
            sp -= size
            if ops is not None and expand1 and len(children) == 1:
                values.append(children[0])
            elif call is None:  # an inlined rule: its children, for its parent to splice in
                values.append(children)
            else:
                values.append(call(children))
            state = gotos[states[sp] * nn + rule_lhs[rule]]
            sp += 1
            if sp == len(states):
                states = _grown(states)
            states[sp] = state
            if state == end_state and tid == end_id:
                return values[-1]
