"""Nearest still-free point within a range, for many queries a step, with a KD-tree kept across steps.

Foraging asks every step, for every robot, for the nearest free attractor within sensor range. Free
attractors do not move and the free set mostly shrinks (picked-up points leave it), so the tree of
the free points stays valid: taken points are masked at query time, and the tree is rebuilt only when
more than `rebuild_fraction` of its points were taken, or when a point not in it became free or a
free point moved. The answers are those of a tree built on the free points alone.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

REBUILD_FRACTION = 0.05  # taken share of the tree's points above which it is rebuilt
FIRST_K = 2  # neighbours asked for first while some tree points are taken
GROWTH = 4  # factor by which the neighbours asked for grow for queries still unsettled


class NearestFreeIndex:
    """Answers "nearest free point within `bound` of each query" over one set of points."""

    def __init__(self, rebuild_fraction: float = REBUILD_FRACTION) -> None:
        self.rebuild_fraction = rebuild_fraction
        self.builds = 0  # trees built so far (for tests and profiles)
        self._tree: cKDTree | None = None
        self._idx = np.zeros(0, dtype=np.intp)  # tree point -> index into the point set
        self._pts = np.zeros((0, 2))  # tree point positions when built
        self._in_tree = np.zeros(0, dtype=bool)  # per point of the set: held by the tree

    def _valid(self, points: np.ndarray, free: np.ndarray) -> bool:
        """True while the tree holds every free point at its current position."""
        if self._tree is None or len(self._in_tree) != len(free):
            return False
        if np.any(free & ~self._in_tree):
            return False
        still = free.take(self._idx)
        moved = (points.take(self._idx, axis=0) != self._pts).any(axis=1)
        if (moved & still).any():
            return False
        taken = len(self._idx) - int(np.count_nonzero(still))
        return taken <= self.rebuild_fraction * len(self._idx)

    def _build(self, points: np.ndarray, free: np.ndarray) -> None:
        self._idx = np.flatnonzero(free)
        self._pts = points.take(self._idx, axis=0)
        self._tree = cKDTree(self._pts)
        self._in_tree = free.copy()
        self.builds += 1

    def query(self, points: np.ndarray, free: np.ndarray, queries: np.ndarray, bound: float
              ) -> tuple[np.ndarray, np.ndarray]:
        """Per query: index into `points` of its nearest free point (-1 if none within `bound`)
        and the distance (inf when none)."""
        n = len(queries)
        if not free.any():
            return np.full(n, -1, dtype=np.intp), np.full(n, np.inf)
        if not self._valid(points, free):
            self._build(points, free)
        size = len(self._idx)
        tree_free = free.take(self._idx)  # per tree point: still free
        taken = size - int(np.count_nonzero(tree_free))
        if taken == 0:
            dist, k = self._tree.query(queries, k=1, distance_upper_bound=bound)
            hit = np.isfinite(dist)
            return np.where(hit, self._idx.take(np.minimum(k, size - 1)), -1), dist
        best = np.full(n, -1, dtype=np.intp)
        best_dist = np.full(n, np.inf)
        # The nearest free point is among the (taken + 1) nearest tree points; most queries settle
        # with FIRST_K neighbours, the rest are asked again with GROWTH times as many, up to that.
        pending = np.arange(n)
        k = min(FIRST_K, taken + 1, size)
        while True:
            dist, col = self._tree.query(queries.take(pending, axis=0), k=k,
                                         distance_upper_bound=bound)
            dist = dist.reshape(len(pending), k)
            col = np.minimum(col.reshape(len(pending), k), size - 1)
            found = np.isfinite(dist)
            usable = found & tree_free.take(col)
            first = usable.argmax(axis=1)
            rows = np.arange(len(pending))
            settled = usable[rows, first]
            best[pending[settled]] = self._idx.take(col[rows, first][settled])
            best_dist[pending[settled]] = dist[rows, first][settled]
            # unsettled with a miss among the k: nothing free within the bound
            pending = pending[~settled & found[:, -1]]
            if len(pending) == 0 or k >= min(taken + 1, size):
                return best, best_dist
            k = min(k * GROWTH, taken + 1, size)
