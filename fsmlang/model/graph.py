"""Directed-graph algorithms, once: strongly connected components, terminal sets, cycles, shortest paths.

Two representations, each with the same answers:
  * integer edge arrays (`src` sorted, or per-state offsets `start` into them, and `dst`, a
    negative `dst` being ERROR, i.e. no state), for the big graphs of the explicit engine and the
    LTL product: scipy.sparse.csgraph does the work, and past JIT_EDGES edges the compiled
    Tarjan of graphjit.py (in a fraction of scipy's memory);
  * successor lists (`succ[v]` the targets of v, negative ones ignored), for the small graphs read
    before numpy is worth importing (a lone process, a Büchi automaton, a synthesis counter-play,
    a controller's releaser states): plain Python.
A *terminal* component is a strongly connected component no edge leaves (an edge into ERROR leaves
it): the terminal sets of LTSA's progress check and of its fair-choice LTL check.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy as np
    from scipy.sparse import csr_matrix

__all__ = ["bfs_parents", "bfs_path", "csr_by_offsets", "csr_by_source", "cyclic_states", "first_cycle",
           "list_components", "list_terminal", "offsets_path", "path_labels", "reaching", "shortest_path",
           "shortest_cycle", "strong_components", "terminal_components", "terminal_labels",
           "terminal_labels_bytes"]

# Graphs with more edges than this find their terminal sets in compiled code (graphjit.py): scipy's
# copy of the matrix (float64 data) and the int64 temporaries cost gigabytes on the big ones
JIT_EDGES = 1 << 21


# ---- integer edge arrays (numpy, scipy) ----------------------------------------------------------

def csr_by_source(n: int, src: np.ndarray, dst: np.ndarray) -> csr_matrix:
    """The edges into states (dst >= 0) as an n x n CSR matrix whose data is the edge's index + 1.

    `src` must be sorted (as the explored graphs' edges are): each row keeps its edges' order, and
    two edges between the same states stay two entries (no summing), so a path names its edges."""
    import numpy as np
    from scipy.sparse import csr_matrix  # imported here: scipy costs 0.1 s of CLI start-up

    ok = dst >= 0
    s, d = src[ok].astype(np.int64), dst[ok].astype(np.int64)
    indptr = np.searchsorted(s, np.arange(n + 1))
    return csr_matrix(((np.flatnonzero(ok) + 1).astype(np.int64), d, indptr), shape=(n, n))


def csr_by_offsets(start: np.ndarray, dst: np.ndarray) -> csr_matrix:
    """csr_by_source's matrix for the edges start[s]:start[s + 1] of each state s."""
    import numpy as np
    from scipy.sparse import csr_matrix

    ok = dst >= 0
    kept = np.zeros(len(dst) + 1, dtype=np.int64)  # kept[e]: edges into states before edge e
    np.cumsum(ok, out=kept[1:])
    n = len(start) - 1
    return csr_matrix(((np.flatnonzero(ok) + 1).astype(np.int64), dst[ok].astype(np.int64),
                       kept[start]), shape=(n, n))


def strong_components(graph: csr_matrix) -> np.ndarray:
    """The strongly connected component label of each state."""
    from scipy.sparse.csgraph import connected_components

    _, label = connected_components(graph, directed=True, connection="strong")
    return label


def terminal_components(label: np.ndarray, src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """For each component label, whether it is terminal: no edge leaves it, none goes to ERROR."""
    import numpy as np

    src, dst = src.astype(np.int64, copy=False), dst.astype(np.int64, copy=False)
    leaving = (dst < 0) | (label[src] != label[np.maximum(dst, 0)])
    terminal = np.ones(int(label.max()) + 1 if len(label) else 0, dtype=bool)
    terminal[label[src[leaving]]] = False
    return terminal


def terminal_labels_bytes(start: np.ndarray, dst: np.ndarray) -> int:
    """[bytes] what terminal_labels(start, dst) allocates beyond its inputs, at most: the compiled
    Tarjan's per-state arrays, or scipy's matrix (int64 data and indices) and its per-state ones."""
    n = len(start) - 1
    if len(dst) > JIT_EDGES:
        return n * (17 + start.dtype.itemsize)
    return 16 * len(dst) + 40 * n


def terminal_labels(start: np.ndarray, dst: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(strongly connected component label of each state, whether each label is terminal) when
    state s has the edges start[s]:start[s + 1] of `dst` (a negative one is ERROR): the terminal
    sets' states are those whose label is terminal."""
    import numpy as np

    if len(dst) > JIT_EDGES:
        from .graphjit import tarjan_terminal

        return tarjan_terminal(start, dst)
    label = strong_components(csr_by_offsets(start, dst))
    src = np.repeat(np.arange(len(start) - 1), np.diff(start))
    return label, terminal_components(label, src, dst)


def shortest_cycle(start: np.ndarray, dst: np.ndarray, entry: int) -> list[int]:
    """Edge indices of a shortest cycle from `entry` back to it, breadth first in edge order, when
    state s has the edges start[s]:start[s + 1] of `dst` (a negative one is ERROR: no way back);
    [] when there is none."""
    if len(dst) > JIT_EDGES:
        from .graphjit import cycle_edges

        return cycle_edges(start, dst, entry).tolist()
    starts = start.tolist()
    targets = dst.tolist()

    def moves(u: int):
        return ((e, targets[e]) for e in range(starts[u], starts[u + 1]) if targets[e] >= 0)
    found = shortest_path(entry, moves, lambda u, v: v == entry)
    return [] if found is None else found[0]


def bfs_path(graph: csr_matrix, source: int, target: int) -> list[int]:
    """Edge indices of a shortest path from `source` to `target` in a csr_by_source graph, each
    step by the first edge (in row order) between its two states; [] when source is target."""
    import numpy as np
    from scipy.sparse.csgraph import breadth_first_order

    if source == target:
        return []
    _, pred = breadth_first_order(graph, source, directed=True, return_predecessors=True)
    path: list[int] = []
    v = target
    while v != source:
        u = int(pred[v])
        if u < 0:
            raise ValueError(f"state {target} is not reachable from state {source}")
        lo, hi = graph.indptr[u], graph.indptr[u + 1]
        k = lo + int(np.flatnonzero(graph.indices[lo:hi] == v)[0])
        path.append(int(graph.data[k]) - 1)
        v = u
    path.reverse()
    return path


def offsets_path(start: np.ndarray, dst: np.ndarray, source: int, target: int) -> list[int]:
    """bfs_path's answer (the same edge indices) for the edges start[s]:start[s + 1] of each state
    s, found a breadth-first layer at a time with no matrix (scipy's costs 16 bytes an edge)."""
    import numpy as np

    if source == target:
        return []
    via = np.full(len(start) - 1, -1, dtype=np.int64)  # each reached state's discovering edge
    via[source] = len(dst)  # (reached, by no edge)
    frontier = np.array([source], dtype=np.int64)
    while len(frontier) and via[target] < 0:
        lo = start[frontier].astype(np.int64)
        count = start[frontier + 1] - lo
        edge = np.arange(int(count.sum()), dtype=np.int64) + np.repeat(lo - (np.cumsum(count) - count),
                                                                        count)
        to = dst[edge].astype(np.int64)
        fresh = np.flatnonzero(to >= 0)
        fresh = fresh[via[to[fresh]] < 0]
        # scipy's queue order: by parent, then by target (it sorts each row's targets); between two
        # states the first edge in row order (a stable sort keeps the edges' order)
        parent = np.repeat(np.arange(len(frontier)), count)[fresh]
        fresh = fresh[np.lexsort((to[fresh], parent))]
        _, first = np.unique(to[fresh], return_index=True)
        first.sort()  # the first edge into each new state, in discovery (the next queue's) order
        new = fresh[first]
        via[to[new]] = edge[new]
        frontier = to[new]
    if via[target] < 0:
        raise ValueError(f"state {target} is not reachable from state {source}")
    path: list[int] = []
    v = target
    while v != source:
        e = int(via[v])
        path.append(e)
        v = int(np.searchsorted(start, e, side="right")) - 1  # the edge's source
    path.reverse()
    return path


# ---- successor lists (plain Python) --------------------------------------------------------------

def list_components(succ: Sequence[Sequence[int]], done: Sequence[int] | None = None,
                    first: int = 0) -> tuple[list[int], int]:
    """(component label of each state, labels used): iterative Tarjan over successor lists.

    States whose `done` entry is >= 0 are a labelled component already and are passed over as a
    finished one; the others get labels from `first` on. Each state on the depth-first path keeps an
    iterator over its targets, resumed where it left off; a state is on Tarjan's stack exactly while
    it is numbered and not yet labelled."""
    n = len(succ)
    label = list(done) if done is not None else [-1] * n
    index = [0 if lb >= 0 else -1 for lb in label]
    low = [0] * n
    stack: list[int] = []
    counter, comps = 1, first
    for root in range(n):
        if index[root] >= 0:
            continue
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        work = [(root, iter(succ[root]))]
        while work:
            v, targets = work[-1]
            for w in targets:
                if w < 0:
                    continue
                if index[w] < 0:  # a tree edge: w is explored first, v resumed after it
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    work.append((w, iter(succ[w])))
                    break
                if label[w] < 0 and index[w] < low[v]:  # w on the stack
                    low[v] = index[w]
            else:  # every target of v seen
                work.pop()
                if work:
                    u = work[-1][0]
                    if low[v] < low[u]:
                        low[u] = low[v]
                if low[v] == index[v]:
                    while True:  # v is the root of a component: pop it
                        w = stack.pop()
                        label[w] = comps
                        if w == v:
                            break
                    comps += 1
    return label, comps


def list_terminal(succ: Sequence[Sequence[int]], label: Sequence[int]) -> set[int]:
    """The labels of the components some edge leaves (to another component, or to ERROR): every
    other component is terminal."""
    leaving: set[int] = set()
    for v, targets in enumerate(succ):
        lb = label[v]
        if lb in leaving:
            continue
        for w in targets:
            if w < 0 or label[w] != lb:
                leaving.add(lb)
                break
    return leaving


def reaching(succ: Sequence[Sequence[int]], targets: Iterable[int]) -> set[int]:
    """The states from which one of `targets` can be reached, the targets included."""
    preds: list[list[int]] = [[] for _ in range(len(succ))]
    for v, out in enumerate(succ):
        for w in out:
            if w >= 0:
                preds[w].append(v)
    seen: set[int] = set()
    stack = list(targets)
    while stack:  # (every predecessor pushed in C; one seen already is passed over when popped)
        v = stack.pop()
        if v not in seen:
            seen.add(v)
            stack += preds[v]
    return seen


def cyclic_states(succ: Sequence[Sequence[int]]) -> set[int]:
    """The states on some cycle: in a component of two or more states, or with a self-loop."""
    label, comps = list_components(succ)
    size = [0] * comps
    for lb in label:
        size[lb] += 1
    return {v for v in range(len(succ)) if size[label[v]] > 1 or v in succ[v]}


def bfs_parents(source: int, moves: Callable[[int], Iterable[tuple[int, int]]]
                ) -> dict[int, tuple[int, int]]:
    """The breadth-first tree from `source` over `moves(v)` -> (label, target), in their order:
    each reached state's (parent, label of the step that first reached it); the source's is (-1, -1)."""
    parent: dict[int, tuple[int, int]] = {source: (-1, -1)}
    queue = deque([source])
    while queue:
        u = queue.popleft()
        for lab, v in moves(u):
            if v not in parent:
                parent[v] = (u, lab)
                queue.append(v)
    return parent


def path_labels(parent: dict[int, tuple[int, int]], state: int) -> list[int]:
    """The labels along a bfs_parents tree from its source to `state`."""
    out = []
    while parent[state][0] >= 0:
        state, lab = parent[state]
        out.append(lab)
    return out[::-1]


def shortest_path(source: int, moves: Callable[[int], Iterable[tuple[int, int]]],
                  goal: Callable[[int, int], bool]) -> tuple[list[int], int] | None:
    """Breadth first from `source` over `moves(v)` -> (label, target) pairs, in their order: the
    labels of the shortest path whose last step (from, to) satisfies `goal`, and the state it ends
    in; None when there is none. The last step may return to a state seen before (a cycle back)."""
    parent: dict[int, tuple[int, int]] = {source: (-1, -1)}
    queue = deque([source])
    while queue:
        u = queue.popleft()
        for lab, v in moves(u):
            if goal(u, v):
                path = [lab]
                while u != source:
                    u, a = parent[u]
                    path.append(a)
                return path[::-1], v
            if v not in parent:
                parent[v] = (u, lab)
                queue.append(v)
    return None


def first_cycle(source: int, moves: Sequence[Sequence[tuple[int, int]]]) -> list[tuple[int, int, int]]:
    """The first cycle a depth-first search from `source` closes (moves[v]: (label, target) pairs,
    in order), as (from, label, to) steps from the state it returns to; [] when none is reachable.
    (networkx's find_cycle from a source: the first edge back to a state on the current path.)"""
    path: list[tuple[int, int, int]] = []  # the steps down to the state being expanded
    on_path = {source}
    seen = {source}
    work = [(source, iter(moves[source]))]
    while work:
        v, out = work[-1]
        for lab, w in out:
            if w in on_path:  # a step back onto the path closes the cycle
                path.append((v, lab, w))
                start = next(i for i, (u, _, _) in enumerate(path) if u == w)
                return path[start:]
            if w not in seen:
                seen.add(w)
                on_path.add(w)
                path.append((v, lab, w))
                work.append((w, iter(moves[w])))
                break
        else:
            work.pop()
            on_path.discard(v)
            if path:
                path.pop()
    return []
