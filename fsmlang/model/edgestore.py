"""The explored graph's edges, kept while a search runs in one growing array per column.

Edges arrive one BFS chunk at a time, sorted by source, and chunks come in source order: so a
count of edges per source (turned into offsets, a CSR index) says whose edges are whose, and no
source number is kept per edge. Each column is one array grown by a quarter at a time with
ndarray.resize, i.e. realloc, which for arrays this large moves pages by mremap instead of copying
them (resize zero-fills the new quarter: at most a quarter beyond the edges is resident), and the
finished store is shrunk to its length the same way. So the edges are held once, never copied
whole, and no per-chunk array interleaves in the heap with the chunk's temporaries (which then
could not be handed back to the system).
"""

from __future__ import annotations

import numpy as np

__all__ = ["EdgeStore", "offsets_dtype"]

FIRST = 1 << 16  # the columns' first capacity, in entries; each growth adds at least a quarter


def offsets_dtype(n_edges: int) -> np.dtype:
    """int32 edge offsets while every offset fits (half the bytes a state), else int64."""
    return np.dtype(np.int32 if n_edges < np.iinfo(np.int32).max else np.int64)


class EdgeStore:
    """Growing action and int32 target columns of the edges in source order, and each source's count."""

    def __init__(self, act_dtype) -> None:
        self.act = np.empty(FIRST, dtype=act_dtype)
        self.dst = np.empty(FIRST, dtype=np.int32)
        self.counts: list[np.ndarray] = []  # edges per source, one int32 array a chunk
        self.n = 0

    @property
    def joining_bytes(self) -> int:
        """The bytes joining needs beyond the edges: the offsets."""
        return (sum(len(c) for c in self.counts) + 1) * offsets_dtype(self.n).itemsize

    def append(self, rows: np.ndarray, m: int, act: np.ndarray, dst: np.ndarray) -> None:
        """Append a chunk of `m` sources' edges, sorted by source (`rows`: each edge's source in the
        chunk, 0..m-1; any integer dtypes, cast into the columns)."""
        self.counts.append(np.bincount(rows, minlength=m).astype(np.int32))
        end = self.n + len(rows)
        if end > len(self.dst):
            capacity = max(end, len(self.dst) + len(self.dst) // 4)
            self.act.resize(capacity, refcheck=False)  # (only this store refers to its columns)
            self.dst.resize(capacity, refcheck=False)
        self.act[self.n:end] = act
        self.dst[self.n:end] = dst
        self.n = end

    def joined(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(offsets, act, dst): source s's edges are start[s]:start[s + 1] of the two columns of n
        entries; the store gives its columns away and is left empty."""
        start = np.zeros(sum(len(c) for c in self.counts) + 1, dtype=offsets_dtype(self.n))
        at = 0
        for c in self.counts:
            start[at + 1:at + 1 + len(c)] = c
            at += len(c)
        np.cumsum(start, out=start)
        act, dst = self.act, self.dst
        act.resize(self.n, refcheck=False)
        dst.resize(self.n, refcheck=False)
        self.act, self.dst = act[:0].copy(), dst[:0].copy()
        self.counts, self.n = [], 0
        return start, act, dst
