"""fsp.lark -> fsp_tables.json: lark's own LALR tables and lexer, written out as data.

The fast parser (_cparse.pyx, through tables.py) runs from the data file without importing lark,
so the grammar file stays the single source of truth. Regenerate after editing the grammar
(tests/syntax/test_fastparse.py fails until it is done):

    python -m fsmlang.syntax.gentables
"""

from __future__ import annotations

import json
import re
from pathlib import Path

TABLES = Path(__file__).with_name("fsp_tables.json")


# In a rule's child plan: the place of an absent `[optional]` part (None), beside child indices i
# (the child as it is) and ~i (an inlined child's own children, spliced in).
NONE_CHILD = 1 << 20


def _child_plan(rule: dict, maybe_placeholders: bool):
    """What lark's child filter and ExpandSingleChild do for the serialised `rule` before its
    callback, as data (lark's maybe_create_child_filter read on the rule's serialised fields): None
    for a unit rule (its value is its only child), else (ops, expand1) where ops lists the callback's
    children (NONE_CHILD, i or ~i, as above) or is None when they pass as parsed."""
    expansion, options = rule["expansion"], rule["options"]
    size, expand1 = len(expansion), bool(options["expand1"] and not rule["alias"])
    empty = options["empty_indices"] if maybe_placeholders else ()
    # how many Nones (absent optional parts) stand before each child, and after the last
    nones = ([len(ones) for ones in "".join(str(int(b)) for b in empty).split("0")] if empty
             else [0] * (size + 1))
    ops: list[int] = []
    dropped = inlined = False
    for i, sym in enumerate(expansion):
        ops += [NONE_CHILD] * nones[i]
        terminal = sym["__type__"] == "Terminal"
        if terminal and sym["filter_out"] and not options["keep_all_tokens"]:
            dropped = True
            continue
        inlined |= not terminal and sym["name"].startswith("_")
        ops.append(~i if not terminal and sym["name"].startswith("_") else i)
    ops += [NONE_CHILD] * nones[size]
    if empty or dropped or inlined:
        return tuple(ops), expand1
    if expand1 and size == 1:
        return None
    return (tuple(range(size)) if expand1 else None), expand1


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


def _canonical_states(states: dict, start: int, name: dict) -> tuple[dict, list]:
    """({lark's state: its number here}, lark's states in that order): breadth-first from the
    start, by symbol name, so the numbers do not depend on the hash seed as lark's do."""
    number = {start: 0}
    queue = [start]
    for old in queue:
        for _name, (action, arg) in sorted((name[k], v) for k, v in states[old].items()):
            if action == 0 and arg not in number:  # a shift
                number[arg] = len(number)
                queue.append(arg)
    assert len(number) == len(states)
    return number, queue


def _regexp(term: dict) -> str:
    """A serialised terminal's regular expression, as lark's Pattern.to_regexp writes it."""
    pattern = term["pattern"]
    value = re.escape(pattern["value"]) if pattern["__type__"] == "PatternStr" else pattern["value"]
    for flag in pattern["flags"]:
        value = f"(?{flag}:{value})"
    return value


def _lexer_data(terms: list, ignore: list) -> dict:
    """The root lexer as lark's contextual lexer builds it from the serialised terminals (its
    BasicLexer): the terminals in its order, a keyword matched whole by a name pattern of the same
    priority left to that pattern's retyping (lark's `unless`), the terminals that may hold line
    breaks."""
    order = {}
    for t in terms:
        p = t["pattern"]
        width = len(p["value"]) if p["__type__"] == "PatternStr" else p["_width"][1]
        kind = "str" if p["__type__"] == "PatternStr" else "re"
        key = (-t["priority"], -width, -len(p["value"]), t["name"])  # what lark's lexer sorts by
        order[t["name"]] = (_regexp(t), key, kind, p["value"])
    strings = [t for t in terms if t["pattern"]["__type__"] == "PatternStr"]
    keywords, embedded = {}, set()
    for r in (t for t in terms if t["pattern"]["__type__"] == "PatternRE"):
        words = {}
        for w in strings:
            value = w["pattern"]["value"]
            m = re.match(_regexp(r), value) if w["priority"] == r["priority"] else None
            if m is not None and m.group() == value:
                words[value] = w["name"]
                if set(w["pattern"]["flags"]) <= set(r["pattern"]["flags"]):
                    embedded.add(w["name"])
        if words:
            keywords[r["name"]] = words
    root = sorted((n for n in order if n not in embedded), key=lambda n: order[n][1])
    newline = [n for n, (rx, *_rest) in order.items()
               if "\n" in rx or "\\n" in rx or "\\s" in rx or "[^" in rx or ("(?s" in rx and "." in rx)]
    return {"LEXER_TERMINALS": order, "ROOT_TERMINALS": root, "KEYWORDS": keywords,
            "IGNORE": sorted(ignore), "NEWLINE_TYPES": sorted(newline)}


