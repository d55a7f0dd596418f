"""Explicit-state search of a system: reachable states, deadlocks and ERROR, with LTSA's shortest traces.

The breadth-first exploration itself is `fsmlang.model.compose.explore` (whole layers at a time on
packed integer states, parent pointers, interned actions); this module reads its answer: the counts
LTSA prints, the deadlock states, which property went to ERROR first and on which trace, and which of
the two LTSA's own breadth-first search meets first (its verdict).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import field
from typing import TYPE_CHECKING

from ..limits import Limits, active
from ..model.lts import LTS
from ..model.product import Product
from ..records import record, seal

if TYPE_CHECKING:
    from ..model.stategraph import StateGraph

__all__ = ["PropertyViolation", "SearchResult", "as_product", "search"]


@record
class PropertyViolation:
    """A component that can reach ERROR, with the shortest trace that takes it there."""

    component: str
    trace: tuple[str, ...]
    is_property: bool
    # the product step into ERROR: source state id, action id, and the component's index
    src: int = -1
    act: int = -1
    machine: int = -1


@record
class SearchResult:
    """What the search found: LTSA's counts, deadlocks and ERROR reachability, each with a trace."""

    name: str
    states: int
    transitions: int
    depth: int
    deadlock_count: int
    deadlock_trace: tuple[str, ...] | None
    deadlock_state: str | None
    # the product state id of the first deadlock (LTSA's), for locating it; None without one
    deadlock_id: int | None
    violations: tuple[PropertyViolation, ...]
    # LTSA's verdict: "DEADLOCK" or "PROPERTY_VIOLATION" by what its BFS meets first, else "OK".
    verdict: str
    # The explored graph; None when analysis.sequential answered for a lone process.
    graph: StateGraph | None = field(repr=False, compare=False)
    # True when counts are those of a partial-order-reduced search (analysis/por.py)
    reduced: bool = False
    # False when the search stopped at the first deadlock (no ERROR possible): counts are partial
    complete: bool = True


seal(__name__)  # the records above get their methods, made at once


def as_product(system: LTS | Product) -> Product:
    """A Product view of a system: an LTS is the composition of itself alone."""
    if isinstance(system, Product):
        return system
    return Product((system,), system.name, span=system.span)


_DFS_BUDGET = 20_000  # states a depth-first hunt for a deadlock may visit before the reduced BFS


def _first_deadlock_result(product: Product, found: dict) -> SearchResult:
    """The SearchResult of a reduced depth-first search that stopped at its first deadlock."""
    from ..model.packed import PackedTables

    t = PackedTables(product)
    code = found["state"]
    parts = [t.names[i][int(t.decode(code, i)[0])] for i in range(t.k)]
    trace = tuple(t.actions[a] if t.visible[a] else "tau" for a in found["trace"])
    return SearchResult(
        name=product.name, states=found["states"], transitions=found["transitions"],
        depth=len(trace), deadlock_count=1, deadlock_trace=trace, deadlock_id=None,
        deadlock_state=parts[0] if t.k == 1 else "(" + ",".join(parts) + ")",
        violations=(), verdict="DEADLOCK", graph=None, reduced=True, complete=False)


def search(
    system: LTS | Product,
    *,
    record_edges: bool = True,
    max_states: int | None = None,
    limits: Limits | None = None,
    on_progress: Callable[[int, int, int], None] | None = None,
    reduction: str = "none",
) -> SearchResult:
    """Explore `system` breadth first and report deadlocks and ERROR as LTSA's safety check does.

    `on_progress(states, transitions, depth)` is called after each BFS layer; StateExplosionError
    is raised past the limits (`limits`, default the record in force, with `max_states` if given).
    Keep `record_edges` when progress checks or export follow.
    `reduction="por"` follows stubborn sets only where that is sound (no edges kept, no priority):
    the same deadlocks and violations, valid traces, smaller counts; where it finds both a deadlock
    and a violation the full search decides which LTSA meets first.
    """
    import numpy as np

    from ..model.explore import explore
    from .por import explore_reduced, first_deadlock, reduction_applies

    limits = (limits or active()).with_states(max_states)
    product = as_product(system)
    reduced = reduction == "por" and not record_edges and reduction_applies(product)
    g = None
    if reduced and not any(c.has_error for c in product.components):
        # (a hunt past the state bound gives up: the reduced BFS then stops at the bound)
        found = first_deadlock(product, budget=min(_DFS_BUDGET, limits.max_states + 1), limits=limits)
        if found is not None:
            return _first_deadlock_result(product, found)
    if reduced:
        g = explore_reduced(product, limits=limits, on_progress=on_progress)
        if len(g.deadlocks) and len(g.error_edges):
            g, reduced = None, False  # which comes first is a question of the full breadth-first order
    if g is None:
        g = explore(product, record_edges=record_edges, limits=limits, on_progress=on_progress)
    deadlock_trace = deadlock_state = deadlock_id = None
    first_dl: tuple[int, int] | None = None
    if len(g.deadlocks):
        d = int(g.deadlocks.min())  # ids are LTSA's queue order: the smallest is met first
        depth = g.depth_of(d)
        first_dl = (depth, d - g.layers[depth])
        deadlock_trace = tuple(g.action_names(g.trace_to(d)))
        deadlock_state = g.state_label(d)
        deadlock_id = d
    violations: list[PropertyViolation] = []
    if len(g.error_edges):
        machines = g.error_edges[:, 2]
        _, first_rows = np.unique(machines, return_index=True)
        for row in np.sort(first_rows).tolist():  # error edges are in queue order: LTSA's first first
            i = int(machines[row])
            src, act = int(g.error_edges[row, 0]), int(g.error_edges[row, 1])
            trace = tuple(g.action_names([*g.trace_to(src), act]))
            violations.append(PropertyViolation(g.tables.comp_names[i], trace, g.tables.is_property[i],
                                                 src, act, i))
    verdict = "OK"
    if first_dl is not None and (g.first_error is None or first_dl < g.first_error):
        verdict = "DEADLOCK"
    elif g.first_error is not None:
        verdict = "PROPERTY_VIOLATION"
    return SearchResult(
        name=product.name, states=g.n_states, transitions=g.n_transitions, depth=len(g.layers) - 2,
        deadlock_count=len(g.deadlocks), deadlock_trace=deadlock_trace, deadlock_state=deadlock_state,
        deadlock_id=deadlock_id,
        violations=tuple(violations), verdict=verdict, graph=g, reduced=reduced,
    )
