"""The LTL product (system x fluents x Büchi automaton) searched in compiled code (numba).

The kernels below are plain Python functions; `_compile` replaces them by numba's compiled ones
(cached on disk) once a product is big or numba is imported anyway: a small check does not pay
numba's import (~0.5 s), and both paths run the same code.

The system comes as integer edge arrays (CSR by source, as the explicit engine explores it); a
product state is one int64 key, (system state * fluent valuations + fluent bits) * automaton states
+ automaton state, interned in an open-addressing table. The search is breadth first, so parent
pointers give shortest traces; successors are taken in the system's edge order, then the free
actions, then the automaton's move order, so states are numbered as fsmlang.analysis.ltl documents.
"""

from __future__ import annotations

import sys
from collections.abc import Callable

import numpy as np

__all__ = ["product_search"]

_MUL = np.uint64(0x9E3779B97F4A7C15)
_SHIFT = np.uint64(31)

# status codes of _search
OK, TOO_MANY, BAD, PAUSED = 0, 1, 2, 3
_MAX_STATES = (1 << 31) - 1  # states are numbered in int32 edge arrays
# Key spaces up to this size are indexed by one int32 array (64 MiB at most) instead of hashed:
# a direct look-up where a hash probe misses the cache on every edge
DENSE_KEYS = 1 << 24


def _grow(a, n):
    """`a` copied into an array of at least n entries (doubling)."""
    out = np.empty(max(2 * len(a), n), a.dtype)
    out[: len(a)] = a
    return out


def _rehash(keys, n, size):
    """A slot table of `size` rows (a power of two), each (key, id) or (-1, -1), for keys[:n]."""
    slots = np.full((size, 2), -1, np.int64)
    for i in range(n):
        p = _slot(slots, keys[i])
        slots[p, 0], slots[p, 1] = keys[i], i
    return slots


def _slot(slots, key):
    """The row of `key` in the slot table, or the free row where it belongs (linear probing)."""
    mask = np.int64(len(slots) - 1)
    h = np.uint64(key) * _MUL
    h ^= h >> _SHIFT
    p = np.int64(h & np.uint64(mask))
    while slots[p, 0] >= 0 and slots[p, 0] != key:
        p = (p + 1) & mask
    return p


def _find(nk, dense, slots):
    """(id of key nk or -1, its slot row or -1 when the dense index answers)."""
    if len(dense):
        return dense[nk], -1
    p = _slot(slots, nk)
    return slots[p, 1], p


def _store(nk, j, p, dense, slots):
    """Record key nk as id j (at slot row p when hashed)."""
    if p < 0:
        dense[nk] = j
    else:
        slots[p, 0], slots[p, 1] = nk, j


def _automaton_moves(q, val, sink, ba_start, ba_succ, pos, neg, moves):
    """Fill `moves` with the automaton states q may enter reading `val` (the sink when none
    may, and from the sink); returns how many."""
    if q == sink:
        moves[0] = sink
        return 1
    n_moves = 0
    for k in range(ba_start[q], ba_start[q + 1]):
        r = ba_succ[k]
        if (val & pos[r]) == pos[r] and (val & neg[r]) == 0:
            moves[n_moves] = r
            n_moves += 1
    if n_moves == 0:
        moves[0] = sink
        n_moves = 1
    return n_moves


def _dooms(q, moves, n_moves, doomed):
    """Whether the step from automaton state q to `moves[:n_moves]` enters a doomed state first."""
    if doomed[q]:
        return False
    for k in range(n_moves):
        if doomed[moves[k]]:
            return True
    return False


