"""The transitions out of a chunk of packed product states, in LTSA's order (one BFS layer at once)."""

from __future__ import annotations

import numpy as np

from .lts import ERROR
from .packed import LocalMoves, PackedTables

__all__ = ["LocalStates", "expand"]


class LocalStates:
    """Each component's local states in a chunk of packed codes, decoded once on first use."""

    def __init__(self, t: PackedTables, codes: np.ndarray):
        self.t, self.codes = t, codes
        self._cache: dict[int, np.ndarray] = {}

    def __call__(self, i: int) -> np.ndarray:
        if i not in self._cache:
            self._cache[i] = self.t.decode(self.codes, i)
        return self._cache[i]


def _enabled_rows(t: PackedTables, loc: LocalStates) -> list[np.ndarray | None]:
    """For each visible or hidden joint action, the rows where every participant can take it."""
    enabled: list[np.ndarray | None] = [None] * t.n_actions
    for g in range(1, t.n_actions):
        parts = t.local[g]
        if not parts:
            continue
        rows = None
        for p in sorted(parts, key=lambda q: len(q.targets)):
            if rows is None:
                rows = np.flatnonzero(p.count[loc(p.machine)] > 0)
            else:
                rows = rows[p.count[loc(p.machine)[rows]] > 0]
            if len(rows) == 0:
                break
        if rows is not None and len(rows):
            enabled[g] = rows
    return enabled


def _priority_masks(t: PackedTables, m: int, enabled, tau_rows):
    """LTSA's Analyser.eligibleTransitions: (rows whose low actions are dropped, rows where tau stays),
    both None without a priority operator. `highs` counts a row's eligible high actions."""
    if t.high is None:
        return None, None
    highs = np.zeros(m, dtype=np.int32)
    for g in range(1, t.n_actions):
        if enabled[g] is not None and t.high[g]:
            highs[enabled[g]] += 1
    has_tau = np.zeros(m, dtype=bool)
    for _, r in tau_rows:
        has_tau[r] = True
    high_tau = bool(t.high[0])
    tau_ok = np.ones(m, dtype=bool) if high_tau else highs == 0
    if high_tau:
        highs = highs + has_tau
    return highs > 0, tau_ok


def _tau_edges(t: PackedTables, codes, loc: LocalStates, p: LocalMoves, r: np.ndarray):
    """(rows, dst codes, err machine) of one component's tau moves from rows r, in its order."""
    i = p.machine
    li = loc(i)[r]
    cnt = p.count[li].astype(np.int64)
    rr = np.repeat(r, cnt)
    first = np.repeat(p.start[li], cnt)
    j = np.arange(len(rr)) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    tgt = p.targets[first + j].astype(np.int64)
    dst = codes[rr].copy()
    err = np.where(tgt < 0, i, -1).astype(np.int32)
    dst[:, t.word[i]] += (np.maximum(tgt, 0) - loc(i)[rr]) * t.base[i]
    return rr, dst, err


def _deterministic_edges(t: PackedTables, codes, loc: LocalStates, parts, rows):
    """(dst codes, err machine or None) of a joint action whose participants each have one move."""
    dst = codes[rows]  # fancy indexing copies
    err = np.full(len(rows), -1, dtype=np.int32) if any(p.can_fail for p in parts) else None
    for p in reversed(parts):  # reversed so that the lowest machine in ERROR is written last
        i = p.machine
        li = loc(i)[rows]
        if err is not None and p.can_fail:
            err[p.nxt[li] == ERROR] = i
        dst[:, t.word[i]] += p.delta[li]
    return dst, err


