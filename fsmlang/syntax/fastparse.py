"""FSP text -> AST without lark at run time: lark's own LALR tables and lexer (fsp_tables.py).

The result is the lark path's, node for node and span for span, because every piece is lark's:
 * the tokens: the alternation of the grammar's terminals in lark's order (the root lexer of its
   contextual lexer), tried at each character only over the terminals that may start with that
   character (FIRST_CHARS: the others fail there, so the first match is the same; a test compares
   the two). The alternatives of a simple shape (SCAN_SHAPES: literals, ASCII classes, one final
   greedy repeat, one final lookahead) are matched by _scan without the regex engine, in the
   same order, up to the first that cannot fail or the first that needs the regex, which then
   matches from that character as before (so compiled, a name, a number or a dot costs a C loop,
   not a match object).
   lark's contextual lexer matches, in each parser state, the first
   alternative among that state's terminals in the same order; when the root lexer's token is one
   the state accepts, every alternative before it failed to match here, so the state's lexer finds
   the same token (a keyword matched as a name and retyped, as lark's `unless` does, included).
   When the state does not accept it (`controller`, which the root lexer reads as a name; `U` as
   a parameter, which it reads as LTL's until; or a syntax error), the token is read again with
   that state's own lexer, built as lark builds it (`state_lexer`; a test compares all of them);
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

import re
from array import array
from functools import cache, lru_cache

from . import fsp_tables as T


class Unsupported(Exception):
    """The fast path cannot vouch for this input (it is not valid, or lexes by context): use lark."""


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
    character) is filled on first use by _character_lexer."""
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
    return [None] * 129, keywords, kind, tid["$END"], _dense(), _scan_plans()


# A step of a character's scan plan (_scan_plans): match a shape, or defer to the regex engine.
SHAPE_STEP, REGEX_STEP = 0, 1
# What _scan returns where the regex engine decides (a step needs it), or where nothing matches.
SCAN_REGEX, SCAN_NONE = -1, -2
# _scan packs (end, terminal id) as end * TID_BASE + id (a terminal id is below it).
TID_BASE = 256


def _shape_cannot_fail(shape: tuple, char: str) -> bool:
    """Whether `shape` (SCAN_SHAPES) matches wherever its text starts with `char`."""
    singles, final, least, ahead = shape
    if ahead is not None:
        return False
    if not singles:
        return char in final
    return len(singles) == 1 and char in singles[0] and (final is None or least == 0)


# The layout of _scan_plans' array: per character code (129 of them) its first step and its
# number of steps, then the steps, STEP_SIZE ints each (fields at the offsets below: a lookahead's
# kind is one of NO_AHEAD, AHEAD, NOT_AHEAD; a class -1 is none), then the class numbers the steps'
# one-character parts name.
PLAN_HEADER, STEP_SIZE = 2 * 129, 9
KIND, TID, SINGLES, N_SINGLES, FINAL, LEAST, AHEAD_KIND, AHEAD_SKIP, AHEAD_CLASS = range(STEP_SIZE)
NO_AHEAD, AHEAD, NOT_AHEAD = range(3)


def _scan_plans() -> tuple[array, array]:
    """(plan, members): per character code (128: any other character), the root lexer's
    alternatives that may start with it, in its order, as steps for _scan (layout above): a
    shape's match (SCAN_SHAPES), up to the first that cannot fail there or the first of no shape
    (the regex engine's from there on); members[class * 129 + code] says whether a class holds a
    character."""
    classes: dict[str, int] = {}
    members = bytearray()

    def class_number(chars: str) -> int:
        nonlocal members
        if chars not in classes:
            classes[chars] = len(classes)
            row = bytearray(129)
            for c in chars:
                row[ord(c)] = 1
            members += row
        return classes[chars]

    header, steps, singles = array("i"), [], []
    for code in range(129):
        char = chr(code) if code < 128 else None
        header.append(len(steps))
        for name in T.ROOT_TERMINALS:
            chars = T.FIRST_CHARS[name]
            if chars is not None and (char is None or char not in chars):
                continue
            shape = T.SCAN_SHAPES[name]
            tid = T.TERMINALS.index(name)
            if shape is None or char is None:
                steps.append([REGEX_STEP, tid, 0, 0, -1, 0, NO_AHEAD, -1, -1])
                break
            one_chars, rest, least, ahead = shape
            look = [NO_AHEAD, -1, -1]
            if ahead is not None:
                positive, skip, chars = ahead
                look = [AHEAD if positive else NOT_AHEAD, class_number(skip) if skip else -1,
                        class_number(chars)]
            steps.append([SHAPE_STEP, tid, len(singles), len(one_chars),
                          -1 if rest is None else class_number(rest), least, *look])
            singles.extend(class_number(c) for c in one_chars)
            if _shape_cannot_fail(shape, char):
                break
        header.append(len(steps) - header[-1])
    assert len(T.TERMINALS) < TID_BASE
    at_singles = PLAN_HEADER + STEP_SIZE * len(steps)
    plan = header
    for step in steps:
        step[SINGLES] += at_singles
        plan.extend(step)
    plan.extend(singles)
    return plan, array("B", members)


