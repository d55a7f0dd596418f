"""fsp.lark -> fsp_tables.json: lark's own LALR tables and lexer, written out as data.

The fast parser (_cparse.pyx, through tables.py) runs from the data file without importing lark,
so the grammar file stays the single source of truth. Regenerate after editing the grammar
(tests/syntax/test_fastparse.py fails until it is done):

    python -m fsmlang.syntax.gentables
"""

from __future__ import annotations

import json
from pathlib import Path

TABLES = Path(__file__).with_name("fsp_tables.json")


def _child_filter(rule, maybe_placeholders: bool):
    """lark's child filter of `rule` as (to_include, nones_at_end), or None when children pass as they are."""
    from lark.parse_tree_builder import ChildFilterLALR, maybe_create_child_filter

    empty = rule.options.empty_indices if maybe_placeholders else None
    made = maybe_create_child_filter(rule.expansion, rule.options.keep_all_tokens, False, empty)
    if made is None:
        return None
    if made.func is ChildFilterLALR:
        to_include, append_none = made.args
        return tuple((i, bool(x), n) for i, x, n in to_include), append_none
    return tuple((i, bool(x), 0) for i, x in made.args[0]), 0  # the no-placeholder filter


# In a rule's child plan: the place of an absent `[optional]` part (None), beside child indices i
# (the child as it is) and ~i (an inlined child's own children, spliced in).
NONE_CHILD = 1 << 20


def _child_plan(child_filter, expand1: bool, size: int):
    """What lark's child filter and ExpandSingleChild do for one rule before its callback, as data:
    None for a unit rule (its value is its only child), else (ops, expand1) where ops lists the
    callback's children (NONE_CHILD, i or ~i, as above) or is None when they pass as parsed."""
    if child_filter is None:
        if expand1 and size == 1:
            return None
        return (tuple(range(size)) if expand1 else None), expand1
    to_include, append_none = child_filter
    ops: list[int] = []
    for i, to_expand, add_none in to_include:
        ops += [NONE_CHILD] * add_none
        ops.append(~i if to_expand else i)
    ops += [NONE_CHILD] * append_none
    return tuple(ops), expand1


_ASCII = frozenset(map(chr, range(128)))


def _first_chars(regexp: str) -> str | None:
    """The ASCII characters a match of `regexp` may start with, sorted, or None when it may start
    with any character (a class by category or negation, `.`, a flag, or a pattern that matches
    the empty string). It may say more than the truth, never less: the fast lexer tries only these
    terminals at a character, in the root lexer's order, and one that cannot match there only fails."""
    try:
        from re import _constants as C
        from re import _parser
    except ImportError:  # Python 3.10
        import sre_constants as C
        import sre_parse as _parser

    def seq(items) -> tuple[frozenset, bool]:
        out: set = set()
        for item in items:
            chars, nullable = one(*item)
            out |= chars
            if not nullable:
                return frozenset(out), False
        return frozenset(out), True

    def one(op, arg) -> tuple[frozenset, bool]:
        if op is C.LITERAL:
            return frozenset({chr(arg)}), False
        if op is C.IN:
            return _class_chars(arg, C), False
        if op is C.SUBPATTERN:
            _group, add_flags, del_flags, sub = arg
            if add_flags or del_flags:
                return _ASCII | {None}, True
            return seq(sub)
        if op in (C.MAX_REPEAT, C.MIN_REPEAT):
            low, _high, sub = arg
            chars, nullable = seq(sub)
            return chars, nullable or low == 0
        if op is C.BRANCH:
            parts = [seq(sub) for sub in arg[1]]
            return frozenset().union(*(c for c, _ in parts)), any(n for _, n in parts)
        if op in (C.ASSERT, C.ASSERT_NOT, C.AT):  # zero width: what follows decides
            return frozenset(), True
        return _ASCII | {None}, True  # anything else: any character

    chars, nullable = seq(_parser.parse(regexp))
    if nullable or None in chars:
        return None
    return "".join(sorted(c for c in chars if ord(c) < 128))


