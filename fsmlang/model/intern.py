"""Interning a chunk's successor codes in the state table: new states numbered in LTSA's queue order."""

from __future__ import annotations

import numpy as np

from .lts import ERROR
from .statetable import CodeTable, unique_first

__all__ = ["intern_compiled", "intern_sorted", "intern_unsorted"]


def intern_compiled(table: CodeTable, rows, act, dst, err, c0: int, parent: list, via: list,
                     m: int, record_edges: bool):
    """`intern_sorted`'s answer from the compiled kernel (act and ids are None without edges)."""
    from .internjit import intern_chunk

    order, ids, first_edge, fresh = intern_chunk(table, rows, dst, err, m, record_edges)
    if len(first_edge):
        parent.append(rows[first_edge] + c0)
        via.append(act[first_edge].astype(np.int32))
    err_rows = None
    if fresh >= 0:
        bad = order[err[order] >= 0]
        err_rows = (rows[bad] + c0, act[bad], err[bad], fresh)
    if not record_edges:
        return None, None, err_rows
    return act[order], ids, err_rows


def intern_sorted(table: CodeTable, rows, act, dst, err, c0: int, parent: list, via: list):
    """Intern a chunk's successors with every edge kept: edges sorted by source in LTSA's order.

    Returns (act, dst ids (ERROR = -1), error rows or None) for the chunk's edges sorted by source;
    new states get ids in the order of their first edge, their parent and action appended to
    `parent` and `via`.
    """
    # stable by source: each action's edges were emitted in row order, actions in LTSA's order
    order = np.argsort(rows, kind="stable")
    rows, act, dst, err = rows[order], act[order], dst[order], err[order]
    src = rows + c0
    ok = err < 0
    ids = np.full(len(rows), ERROR, dtype=np.int64)
    n_before = table.n
    if ok.any():
        okidx = np.flatnonzero(ok)
        uniq, first, inv = unique_first(dst[okidx])
        found = table.lookup(uniq)
        miss = np.flatnonzero(found < 0)
        if len(miss):
            miss = miss[np.argsort(first[miss], kind="stable")]  # in order of their first edge
            found[miss] = table.add(uniq[miss])
            first_edge = okidx[first[miss]]
            parent.append(src[first_edge])
            via.append(act[first_edge].astype(np.int32))
        ids[okidx] = found[inv]
    err_rows = None
    if not ok.all():
        bad = np.flatnonzero(~ok)
        prior = ids[: bad[0]]
        fresh = len(np.unique(prior[prior >= n_before]))
        err_rows = (src[bad], act[bad], err[bad], fresh)
    return act, ids, err_rows


def intern_unsorted(table: CodeTable, rows, act, dst, err, c0: int, parent: list, via: list):
    """Intern a chunk's successors when edges are not kept: only the new states are ordered.

    An edge's place in LTSA's order is (row, emission index), so the new states, in the order of
    their first edge, come from sorting only the edges that lead outside the table. Returns the
    error rows (in that order) or None.
    """
    n_edges = len(rows)
    ok = err < 0
    all_ok = bool(ok.all())
    okidx = np.arange(n_edges) if all_ok else np.flatnonzero(ok)
    cand = okidx[~table.contains(dst[okidx])]
    first_key = None
    if len(cand):
        key = rows[cand] * n_edges + cand
        order = np.argsort(key)
        cand, key = cand[order], key[order]
        _, first, _ = unique_first(dst[cand])
        first.sort()
        edges = cand[first]
        table.add(dst[edges])
        parent.append(rows[edges] + c0)
        via.append(act[edges].astype(np.int32))
        first_key = key[first]
    if all_ok:
        return None
    bad = np.flatnonzero(~ok)
    bkey = rows[bad] * n_edges + bad
    bad = bad[np.argsort(bkey)]
    fresh = 0 if first_key is None else int(np.searchsorted(first_key, rows[bad[0]] * n_edges + bad[0]))
    return rows[bad] + c0, act[bad], err[bad], fresh
