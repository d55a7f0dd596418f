"""Terminal strongly connected sets of a big explored graph in compiled code (numba), in little memory.

fsmlang.model.graph's array path hands scipy a CSR matrix, which scipy copies with float64 data:
on the progress check of a ten-million-state product that copy and the int64 temporaries around it
are gigabytes. Here the explored graph's own arrays are read as they are (the per-state edge
offsets and the int32 targets) by Pearce's variant of Tarjan's algorithm ("A space-efficient
algorithm for finding strongly connected components", IPL 2016): one int32 `rindex` per state
serves as Tarjan's index, lowlink and finally the component label, beside the two stacks and a
root flag. Imported only for large graphs (numba costs ~0.5 s).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["tarjan_terminal"]


@njit(cache=True, nogil=True)
def _pearce(start, dst):  # pragma: no cover - compiled
    """(label per state, terminal flag per label), labels in the order components complete.

    Invariant: a state being visited or on the component stack has rindex in 1..index; a state of
    a finished component has rindex = its component's number c, counted down from n - 1, always
    above every live index (index + finished components <= n), so taking minima ignores it."""
    n = len(start) - 1
    rindex = np.zeros(n, np.int32)     # 0: not yet visited
    root = np.zeros(n, np.bool_)       # no smaller rindex reached from it (so far)
    stack = np.empty(n, np.int32)      # visited, component not yet finished
    path = np.empty(n, np.int32)       # the depth-first path, each state with its next edge
    pos = np.empty(n, start.dtype)
    terminal = np.empty(n, np.bool_)   # per component number
    index = 1
    c = n - 1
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
            descended = False
            while e < start[v + 1]:
                w = dst[e]
                e += 1
                if w < 0:
                    continue
                if rindex[w] == 0:  # a tree edge: w first, v resumed at e after it
                    pos[depth - 1] = e
                    rindex[w] = index
                    index += 1
                    root[w] = True
                    path[depth] = w
                    pos[depth] = start[w]
                    depth += 1
                    descended = True
                    break
                if rindex[w] < rindex[v]:
                    rindex[v] = rindex[w]
                    root[v] = False
            if descended:
                continue
            depth -= 1
            if depth > 0:  # the tree edge u -> v is finished: u takes v's minimum
                u = path[depth - 1]
                if rindex[v] < rindex[u]:
                    rindex[u] = rindex[v]
                    root[u] = False
            if not root[v]:
                stack[top] = v
                top += 1
                continue
            first = top  # v roots a component: v and the stack's entries above v's rindex
            while first > 0 and rindex[stack[first - 1]] >= rindex[v]:
                first -= 1
            index -= 1 + (top - first)
            for k in range(first, top):
                rindex[stack[k]] = c
            rindex[v] = c
            terminal[c] = _closed(v, stack[first:top], start, dst, rindex, c)
            top = first
            c -= 1
    label = rindex  # component c completed (n - 1 - c)-th
    for v in range(n):
        label[v] = n - 1 - label[v]
    return label, terminal[c + 1:][::-1].copy()


@njit(cache=True, nogil=True)
def _closed(v, members, start, dst, rindex, comp):  # pragma: no cover - compiled
    """Whether no edge of the just-finished component `comp` (v and `members`) leaves it (to
    another component or to ERROR): every other component a member reaches finished before."""
    for f in range(start[v], start[v + 1]):
        y = dst[f]
        if y < 0 or rindex[y] != comp:
            return False
    for x in members:
        for f in range(start[x], start[x + 1]):
            y = dst[f]
            if y < 0 or rindex[y] != comp:
                return False
    return True


def tarjan_terminal(start: np.ndarray, dst: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(component label of each state, whether each label is terminal) of the graph whose state s
    has the edges start[s]:start[s + 1] of `dst` (a negative target is ERROR)."""
    return _pearce(start, dst)