def _scan_shape(regexp: str):
    """`regexp` as a shape the fast lexer matches without the regex engine, or None: (the
    one-character classes it starts with, each an ASCII string; then a class repeated greedily or
    None, and that repeat's least count; then a lookahead or None). Only a pattern that is exactly
    this qualifies (literals and classes of ASCII characters, one final `x*` or `x+`, then at most
    one `(?=s*c)` or `(?!s*c)` with classes s and c disjoint), so a match of the shape is the
    regex's match: nothing follows the repeat that could make it give characters back, and the
    lookahead's `s*` skipped greedily finds the one character c is tried at (what it skips is
    never in c). A lookahead is (whether it must match, the skipped class or "", c)."""
    try:
        from re import _constants as C
        from re import _parser
    except ImportError:  # Python 3.10
        import sre_constants as C
        import sre_parse as _parser

    items = list(_parser.parse(regexp))
    ahead = None
    if items and items[-1][0] in (C.ASSERT, C.ASSERT_NOT):
        op, (direction, sub) = items.pop()
        ahead = _lookahead(op is C.ASSERT, direction, list(sub), C)
        if ahead is None:
            return None
    final, least = None, 0
    if items and items[-1][0] is C.MAX_REPEAT:
        final, least = _greedy_class(items.pop()[1], C)
        if final is None:
            return None
    singles = tuple(_one_char(op, arg, C) for op, arg in items)
    if None in singles or not (singles or final):
        return None
    return singles, final, least, ahead


def _one_char(op, arg, C) -> str | None:
    """The ASCII characters one LITERAL or IN item matches, as a sorted string; None otherwise."""
    chars = {chr(arg)} if op is C.LITERAL else _class_chars(arg, C) if op is C.IN else {None}
    return None if None in chars or any(ord(c) > 127 for c in chars) else "".join(sorted(chars))


def _greedy_class(repeat, C) -> tuple[str | None, int]:
    """(class, least) of a MAX_REPEAT item `x*` or `x+` of one class x; (None, 0) otherwise."""
    low, high, sub = repeat
    if high is not C.MAXREPEAT or low > 1 or len(sub) != 1:
        return None, 0
    return _one_char(*list(sub)[0], C), low


def _lookahead(positive: bool, direction: int, sub: list, C):
    """A lookahead `(?=s*c)` / `(?!s*c)` as (positive, s or "", c); None for any other assertion."""
    if direction != 1 or not sub:
        return None
    skip = ""
    if len(sub) == 2 and sub[0][0] is C.MAX_REPEAT:
        skip, least = _greedy_class(sub[0][1], C)
        if skip is None or least != 0:
            return None
        sub = sub[1:]
    chars = _one_char(*sub[0], C) if len(sub) == 1 else None
    if chars is None or set(skip) & set(chars):
        return None
    return positive, skip, chars


def _class_chars(items, C) -> frozenset:
    """The ASCII characters a character class `[...]` (sre's IN items, C its constants) matches;
    with None among them when it may match any character (a negation or a category)."""
    out: set = set()
    for kind, value in items:
        if kind is C.LITERAL:
            out.add(chr(value))
        elif kind is C.RANGE:
            out |= {chr(x) for x in range(value[0], min(value[1], 127) + 1)}
        else:  # NEGATE, CATEGORY: any character, as far as this says
            return _ASCII | {None}
    return frozenset(out)


def _canonical_states(table) -> tuple[dict, list]:
    """({lark's state: its number here}, lark's states in that order): breadth-first from the
    start, by symbol name, so the numbers do not depend on the hash seed as lark's do."""
    (start,) = table.start_states.values()
    number = {start: 0}
    queue = [start]
    for old in queue:
        for _name, (action, arg) in sorted(table.states[old].items()):
            if action.name == "Shift" and arg not in number:
                number[arg] = len(number)
                queue.append(arg)
    assert len(number) == len(table.states)
    return number, queue