def table_data() -> dict:
    """Every table the fast parser needs, read off lark's own serialisation of the cached parser
    that parser.py builds (Lark.memo_serialize, what Lark.save writes)."""
    from lark.grammar import Rule
    from lark.lexer import TerminalDef

    from .build import AstBuilder
    from .parser import grammar_parser

    lark = grammar_parser()
    data, memo = lark.memo_serialize([TerminalDef, Rule])
    table, lexer_conf = data["parser"]["parser"], data["parser"]["lexer_conf"]
    terms = [memo[t["@"]] for t in lexer_conf["terminals"]]
    lexer = _lexer_data(terms, lexer_conf["ignore"])
    name = table["tokens"]
    nonterminals = sorted({memo[r["@"]]["origin"]["name"] for r in data["rules"]})
    terminals = ({name[k] for state in table["states"].values() for k in state} - set(nonterminals)
                 | set(lexer["LEXER_TERMINALS"])) - {"$END"}
    terminals = [*sorted(terminals), "$END"]
    tid = {t: i for i, t in enumerate(terminals)}
    nid = {n: i for i, n in enumerate(nonterminals)}
    # lark numbers states and rules in an order that varies with the hash seed: number them
    # canonically (rules by their text, states as _canonical_states says)
    rule_ids = sorted((r["@"] for r in data["rules"]), key=lambda i: (
        memo[i]["origin"]["name"], [x["name"] for x in memo[i]["expansion"]], memo[i]["alias"] or ""))
    rule_index = {r: i for i, r in enumerate(rule_ids)}
    ((start,), (end,)) = (table["start_states"].values(), table["end_states"].values())
    number, queue = _canonical_states(table["states"], start, name)
    actions, gotos = [], []
    for old in queue:
        acts, gos = {}, {}
        for k, (action, arg) in sorted((name[k], v) for k, v in table["states"][old].items()):
            if k in tid:
                acts[tid[k]] = number[arg] if action == 0 else ~rule_index[arg["@"]]
            else:
                assert action == 0
                gos[nid[k]] = number[arg]
        actions.append(acts)
        gotos.append(gos)
    rules, plans, kept = [], [], set()
    for i in rule_ids:
        r = memo[i]
        method = r["alias"] or r["options"]["template_source"] or r["origin"]["name"]
        plan = _child_plan(r, lark.options.maybe_placeholders)
        # a rule without a method builds a lark Tree: only inlined rules (`_x`) and `?x` rules
        # that always have one child (and so return it) may lack one
        single = plan is None or (plan[0] is not None and len(plan[0]) == 1 and plan[0][0] >= 0
                                  and plan[0][0] != NONE_CHILD)
        known = hasattr(AstBuilder, method)
        assert known or method.startswith("_") or (plan is None or plan[1]) and single, f"{method}: no method"
        kept |= {x["name"] for x in r["expansion"] if x["__type__"] == "Terminal" and not x["filter_out"]}
        rules.append((nid[r["origin"]["name"]], len(r["expansion"]), method if known else None))
        plans.append(plan)
    roots = lexer["ROOT_TERMINALS"]
    return {
        "NONE_CHILD": NONE_CHILD,
        "TERMINALS": tuple(terminals),
        "NONTERMINALS": tuple(nonterminals),
        **lexer,
        # per root terminal the characters it may start with (None: any), so the fast lexer tries
        # at a character only those that may match there, and its shape for the driver's own
        # matcher (_scan_shape), or None where the regex engine must match it
        "FIRST_CHARS": {n: _first_chars(lexer["LEXER_TERMINALS"][n][0]) for n in roots},
        "SCAN_SHAPES": {n: _scan_shape(lexer["LEXER_TERMINALS"][n][0]) for n in roots},
        "KEPT": tuple(sorted(kept)),
        "CALLBACK_TERMINALS": tuple(sorted(lark.options.lexer_callbacks)),
        "START": number[start],
        "END": number[end],
        "ACTIONS": tuple(actions),
        "GOTOS": tuple(gotos),
        "RULES": tuple(rules),
        # per rule (as RULES): its child plan (_child_plan), lark's child filter as data
        "CHILD_PLANS": tuple(plans),
    }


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
