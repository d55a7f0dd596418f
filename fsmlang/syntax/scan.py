"""The root lexer's token at a place, as lark's contextual lexer finds it, as data for the compiled
driver (_cparse.pyx); and each parser state's own lexer, for the tokens lexed by context.

The root lexer is the alternation of the grammar's terminals in lark's order (fsp_tables.json),
tried at each character only over the terminals that may start with that character (FIRST_CHARS:
the others fail there, so the first match is the same). The alternatives of a simple shape
(SCAN_SHAPES: literals, ASCII classes, one final greedy repeat, one final lookahead) are steps of a
character's scan plan, which the driver matches in C in the same order, up to the first that cannot
fail or the first that needs the regex, which then matches from that character (`character_lexer`).

lark's contextual lexer matches, in each parser state, the first alternative among that state's
terminals in the same order; when the root lexer's token is one the state accepts, every
alternative before it failed to match here, so the state's lexer finds the same token (a keyword
matched as a name and retyped, as lark's `unless` does, included). When the state does not accept
it (`controller`, which the root lexer reads as a name; `U` as a parameter, which it reads as LTL's
until; or a syntax error), the token is read again with that state's own lexer, built as lark
builds it (`state_lexer`, `relex`; a test compares all of them with lark's).
"""

from __future__ import annotations

import re
from array import array
from functools import cache

from .tables import data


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
    T = data()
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


def character_lexer(lexers: list, code: int) -> tuple:
    """(match, terminal id per group number) for a token starting with the character `code`
    (128: any non-ASCII one): the root lexer's alternatives that may start with it, in its order.
    The first of them to match is the root lexer's token there, since every alternative left out
    fails at this character; stored in `lexers`."""
    T = data()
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
    T = data()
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
    T = data()
    regex, unless = _compiled_state_lexer(state)
    m = regex.match(text, start)
    if m is None:
        raise Unsupported(start)
    name = m.lastgroup
    name = unless.get(name, {}).get(m.group(), name)
    if name in T.IGNORE or "\n" in m.group():  # cannot be (the root lexer would have found it)
        raise Unsupported(start)
    return T.TERMINALS.index(name), m.end()