def _expand(i, key, system, automaton, n_f, max_states, want_edges, stop_at_bad, dense, store,
            ctr, moves):
    """Every step out of product state i (room for its successors is reserved): new states are
    numbered, edges kept. Returns OK, TOO_MANY, or BAD (stopped at the first doomed step)."""
    sys_start, sys_act, sys_dst, free_acts, set_mask, clear_mask, act_bits = system
    ba_start, ba_succ, pos, neg, doomed = automaton
    keys, parent, via, slots, esrc, edst, eact = store
    n_q = len(doomed)
    q, f, m = key % n_q, (key // n_q) % n_f, key // (n_q * n_f)
    hi = sys_start[m + 1]
    for e in range(sys_start[m], hi + len(free_acts)):
        if e < hi:
            act, d = sys_act[e], sys_dst[e]
        else:  # a free action: the system stays where it is
            act, d = free_acts[e - hi], m
        f2 = (f | set_mask[act]) & ~clear_mask[act]
        n_moves = _automaton_moves(q, f2 | act_bits[act], n_q - 1, ba_start, ba_succ, pos, neg,
                                   moves)
        if ctr[3] < 0 and _dooms(q, moves, n_moves, doomed):
            ctr[3], ctr[4], ctr[5] = i, act, d
            if stop_at_bad:
                return BAD
        if d < 0:  # into ERROR: the execution ends here, no product state beyond
            continue
        for k in range(n_moves):
            nk = (d * n_f + f2) * n_q + moves[k]
            j, p = _find(nk, dense, slots)
            if j < 0:  # a new state, numbered in order of first reach
                j = ctr[0]
                if j >= max_states:
                    return TOO_MANY
                keys[j], parent[j], via[j] = nk, i, act
                ctr[0] = j + 1
                _store(nk, j, p, dense, slots)
            if want_edges:
                esrc[ctr[2]], edst[ctr[2]], eact[ctr[2]] = i, j, act
                ctr[2] += 1
    return OK


def _search(system, automaton, n_f, max_states, want_edges, stop_at_bad, dense, store, ctr,
            i_stop):
    """Breadth-first product search from state ctr[1] up to `i_stop` (exclusive), resumable:
    `ctr` holds (states, next state to expand, edges, first doomed step's source, action, system
    target); `store` (keys, parent, via, slots, edge src/dst/act) grows as needed. `dense` (an id
    per key, -1 unseen) replaces the hash table where the key space is small (empty: hash).
    Returns (status, store)."""
    keys, parent, via, slots, esrc, edst, eact = store
    n_q = len(automaton[4])
    moves = np.empty(len(automaton[1]) + 1, np.int64)
    status = OK
    while ctr[1] < ctr[0] and ctr[1] < i_stop:
        i = ctr[1]
        m = keys[i] // (n_q * n_f)
        room = (system[0][m + 1] - system[0][m] + len(system[3])) * n_q  # successors at most
        if ctr[0] + room > len(keys):
            keys, parent, via = _grow(keys, ctr[0] + room), _grow(parent, ctr[0] + room), \
                _grow(via, ctr[0] + room)
        if want_edges and ctr[2] + room > len(esrc):
            esrc, edst = _grow(esrc, ctr[2] + room), _grow(edst, ctr[2] + room)
            eact = _grow(eact, ctr[2] + room)
        if len(dense) == 0 and 2 * (ctr[0] + room) > len(slots):  # at most half full
            slots = _rehash(keys, ctr[0], 4 * len(slots))
        store = (keys, parent, via, slots, esrc, edst, eact)
        status = _expand(i, keys[i], system, automaton, n_f, max_states, want_edges, stop_at_bad,
                         dense, store, ctr, moves)
        if status != OK:
            break
        ctr[1] = i + 1
    if status == OK and ctr[1] < ctr[0]:
        status = PAUSED
    return status, (keys, parent, via, slots, esrc, edst, eact)


# the functions numba compiles, each calling the others through this module's globals
_KERNELS = ("_grow", "_rehash", "_slot", "_find", "_store", "_automaton_moves", "_dooms",
            "_expand", "_search")
SLICE = 1 << 16  # product states expanded between two looks at the memory and time budgets
# products with more system transitions x automaton states than this are searched compiled
COMPILE_WORK = 1 << 14
_compiled = False  # whether _compile has swapped the kernels


def _compile(work: int) -> None:
    """Swap the kernels for their compiled versions when `work` is large or numba is loaded."""
    global _compiled
    if _compiled or (work < COMPILE_WORK and "numba" not in sys.modules):
        return
    from numba import njit

    g = globals()
    for name in _KERNELS:
        g[name] = njit(cache=True, nogil=True)(g[name])
    _compiled = True


def product_search(system: tuple, automaton: tuple, f0: int, n_f: int, max_states: int,
                   want_edges: bool, stop_at_bad: bool, checkpoint: Callable[[int, int], None]
                   ) -> dict:
    """The reachable product, breadth first (see the module doc). `system` is (CSR offsets,
    actions, targets, free actions, fluent set / clear masks, action bits), `automaton` (CSR
    offsets, successors, positive / negative literal masks, doomed flags with the sink's last).
    `checkpoint(states, edges)` runs between slices of the search (the budgets: it raises to stop).
    `status` is TOO_MANY past `max_states` or 2**31 - 1 states (the arrays hold the part searched)."""
    i64 = np.int64
    system = tuple(a.astype(i64, copy=False) for a in system)
    automaton = (*(a.astype(i64, copy=False) for a in automaton[:4]), automaton[4].astype(np.bool_))
    n_q = len(automaton[4])
    n_keys = (len(system[0]) - 1) * int(n_f) * n_q
    dense = np.full(n_keys if n_keys <= DENSE_KEYS else 0, -1, dtype=np.int32)
    keys = np.empty(1 << 12, i64)   # keys[:n]: the states in breadth-first order
    parent = np.empty(1 << 12, i64)  # the state each was first reached from
    via = np.empty(1 << 12, np.int32)  # ... and the action of that step
    keys[0], parent[0], via[0] = int(f0) * n_q, -1, -1  # system state 0, automaton state 0
    edges = [np.empty(1 << 12 if want_edges else 0, np.int32) for _ in range(3)]
    _compile(len(system[1]) * n_q)
    with np.errstate(over="ignore"):  # the hash wraps around in 64 bits, as intended
        slots = _rehash(keys, 1, 1 << 13) if len(dense) == 0 else np.full((1, 2), -1, i64)
    if len(dense):
        dense[keys[0]] = 0
    store = (keys, parent, via, slots, *edges)
    ctr = np.array([1, 0, 0, -1, -1, -1], dtype=i64)
    limit = min(int(max_states), _MAX_STATES)
    status = PAUSED
    while status == PAUSED:
        checkpoint(int(ctr[0]), int(ctr[2]))
        with np.errstate(over="ignore"):
            status, store = _search(system, automaton, int(n_f), limit, bool(want_edges),
                                    bool(stop_at_bad), dense, store, ctr, int(ctr[1]) + SLICE)
    n, n_edges = int(ctr[0]), int(ctr[2])
    return {"status": TOO_MANY if status == TOO_MANY else OK, "keys": store[0][:n],
            "parent": store[1][:n], "via": store[2][:n], "src": store[4][:n_edges],
            "dst": store[5][:n_edges], "act": store[6][:n_edges],
            "first_bad": None if ctr[3] < 0 else (int(ctr[3]), int(ctr[4]), int(ctr[5]))}
