"""Where each step of a counterexample happens: the source position of its action and the state after it.

A trace is a path in the explored product; each step moves the components that take part in its action
(one local transition each), and the local transition a process wrote has a span. Reports place a
finding at its cause and each code-flow step at its own action with these.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..diagnostics import Span
from ..model.lts import ERROR
from ..model.product import Product
from ..records import record, seal

__all__ = ["Step", "path_to", "property_span", "step_span", "steps_along", "steps_in_lts",
           "steps_in_product",
           "steps_of_actions", "walk"]


@record
class Step:
    """One step of a counterexample: the action, the state it leads to and where the action is written."""

    action: str
    state: str
    span: Span | None


seal(__name__)  # the records above get their methods, made at once


def path_to(g, state: int) -> list[int]:
    """Product state ids of the shortest path from the start to `state`, both included."""
    out = [state]
    while state > 0:
        state = int(g.parent[state])
        out.append(state)
    out.reverse()
    return out


def walk(g, start: int, action_ids: Sequence[int]) -> list[int]:
    """The states visited from `start` taking `action_ids` in turn (the first matching edge each time;
    ERROR ends the walk)."""
    import numpy as np  # here: a lone process is checked without numpy

    if not g.has_edges:
        return [start]
    out = [start]
    cur = start
    for a in action_ids:
        lo, hi = g.edge_range(cur)
        hits = np.nonzero(g.edge_act[lo:hi] == a)[0]
        if not len(hits):
            break
        cur = int(g.edge_dst[lo + hits[0]])
        out.append(cur)
        if cur < 0:
            break
    return out


def _local(g, state: int) -> list[int]:
    """The components' local states in product state `state`."""
    t = g.tables
    row = g.codes[state: state + 1]
    return [int(t.decode(row, i)[0]) for i in range(t.k)]


def _local_span(comp, src: int, action: str, dst: int | None) -> Span | None:
    """The span of component `comp`'s transition src -action-> dst (any target when dst is None)."""
    spans = comp.transition_spans or {}
    try:
        a = comp.actions.index(action)
    except ValueError:
        return None
    if dst is not None:
        span = spans.get((src, a, dst))
        if span is not None:
            return span
    for s, aa, d in comp.transitions:
        if s == src and aa == a and (span := spans.get((s, aa, d))) is not None:
            return span
    return None


def step_span(g, src: int, act: int, dst: int) -> Span | None:
    """Where the action of the product step src -act-> dst is written: the moving process's prefix,
    a property's only when no process wrote it (dst -1 is ERROR)."""
    product: Product = g.product
    name = g.tables.actions[act]
    before = _local(g, src)
    after = _local(g, dst) if dst >= 0 else None
    found: list[tuple[bool, Span]] = []
    for local in g.tables.local[act]:
        i = local.machine
        comp = product.components[i]
        d = after[i] if after is not None else None
        span = _local_span(comp, before[i], name, d)
        if span is not None and span.line > 0:
            found.append((comp.is_property, span))
    found.sort(key=lambda x: x[0])  # processes first: properties only observe
    return found[0][1] if found else None


def steps_along(g, states: Sequence[int], action_ids: Sequence[int]) -> tuple[Step, ...]:
    """The steps of the path `states` (len(action_ids) + 1 ids, the last may be ERROR = -1)."""
    out = []
    for k, a in enumerate(action_ids):
        if k + 1 >= len(states):
            out.append(Step(g.action_names([a])[0], "?", None))
            continue
        src, dst = states[k], states[k + 1]
        label = "ERROR" if dst == ERROR else g.state_label(dst)
        out.append(Step(g.action_names([a])[0], label, step_span(g, src, a, dst)))
    return tuple(out)


