"""A hash set of packed product-state codes in numpy arrays: whole BFS layers interned at once."""

from __future__ import annotations

import numpy as np

__all__ = ["CodeTable", "unique_first"]


_HASH_MUL = np.uint64(0x9E3779B97F4A7C15)


class CodeTable:
    """Interned packed states: ids in insertion order, an open-addressing hash table over numpy arrays.

    Invariants: `codes[:n]` are the interned rows, id = row number; the slot table has at least twice
    as many slots as states; with one word a slot holds the key itself (-1 free, codes are >= 0) so
    that membership costs one probe sequence, with more words a slot holds the id (-1 free).
    """

    def __init__(self, n_words: int, capacity: int = 1 << 12):
        self.n_words = n_words
        # called with the bytes a growth is about to allocate (the memory budget's check)
        self.on_grow = None
        self.codes = np.zeros((capacity, n_words), dtype=np.int64)
        self.n = 0
        self.single = n_words == 1
        self.slots = np.full(capacity * 2, -1, dtype=np.int64)
        self.slot_ids = np.full(capacity * 2, -1, dtype=np.int32) if self.single else None

    def _hash(self, keys: np.ndarray) -> np.ndarray:
        h = np.zeros(len(keys), dtype=np.uint64)
        with np.errstate(over="ignore"):
            for w in range(self.n_words):
                h = (h ^ keys[:, w].view(np.uint64)) * _HASH_MUL
            h ^= h >> np.uint64(31)
        return (h & np.uint64(len(self.slots) - 1)).astype(np.int64)

    def reserve(self, need: int) -> None:
        """Room for `need` states in all: rows for their codes, the slot table at most half full."""
        self._grow(need)

    def _grow(self, need: int) -> None:
        if self.on_grow is not None and (need > len(self.codes) or need * 2 > len(self.slots)):
            cap, size = len(self.codes), len(self.slots)
            while cap < need:
                cap *= 4
            while need * 2 > size:
                size *= 4
            self.on_grow((cap if cap > len(self.codes) else 0) * self.n_words * 8
                         + (size if size > len(self.slots) else 0) * 8)
        if need > len(self.codes):
            cap = len(self.codes)
            while cap < need:
                cap *= 2 if cap >= 1 << 24 else 4  # past 16 M rows grow by halves of what 4x costs
            codes = np.zeros((cap, self.n_words), dtype=np.int64)
            codes[: self.n] = self.codes[: self.n]
            self.codes = codes
        if need * 2 > len(self.slots):
            size = len(self.slots)
            while need * 2 > size:
                size *= 2
            self.slots = np.full(size, -1, dtype=np.int64)
            if self.single:
                self.slot_ids = np.full(size, -1, dtype=np.int32 if size < 1 << 31 else np.int64)
            ids = np.arange(self.n, dtype=np.int64)
            self._place(self.codes[: self.n], ids)

    def _place(self, keys: np.ndarray, ids: np.ndarray) -> None:
        """Write known-distinct, absent keys with their ids into the slot table (rehash / insert)."""
        mask = len(self.slots) - 1
        pos = self._hash(keys)
        todo = np.arange(len(keys))
        mark = keys[:, 0] if self.single else ids
        while len(todo):
            p = pos[todo]
            free = self.slots[p] < 0
            cand = todo[free]
            pf = p[free]
            self.slots[pf] = mark[cand]
            won = self.slots[pf] == mark[cand]  # two keys on one free slot: the last write won
            if self.single:
                self.slot_ids[pf[won]] = ids[cand[won]]
            done = np.zeros(len(todo), dtype=bool)
            done[np.flatnonzero(free)[won]] = True
            todo = todo[~done]
            pos[todo] = (pos[todo] + 1) & mask

    def _probe(self, keys: np.ndarray) -> np.ndarray:
        """The slot of each key row, or -1 where the key is not interned."""
        mask = len(self.slots) - 1
        pos = self._hash(keys)
        out = np.full(len(keys), -1, dtype=np.int64)
        flat_keys = keys[:, 0] if self.single else None
        todo = np.arange(len(keys))
        while len(todo):
            p = pos[todo]
            s = self.slots[p]
            occupied = s >= 0
            occ = np.flatnonzero(occupied)
            if self.single:
                same = s[occ] == flat_keys[todo[occ]]
            else:
                same = np.all(self.codes[s[occ]] == keys[todo[occ]], axis=1)
            hit = occ[same]
            out[todo[hit]] = p[hit]
            keep = occupied
            keep[hit] = False
            todo = todo[keep]
            pos[todo] = (pos[todo] + 1) & mask
        return out

    def lookup(self, keys: np.ndarray) -> np.ndarray:
        """The id of each key row, or -1 where the key is not interned."""
        slot = self._probe(keys)
        table = self.slot_ids if self.single else self.slots
        return np.where(slot >= 0, table[np.maximum(slot, 0)], -1).astype(np.int64)

    def contains(self, keys: np.ndarray) -> np.ndarray:
        """Whether each key row is interned (no id fetched: the cheaper question)."""
        return self._probe(keys) >= 0

    def add(self, keys: np.ndarray) -> np.ndarray:
        """Intern distinct, absent keys (in order); returns their new ids."""
        m = len(keys)
        self._grow(self.n + m)
        ids = np.arange(self.n, self.n + m, dtype=np.int64)
        self.codes[self.n: self.n + m] = keys
        self.n += m
        self._place(keys, ids)
        return ids


def unique_first(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distinct rows of `keys`, the index of each one's first occurrence, and the inverse map."""
    if keys.shape[1] != 1:
        u, first, inv = np.unique(keys, axis=0, return_index=True, return_inverse=True)
        return u, first, inv.reshape(-1)
    flat = keys[:, 0]
    idx = np.argsort(flat)  # unstable is enough: first occurrences come from a min per group
    srt = flat[idx]
    head = np.empty(len(srt), dtype=bool)
    head[:1] = True
    np.not_equal(srt[1:], srt[:-1], out=head[1:])
    starts = np.flatnonzero(head)
    first = np.minimum.reduceat(idx, starts) if len(starts) else idx[:0]
    inv = np.empty(len(flat), dtype=np.int64)
    inv[idx] = np.cumsum(head) - 1
    return srt[starts][:, None], first, inv
