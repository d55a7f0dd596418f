"""Operators on one LTS (relabel, hide, interface, labelling, sharing, priority, property), as LTSA does them.

Every function is pure: it returns a new `LTS` and leaves its argument alone. The semantics follow
LTSA's `CompactState` (Magee & Kramer): labels are matched by *prefix* at label boundaries, alphabets
keep a definite order (tau first), and transitions are kept free of duplicates.

Label boundaries: LTSA writes `a[1].x` as `a.1.x` and matches a prefix only up to a `.`; fsmlang accepts
both spellings, so a prefix ends just before a `.` or a `[` (`a` covers `a.x`, `a[1]`, `a.1.x`, but
never `ab`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

from ..diagnostics import FsmlangError, Span, error
from .lts import ERROR, LTS, TAU, ltsa_reachable_order

__all__ = [
    "covered_by",
    "extend_alphabet",
    "hide",
    "interface",
    "label_prefixes",
    "make_property",
    "prefix",
    "priority",
    "reachable_part",
    "relabel",
    "share",
]


# ---- label matching ------------------------------------------------------------------------------

def label_prefixes(label: str) -> list[str]:
    """The proper prefixes of `label` that end at a boundary, longest first: `a.b[2].c` -> a.b[2], a.b, a."""
    cuts = [i for i, ch in enumerate(label) if ch in ".[" and i > 0]
    return [label[:i] for i in reversed(cuts)]


def covered_by(action: str, labels: Iterable[str] | frozenset[str]) -> bool:
    """Whether `action` equals one of `labels` or has one of them as a boundary prefix (LTSA's `contains`)."""
    pool = labels if isinstance(labels, (set, frozenset)) else frozenset(labels)
    return action in pool or any(p in pool for p in label_prefixes(action))


def _maximal_prefix(action: str, table: Mapping[str, object]) -> str | None:
    """The longest boundary prefix of `action` that is a key of `table` (LTSA's `maximalPrefix`)."""
    for p in label_prefixes(action):
        if p in table:
            return p
    return None


# ---- rebuilding with an action map ---------------------------------------------------------------

def _remap(lts: LTS, new_actions: Sequence[str], action_map: Sequence[Sequence[int]], **changes) -> LTS:
    """`lts` over `new_actions`, each old action index a carried to every index in action_map[a].

    Duplicate transitions (two old actions that became one) merge; transition spans follow the first
    transition that produced a key. Merged labels keep the position of their first occurrence.
    """
    _bound(lts, new_actions, action_map)
    # Crunch duplicate labels (LTSA's crunchDuplicates): the first occurrence keeps its index.
    first: dict[str, int] = {}
    squeeze: list[int] = []
    for label in new_actions:
        squeeze.append(first.setdefault(label, len(first)))
    actions = tuple(first)
    spans = lts.transition_spans
    new_spans: dict[tuple[int, int, int], Span] | None = {} if spans else None
    out: set[tuple[int, int, int]] = set()
    for t in lts.transitions:
        s, a, d = t
        for na in action_map[a]:
            key = (s, squeeze[na], d)
            out.add(key)
            if new_spans is not None and t in spans and key not in new_spans:
                new_spans[key] = spans[t]
    fields = {
        "name": lts.name, "state_names": lts.state_names, "actions": actions,
        "transitions": tuple(sorted(out)), "end_states": lts.end_states, "state_spans": lts.state_spans,
        "transition_spans": new_spans, "span": lts.span, "is_property": lts.is_property,
    }
    fields.update(changes)
    return LTS(**fields)


MAX_REMAPPED = 1_000_000  # [transitions or actions] a relabelling or sharing may grow a machine to:
# chained sharing `{a,b}::{a,b}:: ... P` doubles both at each step (a one-to-one renaming of a larger
# machine is not refused: it does not grow it)
_BYTES_PER_TRANSITION = 200  # [bytes] a transition key in the set, its tuple and its share of the sort


def _bound(lts: LTS, new_actions: Sequence[str], action_map: Sequence[Sequence[int]]) -> None:
    """Refuse, with a positioned state-explosion error, a remapping past MAX_REMAPPED transitions or
    actions, or past the memory budget: before any of it is built."""
    made = sum(len(action_map[a]) for _, a, _ in lts.transitions)
    grows = made > len(lts.transitions) or len(new_actions) > len(lts.actions)
    if grows and (made > MAX_REMAPPED or len(new_actions) > MAX_REMAPPED):
        from ..diagnostics import StateExplosionError

        raise StateExplosionError([error(
            "state_explosion", f"{_short(lts.name)}: sharing or relabelling would make {made:,} "
            f"transitions over {len(new_actions):,} actions, more than {MAX_REMAPPED:,}",
            lts.span or Span.unknown(), hint="share or relabel over fewer labels")])
    if made > 100_000:  # small machines never look at the memory
        from . import budget

        budget.check(lts.name, lts.span, f"{made:,} transitions to relabel",
                     extra=made * _BYTES_PER_TRANSITION)


def _short(name: str) -> str:
    """A machine's name for a message: a chain of 500 prefixes is cut to its ends."""
    return name if len(name) <= 60 else f"{name[:28]}...{name[-28:]}"


# ---- relabelling ---------------------------------------------------------------------------------

def relabel(lts: LTS, pairs: Sequence[tuple[str, str]]) -> LTS:
    """`P/{new/old, ...}`: rename by exact label or longest boundary prefix (one-to-many copies edges).

    An old label mapped to several new ones keeps the first in place and appends the others to the
    alphabet (in pair order), each a copy of the old action's transitions; labels that coincide after
    renaming (many-to-one) merge into the first one's index, as LTSA's `relabel` does.

    >>> from fsmlang.model.lts import lts_from_labelled
    >>> p = lts_from_labelled("P", ["0", "1"], [(0, "a.x", 1), (1, "b", 0)])
    >>> relabel(p, [("c", "a")]).alphabet
    ('c.x', 'b')
    """
    table: dict[str, list[str]] = {}
    for new, old in pairs:
        news = table.setdefault(old, [])
        if new not in news:
            news.append(new)
    new_actions: list[str] = [TAU]
    action_map: list[list[int]] = [[0]]
    extras: list[tuple[int, str]] = []  # (old index, additional new label), appended after the alphabet
    for i, label in enumerate(lts.actions[1:], start=1):
        if label in table:
            news, suffix = table[label], ""
        else:
            p = _maximal_prefix(label, table)
            news, suffix = (table[p], label[len(p):]) if p is not None else ([label], "")
        new_actions.append(news[0] + suffix)
        action_map.append([i])
        extras.extend((i, n + suffix) for n in news[1:])
    for i, label in extras:
        action_map[i].append(len(new_actions))
        new_actions.append(label)
    return _remap(lts, new_actions, action_map)


# ---- hiding --------------------------------------------------------------------------------------

def _hide_where(lts: LTS, visible: Sequence[bool]) -> LTS:
    """Turn every action whose `visible` flag is False into tau and drop it from the alphabet (`dohiding`)."""
    new_actions: list[str] = [TAU]
    action_map: list[list[int]] = [[0]]
    for i, label in enumerate(lts.actions[1:], start=1):
        if visible[i]:
            action_map.append([len(new_actions)])
            new_actions.append(label)
        else:
            action_map.append([0])
    return _remap(lts, new_actions, action_map)


def hide(lts: LTS, labels: Iterable[str]) -> LTS:
    """`P\\{a, b}`: actions equal to or under a hidden label become tau (LTSA's `conceal`)."""
    pool = frozenset(labels)
    return _hide_where(lts, [True] + [not covered_by(a, pool) for a in lts.actions[1:]])


def interface(lts: LTS, labels: Iterable[str]) -> LTS:
    """`P@{a, b}`: every action not equal to or under one of `labels` becomes tau (LTSA's `expose`)."""
    pool = frozenset(labels)
    return _hide_where(lts, [True] + [covered_by(a, pool) for a in lts.actions[1:]])


# ---- labelling and sharing -----------------------------------------------------------------------

def prefix(lts: LTS, label: str) -> LTS:
    """`a:P`: every visible action x becomes `a.x`; tau stays tau; the name becomes `a:P` (`prefixLabels`)."""
    actions = (TAU, *(f"{label}.{a}" for a in lts.actions[1:]))
    return _remap(lts, actions, [[i] for i in range(len(actions))], name=f"{label}:{lts.name}")


def share(lts: LTS, labels: Sequence[str]) -> LTS:
    """`{a, b}::P`: one copy of P's alphabet per prefix, each transition copied for each (`addAccess`).

    The alphabet is tau, then a.x for every x, then b.x for every x, ... (prefixes in the given order).
    """
    prefixes = list(dict.fromkeys(labels))
    if not prefixes:
        return lts
    visible = lts.actions[1:]
    n = len(visible)
    actions = [TAU] + [f"{p}.{a}" for p in prefixes for a in visible]
    action_map = [[0]] + [[j * n + k for j in range(len(prefixes))] for k in range(1, n + 1)]
    name = "{" + ",".join(prefixes) + "}::" + lts.name
    return _remap(lts, actions, action_map, name=name)


# ---- alphabet extension and priority -------------------------------------------------------------

def extend_alphabet(lts: LTS, actions: Iterable[str]) -> LTS:
    """`P + {x, y}`: add actions to the alphabet (after the existing ones) without adding transitions."""
    extra = [a for a in dict.fromkeys(actions) if a not in lts.actions and a != TAU]
    if not extra:
        return lts
    new_actions = (*lts.actions, *extra)
    return _remap(lts, new_actions, [[i] for i in range(len(lts.actions))])


def priority(lts: LTS, actions: Iterable[str], high: bool) -> LTS:
    """`P << {a}` (high) keeps only the high actions where one is enabled; `P >> {a}` (low) keeps the low
    ones only where nothing else is enabled (tau counts as high under `>>`, as low under `<<`).

    Actions are matched like hiding (equal or under a label). As in LTSA, priority is applied while
    composing, so the result is the one-component composition: only states reachable under priority,
    numbered as LTSA's composition numbers them.
    """
    from .compose import parallel

    return parallel([lts], lts.name, priority=frozenset(actions), priority_low=not high)


# ---- properties ----------------------------------------------------------------------------------

def make_property(lts: LTS) -> LTS:
    """`property P`: every alphabet action a state does not allow leads to ERROR; END is dropped.

    LTSA requires a property to be deterministic; a state with two successors on one action, or a
    tau move, is reported as an FsmlangError at the property's span.
    """
    seen: dict[tuple[int, int], int] = {}
    for s, a, d in lts.transitions:
        if a == 0:  # tau (a hidden action): LTSA refuses the property too
            raise FsmlangError([error(
                "property_tau",
                f"property {lts.name} must be deterministic: state {lts.state_name(s)} has a tau "
                f"transition (to {lts.state_name(d)}); a property cannot hide its actions",
                lts.span or Span.unknown(),
            )])
        if (s, a) in seen:
            where = lts.span or Span.unknown()
            raise FsmlangError([error(
                "nondeterminism",
                f"property {lts.name} must be deterministic: state {lts.state_name(s)} has two "
                f"transitions on '{lts.actions[a]}' "
                f"(to {lts.state_name(seen[s, a])} and {lts.state_name(d)})",
                where,
            )])
        seen[(s, a)] = d
    extra = [(s, a, ERROR) for s in range(lts.n_states) for a in range(1, len(lts.actions))
             if (s, a) not in seen]
    transitions = tuple(sorted((*lts.transitions, *extra)))
    return LTS(lts.name, lts.state_names, lts.actions, transitions, frozenset(), lts.state_spans,
               lts.transition_spans, lts.span, True)


# ---- reachability --------------------------------------------------------------------------------

def reachable_part(lts: LTS) -> LTS:
    """The states reachable from 0, renumbered as LTSA's `EventState.reachable` does
    (fsmlang.model.lts.ltsa_reachable_order: successors in transition order)."""
    order = ltsa_reachable_order([[d for _, d in moves] for moves in lts.out_table()])
    number = {old: new for new, old in enumerate(order)}
    if len(number) == lts.n_states and all(number[i] == i for i in range(lts.n_states)):
        return lts
    old_of = sorted(number, key=number.__getitem__)

    def move(d: int) -> int:
        return ERROR if d == ERROR else number[d]

    transitions = tuple(sorted((number[s], a, move(d)) for s, a, d in lts.transitions if s in number))
    spans = lts.transition_spans
    new_spans = ({(number[s], a, move(d)): sp for (s, a, d), sp in spans.items() if s in number}
                 if spans else None)
    return LTS(
        lts.name,
        tuple(lts.state_names[o] for o in old_of),
        lts.actions,
        transitions,
        frozenset(number[e] for e in lts.end_states if e in number),
        tuple(lts.state_spans[o] for o in old_of) if lts.state_spans else None,
        new_spans,
        lts.span,
        lts.is_property,
    )