def property_span(g, machine: int, action: str) -> Span | None:
    """Where property component `machine` mentions `action` (its line in the property)."""
    comp = g.product.components[machine]
    spans = comp.transition_spans or {}
    try:
        a = comp.actions.index(action)
    except ValueError:
        return comp.span
    for s, aa, d in comp.transitions:
        if aa == a and (span := spans.get((s, aa, d))) is not None and span.line > 0:
            return span
    return comp.span


def steps_of_actions(g, trace: Sequence[str], cycle: Sequence[str] = ()) -> tuple[Step, ...]:
    """The steps of a trace (then its cycle) given by action names, walked from the start of `g`;
    () when a name is not an action of the product or the walk leaves the explored edges."""
    index = {a: i for i, a in enumerate(g.tables.actions)}
    if any(a not in index for a in (*trace, *cycle)):
        return ()
    ids = [index[a] for a in (*trace, *cycle)]
    states = walk(g, 0, ids)
    if len(states) != len(ids) + 1:
        return ()
    return steps_along(g, states, ids)


def steps_in_lts(lts, trace: Sequence[str]) -> tuple[Step, ...]:
    """The steps of `trace` in one sequential LTS from its start (the first matching transition each
    time); () when the trace leaves the LTS."""
    spans = lts.transition_spans or {}
    index = {a: i for i, a in enumerate(lts.actions)}
    out = []
    cur = 0
    for name in trace:
        a = index.get(name)
        nxt = next(((s, aa, d) for s, aa, d in lts.transitions if s == cur and aa == a), None)
        if nxt is None:
            return ()
        out.append(Step(name, lts.state_name(nxt[2]), spans.get(nxt)))
        cur = nxt[2]
        if cur < 0:
            break
    return tuple(out)


def steps_in_product(product: Product, trace: Sequence[str], shown=None,
                     long_names: bool = False) -> tuple[Step, ...]:
    """The steps of `trace` (the actions' own names, hidden ones too) walked through `product`'s
    components from their start, without exploring the product: what an engine with no explicit
    graph (the BDD one) reports, placed as the explicit engine places its steps (the moving
    process's prefix; a property's only where no process wrote the action). `shown` names a step as
    the report prints it (hidden actions as tau); () when the trace leaves the product."""
    from ..model.naming import component_state_names

    comps = product.components
    names = [component_state_names(c, long_names or len(comps) == 1) for c in comps]
    moves = [_moves(c) for c in comps]
    local = [0] * len(comps)
    out = []
    for action in trace:
        found: list[tuple[bool, Span]] = []
        if action == "tau":  # a component's own hidden move: the first that has one here
            taking = [i for i in range(len(comps)) if moves[i][0].get((local[i], 0))][:1]
        else:  # every component with the action in its alphabet takes part
            taking = [i for i in range(len(comps)) if action in moves[i][1]]
        if not taking:
            return ()
        for i in taking:
            a = 0 if action == "tau" else moves[i][1][action]
            dsts = moves[i][0].get((local[i], a))
            if not dsts:
                return ()
            span = (comps[i].transition_spans or {}).get((local[i], a, dsts[0]))
            if span is not None and span.line > 0:
                found.append((comps[i].is_property, span))
            local[i] = dsts[0]
        found.sort(key=lambda x: x[0])  # processes first: properties only observe
        error = any(s == ERROR for s in local)
        label = "ERROR" if error else \
            names[0][local[0]] if len(comps) == 1 else "(" + ",".join(
                names[i][s] for i, s in enumerate(local)) + ")"
        out.append(Step(shown(action) if shown else action, label, found[0][1] if found else None))
        if error:
            break
    return tuple(out)


def _moves(lts) -> tuple[dict[tuple[int, int], list[int]], dict[str, int]]:
    """(state, action id) -> the states it leads to, in transition order; and action name -> id
    (tau left out: it is no shared action)."""
    table: dict[tuple[int, int], list[int]] = {}
    for s, a, d in lts.transitions:
        table.setdefault((s, a), []).append(d)
    return table, {a: i for i, a in enumerate(lts.actions) if i > 0}
