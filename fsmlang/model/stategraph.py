"""The result of a breadth-first exploration: reached states in LTSA's queue order, with parents."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from .lts import TAU
from .packed import PackedTables
from .product import Product

__all__ = ["StateGraph"]


@dataclass
class StateGraph:
    """The reachable part of a product, in LTSA's breadth-first queue order.

    State ids are BFS order (id 0 the start); `layers[d]:layers[d+1]` is depth d. For each state the
    first edge that reached it (`parent`, `via`); `deadlocks` and `ends` list the states without
    successors (not END / END). `error_edges` are (src, action, machine) rows, machine the first
    component that went to ERROR, in queue order. When edges were recorded, `edge_act/edge_dst`
    hold every transition (dst -1 = ERROR) sorted by source and, within a source, LTSA's order;
    state s's are `edge_start[s]:edge_start[s + 1]` (offsets, a CSR index: no source per edge).
    """

    product: Product
    tables: PackedTables
    codes: np.ndarray
    parent: np.ndarray
    via: np.ndarray
    layers: list[int]
    deadlocks: np.ndarray
    ends: np.ndarray
    n_transitions: int
    error_edges: np.ndarray
    # (depth, position within that depth's queue) of LTSA's ERROR node, when ERROR is reachable
    first_error: tuple[int, int] | None
    edge_start: np.ndarray | None = None
    edge_act: np.ndarray | None = None
    edge_dst: np.ndarray | None = None

    @property
    def n_reached(self) -> int:
        """Distinct product states reached (END states not merged)."""
        return len(self.parent)

    @property
    def n_states(self) -> int:
        """LTSA's state count: END states count once, ERROR not at all."""
        return self.n_reached - max(0, len(self.ends) - 1)

    @property
    def has_edges(self) -> bool:
        """Whether the search recorded every edge (progress, export and synthesis need them)."""
        return self.edge_start is not None

    def edge_sources(self) -> np.ndarray:
        """Each edge's source state (one int32 an edge, made on demand: the graph keeps offsets)."""
        if self.edge_start is None:
            raise ValueError("this StateGraph was explored without record_edges=True")
        return np.repeat(np.arange(self.n_reached, dtype=np.int32), np.diff(self.edge_start))

    def edge_range(self, state: int) -> tuple[int, int]:
        """The indices lo:hi of `state`'s edges in edge_act/edge_dst."""
        start = self.edge_start
        if start is None:
            raise ValueError("this StateGraph was explored without record_edges=True")
        return int(start[state]), int(start[state + 1])

    def depth_of(self, state: int) -> int:
        """The BFS depth (shortest trace length) of a state."""
        return int(np.searchsorted(np.asarray(self.layers), state, side="right") - 1)

    def trace_to(self, state: int) -> list[int]:
        """Action ids of the shortest path from the start to `state` (LTSA's BFS tree)."""
        out: list[int] = []
        while state > 0:
            out.append(int(self.via[state]))
            state = int(self.parent[state])
        out.reverse()
        return out

    def action_names(self, ids: Iterable[int], hide: bool = True) -> list[str]:
        """Action names for ids; hidden actions read 'tau' when `hide` (as LTSA's composed traces do)."""
        acts, vis = self.tables.actions, self.tables.visible
        return [acts[a] if (vis[a] or not hide) else TAU for a in ids]

    def state_label(self, state: int) -> str:
        """The composite state name: component state names in parentheses (a lone component's name
        as it is, as `materialise` names it)."""
        t = self.tables
        row = self.codes[state: state + 1]
        parts = [t.names[i][int(t.decode(row, i)[0])] for i in range(t.k)]
        return parts[0] if t.k == 1 else "(" + ",".join(parts) + ")"
