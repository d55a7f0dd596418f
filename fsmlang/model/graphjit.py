"""Terminal strongly connected sets of a big explored graph in compiled code (numba), in little memory.

fsmlang.model.graph's array path hands scipy a CSR matrix, which scipy copies with float64 data:
on the progress check of a ten-million-state product that copy and the int64 temporaries around it
are gigabytes. Here the explored graph's own arrays are read as they are (the per-state edge
offsets and the int32 targets) by Pearce's variant of Tarjan's algorithm ("A space-efficient
algorithm for finding strongly connected components", IPL 2016): one int32 `rindex` per state
serves as Tarjan's index, lowlink and finally the component label, beside the two stacks and a
root and a leak flag; whether a component is terminal is known when it finishes, each edge read once.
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
    terminal exactly when none of its members leaks, and no edge is read twice."""
    n = len(start) - 1
    rindex = np.zeros(n, np.int32)     # 0: not yet visited
    root = np.zeros(n, np.bool_)       # no smaller rindex reached from the state (so far)
    leaks = np.zeros(n, np.bool_)      # an edge of the state leaves its component (or goes to ERROR)
    stack = np.empty(n, np.int32)      # visited, component not yet finished
    path = np.empty(n, np.int32)       # the depth-first path, each state with its next edge
    pos = np.empty(n, start.dtype)
    terminal = np.empty(n + 1, np.bool_)  # per component number
    index = 1
    c = n
    top = 0
    for r in range(n):
        if rindex[r] != 0:
            continue
        rindex[r] = index
        index += 1
        root[r] = True
        depth = 1
        path[0] = r
        pos[0] = start[r]
        while depth > 0:
            v = path[depth - 1]
            e = pos[depth - 1]
            end = start[v + 1]
            low = rindex[v]  # (v's rindex and flags kept in locals while its edges are read)
            is_root = root[v]
            out = leaks[v]
            descended = False
            while e < end:
                w = dst[e]
                e += 1
                if w < 0:
                    out = True
                    continue
                rw = rindex[w]
                if rw == 0:  # a tree edge: w first, v resumed at e after it
                    descended = True
                    break
                if rw > c:
                    out = True
                elif rw < low:
                    low = rw
                    is_root = False
            rindex[v] = low
            root[v] = is_root
            leaks[v] = out
            if descended:
                pos[depth - 1] = e
                rindex[w] = index
                index += 1
                root[w] = True
                path[depth] = w
                pos[depth] = start[w]
                depth += 1
                continue
            depth -= 1
            if root[v]:  # v roots a component: v and the stack's entries above v's rindex
                first = top
                while first > 0 and rindex[stack[first - 1]] >= rindex[v]:
                    first -= 1
                closed = not leaks[v]
                for k in range(first, top):
                    closed = closed and not leaks[stack[k]]
                    rindex[stack[k]] = c
                rindex[v] = c
                terminal[c] = closed
                index -= 1 + (top - first)
                top = first
                c -= 1
            else:
                stack[top] = v
                top += 1
            if depth > 0:  # the tree edge u -> v is finished
                u = path[depth - 1]
                rv = rindex[v]
                if rv > c:
                    leaks[u] = True
                elif rv < rindex[u]:
                    rindex[u] = rv
                    root[u] = False
    label = rindex  # component c finished (n - c)-th
    for v in range(n):
        label[v] = n - label[v]
    return label, terminal[c + 1:][::-1].copy()


def tarjan_terminal(start: np.ndarray, dst: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(component label of each state, whether each label is terminal) of the graph whose state s
    has the edges start[s]:start[s + 1] of `dst` (a negative target is ERROR)."""
    return _pearce(start, dst)
