"""fsmlang.model.graph: the list and array algorithms agree with each other and with the definitions."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmlang.model import graph


@st.composite
def graphs(draw):
    """Successor lists over n states; -1 stands for ERROR (no state)."""
    n = draw(st.integers(1, 9))
    return [draw(st.lists(st.integers(-1, n - 1), max_size=4)) for _ in range(n)]


def _arrays(succ):
    src = np.array([v for v, out in enumerate(succ) for _ in out], dtype=np.int64)
    dst = np.array([w for out in succ for w in out], dtype=np.int64)
    return src, dst


def _offsets(succ):
    start = np.zeros(len(succ) + 1, dtype=np.int32)
    np.cumsum([len(out) for out in succ], out=start[1:])
    return start


def _reach(succ, v):
    seen, stack = {v}, [v]
    while stack:
        for w in succ[stack.pop()]:
            if w >= 0 and w not in seen:
                seen.add(w)
                stack.append(w)
    return seen


def _partition(label):
    groups = {}
    for v, lb in enumerate(label):
        groups.setdefault(int(lb), set()).add(v)
    return sorted(map(sorted, groups.values()))


@settings(max_examples=150, deadline=None)
@given(graphs())
def test_components_and_terminal_sets_by_definition_and_by_both_representations(succ):
    n = len(succ)
    reach = [_reach(succ, v) for v in range(n)]
    label, count = graph.list_components(succ)
    assert set(label) == set(range(count))
    for u in range(n):
        for v in range(n):
            assert (label[u] == label[v]) == (v in reach[u] and u in reach[v])
    src, dst = _arrays(succ)
    arr = graph.strong_components(graph.csr_by_source(n, src, dst))
    assert _partition(arr) == _partition(label)
    terminal = graph.terminal_components(arr, src, dst)
    leaving = graph.list_terminal(succ, label)
    for v in range(n):  # terminal: what v reaches reaches it back, and no move goes to ERROR
        by_definition = all(v in reach[w] for w in reach[v]) and all(
            d >= 0 for w in reach[v] for d in succ[w])
        assert bool(terminal[arr[v]]) == by_definition == (label[v] not in leaving)


@settings(max_examples=150, deadline=None)
@given(graphs(), st.data())
def test_cycles_reaching_and_shortest_paths(succ, data):
    n = len(succ)
    reach = [_reach(succ, v) for v in range(n)]
    cyclic = graph.cyclic_states(succ)
    assert cyclic == {v for v in range(n) if any(v in reach[w] for w in succ[v] if w >= 0)}
    targets = data.draw(st.lists(st.integers(0, n - 1), max_size=3))
    assert graph.reaching(succ, targets) == {v for v in range(n) if reach[v] & set(targets)}
    moves = [[(k, w) for k, w in enumerate(out) if w >= 0] for out in succ]
    source, target = data.draw(st.integers(0, n - 1)), data.draw(st.integers(0, n - 1))
    found = graph.shortest_path(source, lambda v: moves[v], lambda u, v: v == target)
    depth = graph.bfs_parents(source, lambda v: moves[v])
    if target != source:
        assert (found is None) == (target not in reach[source])
        if found is not None:  # as long as the breadth-first tree's path, and a real walk
            assert len(found[0]) == len(graph.path_labels(depth, target))
            src, dst = _arrays(succ)
            edges = graph.bfs_path(graph.csr_by_source(n, src, dst), source, target)
            assert len(edges) == len(found[0]) and (not edges or int(dst[edges[-1]]) == target)
            assert graph.offsets_path(_offsets(succ), dst, source, target) == edges
            assert graph.bfs_path(graph.csr_by_offsets(_offsets(succ), dst), source, target) == edges
    cycle = graph.first_cycle(source, moves)
    assert bool(cycle) == any(v in cyclic for v in reach[source])
    for (u, k, w), nxt in zip(cycle, cycle[1:] + cycle[:1]):
        assert succ[u][k] == w and w == nxt[0]  # consecutive real steps, back to the first state


@settings(max_examples=60, deadline=None)
@given(graphs())
def test_compiled_terminal_sets_as_scipy(succ):
    from fsmlang.model.graphjit import tarjan_terminal

    n = len(succ)
    src, dst = _arrays(succ)
    src, dst = src.astype(np.int32), dst.astype(np.int32)
    label, terminal = tarjan_terminal(_offsets(succ), dst)
    assert sorted(set(label.tolist())) == list(range(len(terminal)))
    ref = graph.strong_components(graph.csr_by_source(n, src, dst))
    assert _partition(label) == _partition(ref)
    ref_terminal = graph.terminal_components(ref, src, dst)
    assert [bool(terminal[label[v]]) for v in range(n)] == [bool(ref_terminal[ref[v]]) for v in range(n)]
    small_label, small_terminal = graph.terminal_labels(_offsets(succ), dst)  # scipy's way
    assert _partition(small_label) == _partition(ref)
    assert [bool(small_terminal[small_label[v]]) for v in range(n)] == \
        [bool(ref_terminal[ref[v]]) for v in range(n)]


def test_shortest_cycle_compiled_as_in_python(monkeypatch):
    """graph.shortest_cycle: the first edge back to the entry, breadth first in edge order (an
    ERROR edge is no way back), alike in Python and, past JIT_EDGES, compiled."""
    import numpy as np

    from fsmlang.model import graph

    # 0 -> 1 -> 2 -> 0 and 0 -> 3 -> 0 (the shorter, but found second), 1 -> ERROR, 4 unreached
    start = np.array([0, 2, 4, 5, 6, 6], dtype=np.int64)  # state s's edges: start[s]:start[s + 1]
    dst = np.array([1, 3, -1, 2, 0, 0], dtype=np.int32)
    plain = [graph.shortest_cycle(start, dst, s) for s in range(5)]
    monkeypatch.setattr(graph, "JIT_EDGES", 0)
    assert [graph.shortest_cycle(start, dst, s) for s in range(5)] == plain
    assert plain == [[1, 5], [3, 4, 0], [4, 0, 3], [5, 1], []]