def table_data() -> dict:
    """Every table the fast parser needs, read off the cached lark parser that parser.py builds."""
    from .build import AstBuilder
    from .parser import grammar_parser

    lark = grammar_parser()
    frontend = lark.parser
    table = frontend.parser.parser.parse_table
    root = frontend.lexer.root_lexer
    scanner = root.scanner
    assert len(scanner._mres) == 1, "the root lexer is one regular expression"
    nonterminals = sorted({r.origin.name for r in lark.rules})
    keywords = {}
    for retok, callback in root.callback.items():
        inner = getattr(callback, "scanner", None)
        if inner is not None:
            keywords[retok] = {t.pattern.value: t.name for t in inner.terminals}
    terminals = ({name for state in table.states.values() for name in state} - set(nonterminals)
                 | {t.name for t in scanner.terminals}
                 | {k for words in keywords.values() for k in words.values()})
    terminals = sorted(terminals - {"$END"}) + ["$END"]
    tid = {t: i for i, t in enumerate(terminals)}
    nid = {n: i for i, n in enumerate(nonterminals)}
    # lark numbers states and rules in an order that varies with the hash seed: number them
    # canonically (rules by their text, states as _canonical_states says)
    lark_rules = sorted(lark.rules, key=lambda r: (r.origin.name, [x.name for x in r.expansion],
                                                   r.alias or ""))
    rule_index = {r: i for i, r in enumerate(lark_rules)}
    (start,) = table.start_states.values()
    (end,) = table.end_states.values()
    number, queue = _canonical_states(table)
    actions, gotos = [], []
    for old in queue:
        acts, gos = {}, {}
        for name, (action, arg) in sorted(table.states[old].items()):
            if name in tid:
                acts[tid[name]] = number[arg] if action.name == "Shift" else ~rule_index[arg]
            else:
                assert action.name == "Shift"
                gos[nid[name]] = number[arg]
        actions.append(acts)
        gotos.append(gos)
    rules, plans = [], []
    kept = set()
    for r in lark_rules:
        name = r.alias or r.options.template_source or r.origin.name
        method = name if hasattr(AstBuilder, name) else None
        expand1 = bool(r.options.expand1 and not r.alias)
        filt = _child_filter(r, lark.options.maybe_placeholders)
        single = (len(r.expansion) == 1 if filt is None else
                  len(filt[0]) == 1 and not filt[0][0][1] and not filt[0][0][2] and not filt[1])
        # a rule without a method builds a lark Tree: only inlined rules (`_x`) and `?x` rules
        # that always have one child (and so return it) may lack one
        assert method or name.startswith("_") or (expand1 and single), f"{name}: no AstBuilder method"
        for sym in r.expansion:
            if sym.is_term and not sym.filter_out:
                kept.add(sym.name)
        rules.append((nid[r.origin.name], len(r.expansion), method))
        plans.append(_child_plan(filt, expand1, len(r.expansion)))
    order = {}
    for term in lark.terminals:  # what lark's BasicLexer sorts a state's terminals by
        key = (-term.priority, -term.pattern.max_width, -len(term.pattern.value), term.name)
        order[term.name] = (term.pattern.to_regexp(), key, term.pattern.type, term.pattern.value)
    return {
        "NONE_CHILD": NONE_CHILD,
        "TERMINALS": tuple(terminals),
        "LEXER_TERMINALS": order,
        "NONTERMINALS": tuple(nonterminals),
        "PATTERN": scanner._mres[0].pattern,
        # the root lexer's terminals in its order, and per terminal the characters it may start
        # with (None: any), so the fast lexer tries at a character only those that may match there
        "ROOT_TERMINALS": tuple(t.name for t in scanner.terminals),
        "FIRST_CHARS": {t.name: _first_chars(t.pattern.to_regexp()) for t in scanner.terminals},
        # per root terminal, its shape for the fast lexer's own matcher (_scan_shape), or None
        # where the regex engine must match it
        "SCAN_SHAPES": {t.name: _scan_shape(t.pattern.to_regexp()) for t in scanner.terminals},
        "KEYWORDS": keywords,
        "IGNORE": tuple(sorted(lark.lexer_conf.ignore)),
        "NEWLINE_TYPES": tuple(sorted(root.newline_types)),
        "KEPT": tuple(sorted(kept)),
        "CALLBACK_TERMINALS": tuple(sorted(t for t in root.user_callbacks)),
        "START": number[start],
        "END": number[end],
        "ACTIONS": tuple(actions),
        "GOTOS": tuple(gotos),
        "RULES": tuple(rules),
        # per rule (as RULES): its child plan (_child_plan), lark's child filter as data
        "CHILD_PLANS": tuple(plans),
    }


def lark_state_lexers() -> dict[int, tuple[str, dict]]:
    """Per state (numbered as in the tables): lark's contextual lexer there, as (its regular
    expression, {retyped terminal: {word: keyword}}), for the test of scan.py's copy of it."""
    from .parser import grammar_parser

    frontend = grammar_parser().parser
    table = frontend.parser.parser.parse_table
    number, _ = _canonical_states(table)
    out = {}
    for old, lexer in frontend.lexer.lexers.items():
        scanner = lexer.scanner
        unless = {r: {t.pattern.value: t.name for t in cb.scanner.terminals}
                  for r, cb in lexer.callback.items() if hasattr(cb, "scanner")}
        out[number[old]] = ("|".join(m.pattern for m in scanner._mres), unless)
    return out


def render() -> str:
    """The text of fsp_tables.json: one table a line, so that a grammar edit's diff stays short."""
    rows = [f"{json.dumps(key)}: {json.dumps(value, sort_keys=True)}" for key, value in table_data().items()]
    return "{\n" + ",\n".join(rows) + "\n}\n"


def main() -> None:
    """Write fsp_tables.json beside this file."""
    TABLES.write_text(render(), encoding="utf-8")
    print(f"wrote {TABLES}")


if __name__ == "__main__":
    main()