def _branching_edges(t: PackedTables, codes, loc: LocalStates, parts, rows):
    """(rows, dst codes, err machine) of a joint action with alternatives: every combination, the
    last machine's choice the most significant (LTSA's order)."""
    rr = rows
    dst = codes[rr].copy()
    err = np.full(len(rr), -1, dtype=np.int32)
    for p in reversed(parts):
        i = p.machine
        li = loc(i)[rr]
        cnt = p.count[li].astype(np.int64)
        rep = np.repeat(np.arange(len(rr)), cnt)
        j = np.arange(len(rep)) - np.repeat(np.cumsum(cnt) - cnt, cnt)
        tgt = p.targets[np.repeat(p.start[li], cnt) + j].astype(np.int64)
        rr, dst, err = rr[rep], dst[rep], err[rep]
        li = li[rep]
        err = np.where((tgt < 0) & ((err < 0) | (err > i)), i, err)
        dst[:, t.word[i]] += (np.maximum(tgt, 0) - li) * t.base[i]
    return rr, dst, err.astype(np.int32)


def expand(t: PackedTables, codes: np.ndarray):
    """All transitions out of the packed states `codes`, in no particular order.

    Returns (row, action, dst_codes, err_machine): row indexes `codes`; err_machine is -1 for an ordinary
    step, else the first component that went to ERROR (dst_codes of such a row is meaningless). Edges
    come grouped by action in the composed LTS's order (tau, by component descending, then hidden, then
    visible actions), each group by ascending row with one row's alternatives in LTSA's order, so a
    stable sort by row yields LTSA's transition order.
    """
    m = len(codes)
    loc = LocalStates(t, codes)
    enabled = _enabled_rows(t, loc)
    tau_rows: list[tuple[LocalMoves, np.ndarray]] = []
    for p in t.local[0]:
        r = np.flatnonzero(p.count[loc(p.machine)] > 0)
        if len(r):
            tau_rows.append((p, r))
    drop_low, tau_ok = _priority_masks(t, m, enabled, tau_rows)
    out_rows, out_act, out_dst, out_err = [], [], [], []

    def emit(rows, g, dst, err):  # err None: no participant can go to ERROR on this step
        out_rows.append(rows)
        out_act.append(g)
        out_dst.append(dst)
        out_err.append(err)

    # tau: components in descending order, each one's alternatives in order (LTSA's trs[0] chain).
    for p, r in reversed(tau_rows):
        if tau_ok is not None:
            r = r[tau_ok[r]]
            if not len(r):
                continue
        rr, dst, err = _tau_edges(t, codes, loc, p, r)
        emit(rr, 0, dst, err)
    # Visible actions: every participant moves; nondeterminism expands with the last machine outermost.
    # Emitted hidden first, then visible, each in action order: the composed LTS's transition order.
    for g in t.emit_order:
        rows = enabled[g]
        if rows is None:
            continue
        if drop_low is not None and not t.high[g]:
            rows = rows[~drop_low[rows]]
            if not len(rows):
                continue
        parts = t.local[g]
        if all(p.nxt is not None for p in parts):
            dst, err = _deterministic_edges(t, codes, loc, parts, rows)
            emit(rows, g, dst, err)
        else:
            rr, dst, err = _branching_edges(t, codes, loc, parts, rows)
            emit(rr, g, dst, err)
    return _concatenated(t, out_rows, out_act, out_dst, out_err)


def _concatenated(t: PackedTables, out_rows, out_act, out_dst, out_err):
    """The emitted groups as four flat arrays (err -1 where a group could not reach ERROR)."""
    if not out_rows:
        z = np.zeros(0, dtype=np.int64)
        return z, z.astype(np.int32), np.zeros((0, t.n_words), dtype=np.int64), z.astype(np.int32)
    sizes = [len(r) for r in out_rows]
    acts = np.repeat(np.array(out_act, dtype=np.int32), sizes)
    if all(e is None for e in out_err):
        errs = np.full(len(acts), -1, dtype=np.int32)
    else:
        errs = np.concatenate([np.full(n, -1, dtype=np.int32) if e is None else e
                               for n, e in zip(sizes, out_err)])
    return np.concatenate(out_rows), acts, np.concatenate(out_dst), errs
