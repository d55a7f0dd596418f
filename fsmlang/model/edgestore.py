"""The explored graph's edges, kept while a search runs in a few large blocks per column.

A search appends one BFS chunk's edges at a time. Kept as one small array per chunk, they would
interleave in the allocator's heap with the chunk's temporaries, which then cannot be handed back
to the system when freed (on DINERS(9)'s 80 million edges, half a gigabyte of resident memory
beyond the edges themselves). Blocks (each twice the last, up to BLOCK entries) grow above the
allocator's mmap threshold, so the big ones are mapped and unmapped whole instead; each chunk is
cast into them in place (no int64 copy per chunk), and joining frees each block as soon as it is
copied, so the edges are held once.
"""

from __future__ import annotations

import numpy as np

__all__ = ["EdgeStore"]

BLOCK = 1 << 24  # entries a block: 64 MiB of int32, above glibc's largest mmap threshold (32 MiB)
FIRST = 1 << 16  # the first block's entries; each next one is twice as large, up to BLOCK


class EdgeStore:
    """Growing int32 source, action and int32 target columns of the edges, in append order."""

    def __init__(self, act_dtype) -> None:
        self.dtypes = (np.dtype(np.int32), np.dtype(act_dtype), np.dtype(np.int32))
        self.blocks: list[list[np.ndarray]] = [[], [], []]
        self.used = 0  # entries filled in the last block
        self.n = 0

    @property
    def block_bytes(self) -> int:
        """The bytes of the largest block of the three columns (what joining needs beyond the edges)."""
        return len(self.blocks[0][-1]) * sum(d.itemsize for d in self.dtypes) if self.blocks[0] else 0

    def append(self, src: np.ndarray, act: np.ndarray, dst: np.ndarray) -> None:
        """Append one chunk's edges (any integer dtypes; cast into the blocks)."""
        at, k = 0, len(src)
        while at < k:
            if not self.blocks[0] or self.used == len(self.blocks[0][-1]):
                size = min(BLOCK, 2 * len(self.blocks[0][-1])) if self.blocks[0] else FIRST
                for col, d in zip(self.blocks, self.dtypes):
                    col.append(np.empty(size, dtype=d))
                self.used = 0
            take = min(k - at, len(self.blocks[0][-1]) - self.used)
            for col, x in zip(self.blocks, (src, act, dst)):
                col[-1][self.used:self.used + take] = x[at:at + take]
            self.used += take
            at += take
        self.n += k

    def joined(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The three columns as arrays of n entries; the store is emptied block by block."""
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
        return out[0], out[1], out[2]
