"""Parallel composition (LTSA's `||`) on integer-encoded product states, explored breadth first with numpy.

Semantics (LTSA's `Analyser`): an action in several alphabets happens only when every component having
it in its alphabet takes it jointly; other actions interleave; tau never synchronises; a step on which
some component goes to ERROR leads the composite to ERROR (-1, not a state, but the transition counts);
a state without successors is END when LTSA's rule says so (every terminating component at its END
state, and the alphabets of the non-terminating ones contained in those of the terminating ones),
and all END states are one state, as in LTSA's composition. Priority (`<<` / `>>`) prunes the eligible
joint actions of each state exactly as `Analyser.eligibleTransitions` does.

A product state is a mixed-radix number over the components' local states, packed in as few int64
words as the sizes allow; the reachable states are interned in an open-addressing hash table kept in
numpy arrays, and a whole BFS layer is expanded at once, one global action at a time.

Composite state names are the components' state names in composition order, comma separated in
parentheses: "(OFF,WANDER)", a state the spec never names by its number in its component ("(3,BIN)",
see fsmlang.model.naming; `Product(long_names=True)` keeps the path-like names); numbering follows
LTSA's composition (see `parallel`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .explore import explore
from .lts import ERROR, LTS
from .product import DEFAULT_MAX_STATES, Product
from .stategraph import StateGraph

__all__ = ["DEFAULT_MAX_STATES", "Product", "StateGraph", "explore", "materialise", "parallel"]


# ---- materialisation -----------------------------------------------------------------------------

def _ltsa_numbering(graph: StateGraph) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """Renumber the reached states as LTSA's composition does; returns (number, src, act, dst, n).

    LTSA's hash-backed stack: a state is numbered when it first reaches the top; then its successors
    not yet seen are pushed in eligible-transition order (tau first, ascending composed action, the
    alternatives of one action in generation order); a seen state is never pushed again. Every END
    state after the first takes the first one's number.
    """
    src, act, dst = graph.edge_sources(), graph.edge_act, graph.edge_dst
    if graph.tables.visible[1:].size and not graph.tables.visible[1:].all():
        order = np.lexsort((act, src))  # stable: alternatives keep their generation order
        src, act, dst = src[order], act[order], dst[order]
    n = graph.n_reached
    ptr = graph.edge_start.tolist()  # (sorting within each source keeps the sources' ranges)
    succ = dst.tolist()
    is_end = bytearray(n)
    for e in graph.ends.tolist():
        is_end[e] = 1
    number = [-1] * n
    seen = bytearray(n)
    seen[0] = 1
    stack = [0]
    count = 0
    end_number = -1
    while stack:
        v = stack[-1]
        if number[v] >= 0:
            stack.pop()
            continue
        if is_end[v] and end_number >= 0:
            number[v] = end_number
            continue
        number[v] = count
        if is_end[v]:
            end_number = count
        count += 1
        for j in range(ptr[v], ptr[v + 1]):
            d = succ[j]
            if d >= 0 and not seen[d]:
                seen[d] = 1
                stack.append(d)
    return np.asarray(number, dtype=np.int64), src, act, dst, count


# [bytes] the peak memory materialising one transition takes (its tuple, its share of the state names
# and the numpy temporaries): 317 measured on the 4,718,592 transitions of 2^18 interleaved states
LTS_BYTES_PER_TRANSITION = 330
_TUPLE_ROWS = 1 << 18  # transitions made into tuples at once


def materialise(graph: StateGraph, name: str | None = None) -> LTS:
    """The explored product as an LTS numbered like LTSA's composition, hiding applied afterwards."""
    from . import ops

    if not graph.has_edges:
        raise ValueError("materialise needs a StateGraph explored with record_edges=True")
    from ..limits import active

    limits = active()
    product = graph.product
    n_edges = len(graph.edge_dst)
    doing = f"{len(graph.codes):,} states and {n_edges:,} transitions to build as an LTS"
    # the LTS holds its transitions as Python tuples: the budget covers them before they are made
    limits.check(product.name, product.span, doing, LTS_BYTES_PER_TRANSITION * n_edges)
    t = graph.tables
    number, src, act, dst, n = _ltsa_numbering(graph)
    limits.check_time(product.name, product.span, doing)  # (and between the steps below)
    old_of = np.full(n, -1, dtype=np.int64)
    old_of[number[::-1]] = np.arange(len(number))[::-1]  # the smallest old id of each new number
    cols = [np.asarray(t.names[i], dtype=object)[t.decode(graph.codes[old_of], i)] for i in range(t.k)]
    names = ["(" + ",".join(parts) + ")" for parts in zip(*cols)] if t.k > 1 else [str(x) for x in cols[0]]
    limits.check_time(product.name, product.span, doing)
    ns = number[src]
    nd = np.where(dst >= 0, number[np.maximum(dst, 0)], ERROR)
    trip = np.unique(np.stack([ns, act.astype(np.int64), nd], axis=1), axis=0)
    ends = frozenset(int(number[e]) for e in graph.ends[:1].tolist())
    made: list[tuple[int, int, int]] = []
    for c0 in range(0, len(trip), _TUPLE_ROWS):  # in slices, the clock looked at between them
        limits.check_time(product.name, product.span, doing)
        made.extend(map(tuple, trip[c0:c0 + _TUPLE_ROWS].tolist()))
    transitions = tuple(made)
    del made
    limits.check_time(product.name, product.span, doing)
    lts = LTS(name or product.name, tuple(names), t.actions, transitions, ends, span=product.span)
    if product.hidden is not None:
        lts = ops.interface(lts, product.hidden) if product.expose else ops.hide(lts, product.hidden)
    return lts


def parallel(components: Sequence[LTS], name: str, **options) -> LTS:
    """LTSA's `||` of `components`, materialised (options as `Product`: hidden, expose, priority, ...).

    States are numbered as LTSA's composition numbers them, so counts and exports agree with LTSA;
    state names are the components' state names, e.g. "(OFF,WANDER)".
    """
    max_states = options.pop("max_states", None)  # (None: the limits in force)
    product = Product(tuple(components), name, **options)
    return materialise(explore(product, record_edges=True, max_states=max_states), name)
