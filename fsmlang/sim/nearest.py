"""Nearest still-free point within a range, for many queries a step, with a KD-tree kept across steps.

Foraging asks every step, for every robot, for the nearest free attractor within sensor range. Free
attractors do not move and the free set mostly shrinks (picked-up points leave it), so the tree of
the free points stays valid: taken points are masked at query time, and the tree is rebuilt only when
more than `rebuild_fraction` of its points were taken, or when a point not in it became free or a
free point moved. The answers are those of a tree built on the free points alone.

Queries that name themselves (`ids`, e.g. robot numbers) are also remembered: where a query was last
searched, its nearest free point and a lower bound on the distance of every other free point. A query
that has moved by δ since keeps its answer without a search while that answer is still free and
nearer than (lower bound − δ) by a margin (or, for "nothing in range", while (lower bound − δ) is
still beyond the range). Every rebuild, and any point becoming free again, forgets what was
remembered.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

REBUILD_FRACTION = 0.05  # taken share of the tree's points above which it is rebuilt
FIRST_K = 2  # neighbours asked for first (two give the lower bound a remembered answer needs)
GROWTH = 4  # factor by which the neighbours asked for grow for queries still unsettled
LOOK_BEYOND = 1.0  # [m] remembered queries search this much past the range, so a miss can be kept
_MARGIN = 1e-9  # [m] slack of the keep test, far above the rounding of the distances (~1e-15)


def _as_complex(xy: np.ndarray) -> np.ndarray:
    """(k, 2) float points as k complex numbers x + iy (a view when contiguous): one compare a row."""
    return np.ascontiguousarray(xy, dtype=np.float64).view(np.complex128)[:, 0]


class NearestFreeIndex:
    """Answers "nearest free point within `bound` of each query" over one set of points.

    `capacity`: how many query ids may be remembered (0: none).
    """

    def __init__(self, capacity: int = 0, rebuild_fraction: float = REBUILD_FRACTION) -> None:
        self.rebuild_fraction = rebuild_fraction
        self.builds = 0  # trees built so far (for tests and profiles)
        self.searched = 0  # queries answered by a tree search (the others were kept)
        self._tree: cKDTree | None = None
        self._idx = np.zeros(0, dtype=np.intp)  # tree point -> index into the point set
        self._pts = np.zeros((0, 2))  # tree point positions when built
        self._in_tree = np.zeros(0, dtype=bool)  # per point of the set: held by the tree
        # remembered per query id: position searched at, answer (-1: none within reach), lower
        # bound there on the distance of every other free point; `_known` False: nothing remembered
        self._at = np.zeros((capacity, 2))
        self._best = np.full(capacity, -1, dtype=np.intp)
        self._lower = np.zeros(capacity)
        self._known = np.zeros(capacity, dtype=bool)
        self._free_before = np.zeros(0, dtype=bool)  # the free mask of the last call

    def _valid(self, points: np.ndarray, free: np.ndarray) -> bool:
        """True while the tree holds every free point at its current position."""
        if self._tree is None or len(self._in_tree) != len(free):
            return False
        if np.any(free & ~self._in_tree):
            return False
        still = free.take(self._idx)
        moved = _as_complex(points).take(self._idx) != _as_complex(self._pts)  # x or y differs
        if (moved & still).any():
            return False
        taken = len(self._idx) - int(np.count_nonzero(still))
        return taken <= self.rebuild_fraction * len(self._idx)

    def _build(self, points: np.ndarray, free: np.ndarray) -> None:
        self._idx = np.flatnonzero(free)
        self._pts = points.take(self._idx, axis=0)
        self._tree = cKDTree(self._pts)
        self._in_tree = free.copy()
        self._known[:] = False  # lower bounds held only for the old tree's free set
        self.builds += 1

    def query(self, points: np.ndarray, free: np.ndarray, queries: np.ndarray, bound: float,
              ids: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Per query: index into `points` of its nearest free point (-1 if none closer than
        `bound`) and the distance (inf when none). `ids` (distinct, below capacity) lets answers be
        remembered and kept across calls."""
        n = len(queries)
        if not free.any():
            return np.full(n, -1, dtype=np.intp), np.full(n, np.inf)
        if not self._valid(points, free):
            self._build(points, free)
        if len(self._free_before) != len(free) or np.any(free & ~self._free_before):
            self._known[:] = False  # a point became free again: remembered lower bounds miss it
        self._free_before = free.copy()
        if ids is None:
            return self._search(free, queries, bound, None)
        best = np.full(n, -1, dtype=np.intp)
        dist = np.full(n, np.inf)
        todo = self._keep(points, free, queries, bound, ids, best, dist)
        if len(todo):
            best[todo], dist[todo] = self._search(free, queries.take(todo, axis=0), bound,
                                                  ids.take(todo))
        return best, dist

    def _keep(self, points: np.ndarray, free: np.ndarray, queries: np.ndarray, bound: float,
              ids: np.ndarray, best: np.ndarray, dist: np.ndarray) -> np.ndarray:
        """Fill in the remembered answers still sure to hold; return the rows left to search."""
        known = self._known.take(ids)
        if not known.any():
            return np.arange(len(ids))
        away = queries - self._at.take(ids, axis=0)
        moved = np.sqrt(np.einsum("ij,ij->i", away, away))
        room = self._lower.take(ids) - moved - _MARGIN  # every other free point is at least this far
        b = self._best.take(ids)
        has = b >= 0
        gap = queries - points.take(np.maximum(b, 0), axis=0)
        near = np.sqrt(np.einsum("ij,ij->i", gap, gap))  # distance to the remembered point now
        hit = known & has & free.take(np.maximum(b, 0)) & (near < room)
        # the remembered point is the nearest free one; in range unless at the range's edge
        inside = hit & (near < bound - _MARGIN)
        outside = hit & (near > bound + _MARGIN)
        best[inside], dist[inside] = b[inside], near[inside]
        miss = known & ~has & (room > bound + _MARGIN)  # still nothing free within the range
        kept = inside | outside | miss
        return np.flatnonzero(~kept)

    def _search(self, free: np.ndarray, queries: np.ndarray, bound: float,
                ids: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        """Tree search of `queries` (remembering the answers under `ids` when given)."""
        n = len(queries)
        self.searched += n
        size = len(self._idx)
        tree_free = free.take(self._idx)  # per tree point: still free
        taken = size - int(np.count_nonzero(tree_free))
        reach = bound if ids is None else bound + LOOK_BEYOND
        if taken == 0 and ids is None:
            d, k = self._tree.query(queries, k=1, distance_upper_bound=bound)
            hit = np.isfinite(d)
            return np.where(hit, self._idx.take(np.minimum(k, size - 1)), -1), d
        best = np.full(n, -1, dtype=np.intp)
        best_dist = np.full(n, np.inf)
        lower = np.full(n, reach)  # nothing free nearer than the reach: a bound for misses
        # The nearest free point is among the (taken + 1) nearest tree points; most queries settle
        # with FIRST_K neighbours, the rest are asked again with GROWTH times as many, up to that.
        pending = np.arange(n)
        k = min(FIRST_K, size)
        limit = min(taken + 1, size) if ids is None else min(max(taken + 1, FIRST_K), size)
        while True:
            d, col = self._tree.query(queries.take(pending, axis=0), k=k,
                                      distance_upper_bound=reach)
            d = d.reshape(len(pending), k)
            col = np.minimum(col.reshape(len(pending), k), size - 1)
            found = np.isfinite(d)
            usable = found & tree_free.take(col)
            first = usable.argmax(axis=1)
            rows = np.arange(len(pending))
            settled = usable[rows, first]
            got = pending[settled]
            best[got] = self._idx.take(col[rows, first][settled])
            best_dist[got] = d[rows, first][settled]
            # every other free point lies beyond the next tree point (taken ones never return)
            after = np.minimum(first + 1, k - 1)
            nxt = np.where(first + 1 < k, d[rows, after], d[rows, first])
            lower[got] = np.minimum(nxt[settled], reach)
            # unsettled with a miss among the k: nothing free within the reach
            pending = pending[~settled & found[:, -1]]
            if len(pending) == 0 or k >= limit:
                break
            k = min(k * GROWTH, limit)
        if ids is not None:
            self._at[ids] = queries
            self._best[ids] = best
            self._lower[ids] = lower
            self._known[ids] = True
            out = best_dist >= bound  # found only in the look beyond the range: not an answer
            best = np.where(out, -1, best)
            best_dist = np.where(out, np.inf, best_dist)
        return best, best_dist
