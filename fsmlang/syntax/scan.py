"""The root lexer's token at a place, as lark's contextual lexer finds it, mostly without the
regex engine; and each parser state's own lexer, for the tokens lexed by context.

The root lexer is the alternation of the grammar's terminals in lark's order (fsp_tables.py), tried
at each character only over the terminals that may start with that character (FIRST_CHARS: the
others fail there, so the first match is the same; a test compares the two). The alternatives of a
simple shape (SCAN_SHAPES: literals, ASCII classes, one final greedy repeat, one final lookahead)
are matched by `scan` without the regex engine, in the same order, up to the first that cannot fail
or the first that needs the regex, which then matches from that character as before
(`character_lexer`); compiled (_cparse.pyx), a name, a number or a dot costs a C loop, not a match
object.

lark's contextual lexer matches, in each parser state, the first alternative among that state's
terminals in the same order; when the root lexer's token is one the state accepts, every
alternative before it failed to match here, so the state's lexer finds the same token (a keyword
matched as a name and retyped, as lark's `unless` does, included). When the state does not accept
it (`controller`, which the root lexer reads as a name; `U` as a parameter, which it reads as LTL's
until; or a syntax error), the token is read again with that state's own lexer, built as lark
builds it (`state_lexer`, `relex`; a test compares all of them).
"""

from __future__ import annotations

import re
from array import array
from functools import cache

from . import fsp_tables as T


class Unsupported(Exception):
    """The fast path cannot vouch for this input (it is not valid, or lexes by context): use lark."""


# A step of a character's scan plan (scan_plans): match a shape, or defer to the regex engine.
SHAPE_STEP, REGEX_STEP = 0, 1
# What scan returns where the regex engine decides (a step needs it), or where nothing matches.
SCAN_REGEX, SCAN_NONE = -1, -2
# scan packs (end, terminal id) as end * TID_BASE + id (a terminal id is below it).
TID_BASE = 256


def _shape_cannot_fail(shape: tuple, char: str) -> bool:
    """Whether `shape` (SCAN_SHAPES) matches wherever its text starts with `char`."""
    singles, final, least, ahead = shape
    if ahead is not None:
        return False
    if not singles:
        return char in final
    return len(singles) == 1 and char in singles[0] and (final is None or least == 0)


# The layout of scan_plans' array: per character code (129 of them) its first step and its
# number of steps, then the steps, STEP_SIZE ints each (fields at the offsets below: a lookahead's
# kind is one of NO_AHEAD, AHEAD, NOT_AHEAD; a class -1 is none), then the class numbers the steps'
# one-character parts name.
PLAN_HEADER, STEP_SIZE = 2 * 129, 9
KIND, TID, SINGLES, N_SINGLES, FINAL, LEAST, AHEAD_KIND, AHEAD_SKIP, AHEAD_CLASS = range(STEP_SIZE)
NO_AHEAD, AHEAD, NOT_AHEAD = range(3)


def scan_plans() -> tuple[array, array]:
    """(plan, members): per character code (128: any other character), the root lexer's
    alternatives that may start with it, in its order, as steps for scan (layout above): a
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
    """Whether text[q] is a character (there is one: q < n) of class `f` (scan_plans)."""
    if q >= n:
        return False
    c = ord(text[q])
    return members[f * 129 + (c if c < 128 else 128)] != 0


def _run_end(text: str, q: int, n: int, f: int, members) -> int:
    """The end of the run of class `f` characters starting at `q` (q itself if none)."""
    while _in_class(text, q, n, f, members):
        q += 1
    return q


def scan(text: str, pos: int, n: int, code: int, plan, members) -> int:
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


def character_lexer(lexers: list, code: int) -> tuple:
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


def relex(text: str, start: int, state: int) -> tuple[int, int]:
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
