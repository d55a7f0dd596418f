"""One BFS chunk's successors interned in compiled code (numba): the explicit engine's hot loop.

The numpy CodeTable answers the same question in several vectorised passes (hash, probe rounds,
sort, unique); on large layers those passes are bound by memory traffic, so big chunks of one-word
codes come here instead: one counting sort of the edges by source (stable, so LTSA's edge order),
then one probe per edge into the same open-addressing table, with the same hash, so that either
path may continue what the other began. Imported only for large searches (numba costs ~0.5 s).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["intern_chunk"]

_MUL = np.uint64(0x9E3779B97F4A7C15)
_SHIFT = np.uint64(31)


@njit(cache=True, nogil=True)
def _intern(rows, dst, err, m, slots, slot_ids, codes, n, want_ids):  # pragma: no cover - compiled
    n_edges = len(rows)
    start = np.zeros(m + 1, np.int64)
    for e in range(n_edges):
        start[rows[e] + 1] += 1
    for r in range(m):
        start[r + 1] += start[r]
    order = np.empty(n_edges, np.int64)
    for e in range(n_edges):  # stable counting sort: within a source, emission order
        r = rows[e]
        order[start[r]] = e
        start[r] += 1
    mask = np.uint64(len(slots) - 1)
    ids = np.empty(n_edges if want_ids else 0, np.int64)
    first_edge = np.empty(n_edges, np.int64)
    n_new = 0
    fresh_before_error = -1
    for k in range(n_edges):
        e = order[k]
        if err[e] >= 0:
            if fresh_before_error < 0:
                fresh_before_error = n_new
            if want_ids:
                ids[k] = -1
            continue
        key = dst[e]
        ident = -1
        h = np.uint64(key) * _MUL
        h ^= h >> _SHIFT
        p = np.int64(h & mask)
        while True:
            s = slots[p]
            if s == -1:  # absent: the next id, in the order of first edges
                ident = n + n_new
                slots[p] = key
                slot_ids[p] = ident
                codes[ident] = key
                first_edge[n_new] = e
                n_new += 1
                break
            if s == key:
                if want_ids:  # a second cache miss, paid only when edges are kept
                    ident = slot_ids[p]
                break
            p = (p + 1) & np.int64(mask)
        if want_ids:
            ids[k] = ident
    return order, ids, first_edge[:n_new], fresh_before_error


def intern_chunk(table, rows: np.ndarray, dst: np.ndarray, err: np.ndarray, m: int, want_ids: bool):
    """Intern the one-word successor codes `dst` of a chunk of `m` rows into `table` (a CodeTable).

    Returns (order, ids, first_edge, fresh): `order` sorts the edges by source in LTSA's order,
    `ids[k]` is the id of edge order[k]'s target (-1 for ERROR; empty unless `want_ids`),
    `first_edge` the emission index of each new state's first edge (new ids are consecutive from the
    old `table.n`), `fresh` the number of new states met before the first ERROR edge (-1: none).
    """
    table.reserve(table.n + len(rows))
    order, ids, first_edge, fresh = _intern(
        rows.astype(np.int64, copy=False), dst[:, 0], err, m, table.slots, table.slot_ids,
        table.codes[:, 0], table.n, want_ids)
    table.n += len(first_edge)
    return order, ids, first_edge, int(fresh)
