"""Breadth-first exploration of a Product on integer-encoded states (LTSA's Analyser, layer by layer).

A product state is a mixed-radix number over the components' local states (packed.py); reachable
states are interned in a numpy hash table (statetable.py, intern.py) and a whole BFS layer is expanded
at once, one global action at a time (expand.py). Parent pointers give shortest traces (stategraph.py).
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from ..diagnostics import Span, StateExplosionError, error
from ..limits import Limits, active
from .edgestore import EdgeStore
from .expand import expand
from .intern import intern_compiled, intern_sorted, intern_unsorted
from .packed import PackedTables
from .product import Product
from .stategraph import StateGraph
from .statetable import CodeTable

__all__ = ["EdgeFilter", "explore"]

_CHUNK = 1 << 19                 # frontier rows expanded together (bounds the temporary arrays)
_CHUNK_EDGES = 1 << 21           # edges expanded together, at most (bounds them for wide products)
_CHUNK_SECONDS = 0.25            # [s] a chunk's expected time under a time limit, at most
_MIN_CHUNK_EDGES = 1 << 16       # edges expanded together, at least (a chunk's fixed cost is paid per
                                 # action: smaller chunks would spend the time limit on it)
JIT_EDGES = 1 << 16              # chunks with this many edges are interned by compiled code

# (tables, the chunk's packed states, edge rows, actions, ERROR machines) -> which edges to follow
EdgeFilter = Callable[[PackedTables, np.ndarray, np.ndarray, np.ndarray, np.ndarray], np.ndarray]


def explore(
    product: Product,
    *,
    record_edges: bool = True,
    max_states: int | None = None,
    limits: Limits | None = None,
    on_progress: Callable[[int, int, int], None] | None = None,
    edge_filter: EdgeFilter | None = None,
) -> StateGraph:
    """Breadth-first reachability of `product`, whole layers at a time.

    New states are numbered in LTSA's BFS queue order: within a layer by their first incoming edge,
    edges ordered by (source, tau and hidden actions first, action, LTSA's alternative order). Raises
    StateExplosionError past the limits (`limits`, default the record in force, with `max_states` if
    given), looked at before every chunk of the frontier; `on_progress(states, transitions, depth)`
    after each layer.
    `edge_filter(tables, codes, rows, actions, errors)` -> a mask of the edges to follow (a reduced search,
    analysis/por.py); states without any successor are found before it applies.
    """
    limits = (limits or active()).with_states(max_states)
    max_states = limits.max_states
    t = PackedTables(product, limits)
    table = CodeTable(t.n_words)
    n_trans = 0

    def spent(extra: int) -> None:  # the memory budget and the clock, before each large allocation
        limits.check(product.name, product.span,
                     f"{table.n:,} states reached, {n_trans:,} transitions", extra)

    table.on_grow = spent
    per_row = 0  # [bytes] of edge arrays per frontier row, the largest seen so far
    table.add(t.start_code())
    parent = [np.array([-1], dtype=np.int64)]
    via = [np.array([0], dtype=np.int32)]
    layers = [0, 1]
    deadlocks, ends = [], []
    errors = []
    first_error: tuple[int, int] | None = None
    edges = EdgeStore(np.int16 if t.n_actions < 32000 else np.int32) if record_edges else None
    lo, hi = 0, 1
    chunks = _Chunks(limits)
    while lo < hi:
        c1 = lo
        while c1 < hi:
            c0, c1 = c1, min(hi, c1 + chunks.rows())
            began = time.monotonic()
            codes = table.codes[c0:c1]
            # expanding makes the chunk's edges and a few copies: the budget must hold them, as
            # estimated from the previous chunk's bytes per frontier row
            spent(3 * per_row * (c1 - c0))
            rows, act, dst, err = expand(t, codes)
            n_trans += len(rows)
            per_row = max(per_row, (rows.nbytes + act.nbytes + dst.nbytes + err.nbytes) // (c1 - c0))
            spent(3 * (rows.nbytes + act.nbytes + dst.nbytes + err.nbytes))
            has_succ = np.zeros(c1 - c0, dtype=bool)
            has_succ[rows] = True
            stuck = np.flatnonzero(~has_succ)
            n_before = table.n
            if len(stuck):
                end = t.is_end(codes[stuck])
                ends.append(stuck[end] + c0)
                deadlocks.append(stuck[~end] + c0)
            if edge_filter is not None:
                keep = edge_filter(t, codes, rows, act, err)
                n_trans -= len(rows) - int(keep.sum())  # transitions counts the edges followed
                rows, act, dst, err = rows[keep], act[keep], dst[keep], err[keep]
            if t.n_words == 1 and len(rows) >= JIT_EDGES:
                e_act, ids, err_rows = intern_compiled(table, rows, act, dst, err, c0, parent, via,
                                                       c1 - c0, record_edges)
                if edges is not None:
                    edges.append(rows, c1 - c0, e_act, ids)
            elif edges is not None:
                e_act, ids, err_rows = intern_sorted(table, rows, act, dst, err, c0, parent, via)
                edges.append(rows, c1 - c0, e_act, ids)
            else:
                err_rows = intern_unsorted(table, rows, act, dst, err, c0, parent, via)
            if table.n > max_states:
                raise StateExplosionError([error(
                    "state_explosion",
                    f"{product.name}: more than {max_states:,} states (explored {c1:,} states to "
                    f"depth {len(layers) - 2}, {table.n:,} states reached, {n_trans:,} transitions)",
                    product.span or Span.unknown(),
                    hint="raise --max-states, or compose smaller parts and hide or minimise them",
                )])
            chunks.measured(c1 - c0, len(rows), time.monotonic() - began)
            if err_rows is not None:
                bad_src, bad_act, bad_err, fresh = err_rows
                if first_error is None:
                    # LTSA enqueues ERROR once, after the new states whose first edge precedes its own
                    first_error = (len(layers) - 1, (n_before - hi) + fresh)
                errors.append(np.stack([bad_src, bad_act.astype(np.int64),
                                        bad_err.astype(np.int64)], axis=1))
        lo, hi = hi, table.n
        layers.append(hi)
        if on_progress is not None:
            on_progress(hi, n_trans, len(layers) - 2)
    layers.pop()  # the last layer bound repeats: no new states
    if edges is not None:  # joining the edges needs room for their offsets
        spent(edges.joining_bytes)
    start, act, dst = edges.joined() if edges is not None else (None, None, None)

    def cat(xs, dt):
        return np.concatenate(xs) if xs else np.zeros(0, dtype=dt)
    err_arr = np.concatenate(errors) if errors else np.zeros((0, 3), dtype=np.int64)
    return StateGraph(
        product=product, tables=t, codes=table.codes[: table.n],
        parent=np.concatenate(parent), via=np.concatenate(via), layers=layers,
        deadlocks=cat(deadlocks, np.int64), ends=cat(ends, np.int64), n_transitions=n_trans,
        error_edges=err_arr, first_error=first_error,
        edge_start=start, edge_act=act, edge_dst=dst,
    )


class _Chunks:
    """The size of the next chunk of the frontier: at most _CHUNK rows and about _CHUNK_EDGES edges,
    and under a time limit about _CHUNK_SECONDS of work, so the clock and the memory are looked at
    often enough however wide the product (the states' numbering does not depend on the chunks)."""

    def __init__(self, limits: Limits) -> None:
        self.timed = limits.deadline is not None
        self.edges_per_row = 0.0     # the most seen
        self.seconds_per_edge = 0.0  # the last measured on a chunk of some size

    def rows(self) -> int:
        """Rows to expand next."""
        edges = float(_CHUNK_EDGES)
        if self.timed and self.seconds_per_edge > 0:
            edges = max(_MIN_CHUNK_EDGES, min(edges, _CHUNK_SECONDS / self.seconds_per_edge))
        if self.edges_per_row <= 0:
            return _CHUNK
        return int(max(1, min(_CHUNK, edges // self.edges_per_row)))

    def measured(self, rows: int, edges: int, seconds: float) -> None:
        """A chunk of `rows` rows gave `edges` edges in `seconds`."""
        if edges:
            self.edges_per_row = max(self.edges_per_row, edges / rows)
        if edges >= 4096:  # (a smaller chunk's time is mostly overhead)
            self.seconds_per_edge = seconds / edges