def _in_class(text: str, q: int, n: int, f: int, members) -> bool:
    """Whether text[q] is a character (there is one: q < n) of class `f` (_scan_plans)."""
    if q >= n:
        return False
    c = ord(text[q])
    return members[f * 129 + (c if c < 128 else 128)] != 0


def _run_end(text: str, q: int, n: int, f: int, members) -> int:
    """The end of the run of class `f` characters starting at `q` (q itself if none)."""
    while _in_class(text, q, n, f, members):
        q += 1
    return q


def _scan(text: str, pos: int, n: int, code: int, plan, members) -> int:
    """The root lexer's token at `pos` (whose character's code, 128 for any non-ASCII one, is
    `code`) as end * TID_BASE + terminal id, where a shape decides; SCAN_REGEX where the regex
    engine must (an alternative of no shape is reached), SCAN_NONE where no alternative matches."""
    at = PLAN_HEADER + STEP_SIZE * (plan[2 * code] - 1)
    last = at + STEP_SIZE * plan[2 * code + 1]
    while at < last:
        at += STEP_SIZE
        if plan[at + KIND] == REGEX_STEP:
            return SCAN_REGEX
        p = pos
        matched = True
        for j in range(plan[at + SINGLES], plan[at + SINGLES] + plan[at + N_SINGLES]):
            if not _in_class(text, p, n, plan[j], members):
                matched = False
                break
            p += 1
        if not matched:
            continue
        f = plan[at + FINAL]
        if f >= 0:
            q = _run_end(text, p, n, f, members)
            if q - p < plan[at + LEAST]:
                continue
            p = q
        if plan[at + AHEAD_KIND] != NO_AHEAD and not _ahead_holds(text, p, n, plan, at, members):
            continue
        return p * TID_BASE + plan[at + TID]
    return SCAN_NONE


def _ahead_holds(text: str, p: int, n: int, plan, at: int, members) -> bool:
    """Whether the lookahead of the step at `at` holds at `p`: its skipped class passed over, the
    next character is (AHEAD) or is not (NOT_AHEAD) in its class; the end of the text is in none."""
    skip = plan[at + AHEAD_SKIP]
    q = p if skip < 0 else _run_end(text, p, n, skip, members)
    return _in_class(text, q, n, plan[at + AHEAD_CLASS], members) == (plan[at + AHEAD_KIND] == AHEAD)


def _character_lexer(lexers: list, code: int) -> tuple:
    """(match, terminal id per group number) for a token starting with the character `code`
    (128: any non-ASCII one): the root lexer's alternatives that may start with it, in its order.
    The first of them to match is the root lexer's token there, since every alternative left out
    fails at this character; stored in `lexers`."""
    char = chr(code) if code < 128 else None
    names = [n for n in T.ROOT_TERMINALS
             if T.FIRST_CHARS[n] is None or (char is not None and char in T.FIRST_CHARS[n])]
    regex = re.compile("|".join(f"(?P<{n}>{T.LEXER_TERMINALS[n][0]})" for n in names) or "(?!)")
    group = [-1] * (regex.groups + 1)
    for name, number in regex.groupindex.items():
        group[number] = T.TERMINALS.index(name)
    lexers[code] = found = (regex.match, group)
    return found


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


def state_lexer(state: int) -> tuple[str, dict]:
    """lark's contextual lexer in `state`, as (regular expression, {name: {word: keyword}}): the
    state's terminals and the ignored ones, in lark's order, a keyword inside a name pattern of the
    set left to that pattern's retyping (lark's `unless`) and kept as an alternative otherwise."""
    accepts = {T.TERMINALS[t] for t in T.ACTIONS[state]} - {"$END"} | set(T.IGNORE)
    unless = {r: {w: k for w, k in words.items() if k in accepts}
              for r, words in T.KEYWORDS.items() if r in accepts}
    unless = {r: words for r, words in unless.items() if words}
    embedded = {k for words in unless.values() for k in words.values()}
    names = sorted(accepts - embedded, key=lambda n: T.LEXER_TERMINALS[n][1])
    return "|".join(f"(?P<{n}>{T.LEXER_TERMINALS[n][0]})" for n in names), unless


@cache
def _compiled_state_lexer(state: int):
    pattern, unless = state_lexer(state)
    return re.compile(pattern), unless


def _relex(text: str, start: int, state: int) -> tuple[int, int]:
    """(terminal id, end) of the token at `start` as lark's lexer in `state` reads it, for a token
    the root lexer typed as one the state does not accept (`controller`, `U` as a name)."""
    regex, unless = _compiled_state_lexer(state)
    m = regex.match(text, start)
    if m is None:
        raise Unsupported(start)
    name = m.lastgroup
    name = unless.get(name, {}).get(m.group(), name)
    if name in T.IGNORE or "\n" in m.group():  # cannot be (the root lexer would have found it)
        raise Unsupported(start)
    return T.TERMINALS.index(name), m.end()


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
            found = _scan(text, pos, n, code, plan, members)
            if found >= 0:
                pos_end = pos = found // TID_BASE
                tid = found % TID_BASE
            else:
                lexer = lexers[code]
                if lexer is None:
                    lexer = _character_lexer(lexers, code)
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
                tid, pos = _relex(text, start, top)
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
