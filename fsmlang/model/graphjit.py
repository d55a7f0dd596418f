"""Terminal strongly connected sets of a big explored graph in compiled code (numba), in little memory.

fsmlang.model.graph's array path hands scipy a CSR matrix, which scipy copies with float64 data:
on the progress check of a ten-million-state product that copy and the int64 temporaries around it
are gigabytes. Here the explored graph's own arrays are read as they are (the per-state edge
offsets and the int32 targets) by Pearce's variant of Tarjan's algorithm ("A space-efficient
algorithm for finding strongly connected components", IPL 2016): one int32 `rindex` per state
serves as Tarjan's index, lowlink and finally the component label, beside the two stacks (which
carry the root and leak flags); whether a component is terminal is known when it finishes, each
edge read once.
Imported only for large graphs (numba costs ~0.5 s).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["tarjan_terminal"]


@njit(cache=True, nogil=True)
def _pearce(start, dst):  # pragma: no cover - compiled
    """(label per state, terminal flag per label), labels in the order components finish.

    Invariant: a state being visited or on the component stack has rindex in 1..index - 1 <= c; a
    state of a finished component has rindex = that component's number, counted down from n, so
    > c: minima ignore it, and an edge into it leaves the current component. (An edge into a live
    state stays inside: every live state reaches the state being visited.) So a component is
    terminal exactly when none of its members leaks, and no edge is read twice. Only rindex is
    read at random; the flags ride along on the two stacks."""
    n = len(start) - 1
    rindex = np.zeros(n, np.int32)     # 0: not yet visited
    path = np.empty(n, np.int32)       # the depth-first path, each state with its next edge,
    pos = np.empty(n, start.dtype)
    is_root = np.empty(n, np.bool_)    # whether no smaller rindex was reached from it (so far)
    path_leaks = np.empty(n, np.bool_)  # and whether an edge of it leaves its component
    stack = np.empty(n, np.int32)      # visited, finished, its component not yet
    stack_leaks = np.empty(n, np.bool_)
    terminal = np.empty(n + 1, np.bool_)  # per component number
    index = 1
    c = n
    top = 0
    for r in range(n):
        if rindex[r] != 0:
            continue
        rindex[r] = index
        index += 1
        depth = 1
        path[0], pos[0], is_root[0], path_leaks[0] = r, start[r], True, False
        while depth > 0:
            d = depth - 1
            v = path[d]
            e = pos[d]
            end = start[v + 1]
            low = rindex[v]
            leaks = path_leaks[d]
            descended = False
            while e < end:
                w = dst[e]
                e += 1
                if w < 0:
                    leaks = True
                    continue
                rw = rindex[w]
                if rw == 0:  # a tree edge: w first, v resumed at e after it
                    descended = True
                    break
                if rw > c:
                    leaks = True
                elif rw < low:
                    low = rw
                    is_root[d] = False
            rindex[v] = low
            path_leaks[d] = leaks
            if descended:
                pos[d] = e
                rindex[w] = index
                index += 1
                path[depth], pos[depth], is_root[depth], path_leaks[depth] = w, start[w], True, False
                depth += 1
                continue
            depth = d
            if is_root[d]:  # v roots a component: v and the stack's entries above v's rindex
                first, terminal[c] = _finish(v, leaks, stack, stack_leaks, top, rindex, c)
                index -= 1 + (top - first)
                top = first
                c -= 1
            else:
                stack[top], stack_leaks[top] = v, leaks
                top += 1
            if d > 0:  # the tree edge u -> v is finished
                u = path[d - 1]
                rv = rindex[v]
                if rv > c:
                    path_leaks[d - 1] = True
                elif rv < rindex[u]:
                    rindex[u] = rv
                    is_root[d - 1] = False
    label = rindex  # component c finished (n - c)-th
    for v in range(n):
        label[v] = n - label[v]
    return label, terminal[c + 1:][::-1].copy()


@njit(cache=True, nogil=True, inline="always")
def _finish(v, leaks, stack, stack_leaks, top, rindex, c):  # pragma: no cover - compiled
    """Give component number c to root v and its members (the stack's entries from the returned
    place to `top`); returns (that place, whether the component is terminal: none of them leaks)."""
    first = top
    while first > 0 and rindex[stack[first - 1]] >= rindex[v]:
        first -= 1
    closed = not leaks
    for k in range(first, top):
        closed = closed and not stack_leaks[k]
        rindex[stack[k]] = c
    rindex[v] = c
    return first, closed


def tarjan_terminal(start: np.ndarray, dst: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(component label of each state, whether each label is terminal) of the graph whose state s
    has the edges start[s]:start[s + 1] of `dst` (a negative target is ERROR)."""
    return _pearce(start, dst)


@njit(cache=True, nogil=True)
def _cycle(start, dst, entry):  # pragma: no cover - compiled
    """Edge indices of a shortest cycle from `entry` back to it, breadth first in edge order."""
    n = len(start) - 1
    pred = np.full(n, -1, np.int64)  # the edge that first reached each state
    came = np.full(n, -1, np.int64)  # the state that edge leaves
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
                    u = came[u]
                return np.array(path[::-1], np.int64)
            if v >= 0 and not seen[v]:
                seen[v] = True
                pred[v] = e
                came[v] = u
                queue[tail] = v
                tail += 1
    return np.empty(0, np.int64)


def cycle_edges(start: np.ndarray, dst: np.ndarray, entry: int) -> np.ndarray:
    """Edge indices of a shortest cycle through `entry` (empty: none), state s having the edges
    start[s]:start[s + 1] of `dst`."""
    return _cycle(start.astype(np.int64, copy=False), dst.astype(np.int64, copy=False), int(entry))
