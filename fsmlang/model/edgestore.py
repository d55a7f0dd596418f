"""The explored graph's edges, kept while a search runs in a few large blocks per column.

Edges arrive one BFS chunk at a time, sorted by source, and chunks come in source order: so a
count of edges per source (turned into offsets, a CSR index) says whose edges are whose, and no
source number is kept per edge. Kept as one small array per chunk, the columns would interleave
in the allocator's heap with the chunk's temporaries, which then cannot be handed back to the
system when freed (on DINERS(9)'s 80 million edges, half a gigabyte of resident memory beyond the
edges themselves). Blocks (each twice the last, up to BLOCK entries) grow above the allocator's
mmap threshold, so the big ones are mapped and unmapped whole instead; each chunk is cast into
them in place (no int64 copy per chunk), and joining frees each block as soon as it is copied,
so the edges are held once.
"""

from __future__ import annotations

import numpy as np

__all__ = ["EdgeStore", "offsets_dtype"]

BLOCK = 1 << 24  # entries a block: 64 MiB of int32, above glibc's largest mmap threshold (32 MiB)
FIRST = 1 << 16  # the first block's entries; each next one is twice as large, up to BLOCK


def offsets_dtype(n_edges: int) -> np.dtype:
    """int32 edge offsets while every offset fits (half the bytes a state), else int64."""
    return np.dtype(np.int32 if n_edges < np.iinfo(np.int32).max else np.int64)


class EdgeStore:
    """Growing action and int32 target columns of the edges in source order, and each source's count."""

    def __init__(self, act_dtype) -> None:
        self.dtypes = (np.dtype(act_dtype), np.dtype(np.int32))
        self.blocks: list[list[np.ndarray]] = [[], []]
        self.counts: list[np.ndarray] = []  # edges per source, one int32 array a chunk
        self.used = 0  # entries filled in the last block
        self.n = 0

    @property
    def block_bytes(self) -> int:
        """The bytes joining needs beyond the edges: the largest block of the columns, the offsets."""
        block = len(self.blocks[0][-1]) * sum(d.itemsize for d in self.dtypes) if self.blocks[0] else 0
        return block + (sum(len(c) for c in self.counts) + 1) * offsets_dtype(self.n).itemsize

    def append(self, rows: np.ndarray, m: int, act: np.ndarray, dst: np.ndarray) -> None:
        """Append a chunk of `m` sources' edges, sorted by source (`rows`: each edge's source in the
        chunk, 0..m-1; any integer dtypes, cast into the blocks)."""
        self.counts.append(np.bincount(rows, minlength=m).astype(np.int32))
        at, k = 0, len(rows)
        while at < k:
            if not self.blocks[0] or self.used == len(self.blocks[0][-1]):
                size = min(BLOCK, 2 * len(self.blocks[0][-1])) if self.blocks[0] else FIRST
                for col, d in zip(self.blocks, self.dtypes):
                    col.append(np.empty(size, dtype=d))
                self.used = 0
            take = min(k - at, len(self.blocks[0][-1]) - self.used)
            for col, x in zip(self.blocks, (act, dst)):
                col[-1][self.used:self.used + take] = x[at:at + take]
            self.used += take
            at += take
        self.n += k

    def joined(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(offsets, act, dst): source s's edges are start[s]:start[s + 1] of the two columns of n
        entries; the store is emptied block by block."""
        start = np.zeros(sum(len(c) for c in self.counts) + 1, dtype=offsets_dtype(self.n))
        at = 0
        for c in self.counts:
            start[at + 1:at + 1 + len(c)] = c
            at += len(c)
        np.cumsum(start, out=start)
        self.counts = []
        out = []
        for col, d in zip(self.blocks, self.dtypes):
            arr = np.empty(self.n, dtype=d)
            at = 0
            col.reverse()
            while col:
                block = col.pop()
                take = min(len(block), self.n - at)
                arr[at:at + take] = block[:take]
                at += take
                del block
            out.append(arr)
        self.n = self.used = 0
        return start, out[0], out[1]
