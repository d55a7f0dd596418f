"""Terminal strongly connected sets of a big explored graph in compiled code (numba), in little memory.

fsmlang.model.graph's array path hands scipy a CSR matrix, which scipy copies with float64 data:
on the progress check of a ten-million-state product that copy and the int64 temporaries around it
are gigabytes. Here an iterative Tarjan reads the explored graph's own int32 edge arrays (sorted by
source) through one int64 offset per state, and keeps five int32 arrays per state. Imported only
for large graphs (numba costs ~0.5 s).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["cycle_edges", "tarjan_terminal"]


@njit(cache=True, nogil=True)
def _tarjan(start, dst):  # pragma: no cover - compiled
    """(label per state, terminal flag per label); dst < 0 is ERROR, which opens its component."""
    n = len(start) - 1
    index = np.full(n, -1, np.int32)
    low = np.zeros(n, np.int32)
    label = np.full(n, -1, np.int32)
    stack = np.empty(n, np.int32)      # Tarjan's stack: numbered, not yet labelled
    path = np.empty(n, np.int32)       # the depth-first path, each state with its next edge
    pos = np.empty(n, np.int64)
    terminal = np.empty(n, np.bool_)   # per label, filled as components are popped
    counter = 0
    top = 0
    comps = 0
    for root in range(n):
        if index[root] >= 0:
            continue
        index[root] = counter
        low[root] = counter
        counter += 1
        stack[top] = root
        top += 1
        depth = 1
        path[0] = root
        pos[0] = start[root]
        while depth > 0:
            v = path[depth - 1]
            e = pos[depth - 1]
            descended = False
            while e < start[v + 1]:
                w = dst[e]
                e += 1
                if w < 0:
                    continue
                if index[w] < 0:  # a tree edge: w first, v resumed at e after it
                    pos[depth - 1] = e
                    index[w] = counter
                    low[w] = counter
                    counter += 1
                    stack[top] = w
                    top += 1
                    path[depth] = w
                    pos[depth] = start[w]
                    depth += 1
                    descended = True
                    break
                if label[w] < 0 and index[w] < low[v]:  # w on the stack
                    low[v] = index[w]
            if descended:
                continue
            depth -= 1
            if depth > 0:
                u = path[depth - 1]
                if low[v] < low[u]:
                    low[u] = low[v]
            if low[v] == index[v]:  # v roots a component: pop it
                first = top
                while True:
                    first -= 1
                    label[stack[first]] = comps
                    if stack[first] == v:
                        break
                terminal[comps] = _closed(stack[first:top], start, dst, label, comps)
                top = first
                comps += 1
    return label, terminal[:comps].copy()


@njit(cache=True, nogil=True)
def _closed(members, start, dst, label, comp):  # pragma: no cover - compiled
    """Whether no edge of the just-labelled component `comp` leaves it (to another one or ERROR):
    every other component a member reaches was labelled before."""
    for x in members:
        for f in range(start[x], start[x + 1]):
            y = dst[f]
            if y < 0 or label[y] != comp:
                return False
    return True


def tarjan_terminal(n: int, src: np.ndarray, dst: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(component label of each of the n states, whether each label is terminal) for edges sorted
    by `src`; a negative `dst` is ERROR."""
    start = np.zeros(n + 1, dtype=np.int64)  # one pass, where a search per state costs log(edges)
    np.cumsum(np.bincount(src, minlength=n), out=start[1:])
    return _tarjan(start, dst)


@njit(cache=True, nogil=True)
def _cycle(start, dst, entry):  # pragma: no cover - compiled
    """Edge indices of a shortest cycle from `entry` back to it, breadth first in edge order."""
    n = len(start) - 1
    pred = np.full(n, -1, np.int64)  # the edge that first reached each state
    seen = np.zeros(n, np.bool_)
    queue = np.empty(n, np.int64)
    queue[0] = entry
    seen[entry] = True
    head, tail = 0, 1
    while head < tail:
        u = queue[head]
        head += 1
        for e in range(start[u], start[u + 1]):
            v = dst[e]
            if v == entry:
                path = [e]
                while u != entry:
                    path.append(pred[u])
                    u = np.searchsorted(start, pred[u], side="right") - 1  # the edge's source
                return np.array(path[::-1], np.int64)
            if v >= 0 and not seen[v]:
                seen[v] = True
                pred[v] = e
                queue[tail] = v
                tail += 1
    return np.empty(0, np.int64)


def cycle_edges(n: int, src: np.ndarray, dst: np.ndarray, entry: int) -> np.ndarray:
    """Edge indices of a shortest cycle through `entry` in the edges sorted by `src` (empty: none)."""
    start = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(src, minlength=n), out=start[1:])
    return _cycle(start, dst.astype(np.int64, copy=False), int(entry))
