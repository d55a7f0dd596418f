"""Partial-order reduction for deadlock and safety: stubborn sets on a product's local states.

In a state, a stubborn set T of actions is closed under two rules (Valmari's, for synchronising
components): an enabled action brings in every action locally enabled in each of its participants
(whatever could take a participant away from it); a disabled action brings in every action locally
enabled in one participant that blocks it (only those can move that participant towards it).
Following only the enabled actions of T preserves every reachable deadlock (D1, D2); ERROR is
LTSA's global sink, so it is a deadlock too, and a state whose chosen set holds a step into ERROR
is expanded fully (such a step commutes with nothing), so that each component's violation, not
just some ERROR, stays reachable. Counts
of states and transitions are those of the reduced graph; traces are valid, not always shortest.

Not sound for priority (`<<`, `>>`: enabledness there depends on other actions) or for progress and
LTL (cycles and terminal sets are not preserved): `reduction_applies` says where it is used. A state
where some component can do tau is expanded fully (tau's participant is not recorded per edge).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..limits import Limits, active

if TYPE_CHECKING:
    import numpy as np

    from ..model.packed import PackedTables
    from ..model.product import Product
    from ..model.stategraph import StateGraph

__all__ = ["REDUCTIONS", "explore_reduced", "first_deadlock", "reduction_applies"]

REDUCTIONS = ("none", "por")


def reduction_applies(product: Product) -> bool:
    """Whether stubborn sets preserve this product's deadlocks and ERROR (no priority operator)."""
    return product.priority is None and len(product.components) > 1


class _Stubborn:
    """Per component and local state, the actions it can take there; per action, its participants."""

    def __init__(self, t: PackedTables):
        import numpy as np

        self.k = t.k
        self.parts: list[tuple[int, ...]] = [tuple(p.machine for p in t.local[g]) for g in range(t.n_actions)]
        sizes = t.sizes.tolist()
        self.local: list[list[tuple[int, ...]]] = []  # local[i][l]: actions enabled in i at l
        self.tau: list[list[bool]] = []
        for i in range(self.k):
            acts: list[list[int]] = [[] for _ in range(sizes[i])]
            for g in range(1, t.n_actions):
                for p in t.local[g]:
                    if p.machine == i:
                        for state in np.flatnonzero(p.count > 0).tolist():
                            acts[state].append(g)
            self.local.append([tuple(a) for a in acts])
            has_tau = [False] * sizes[i]
            for p in t.local[0]:
                if p.machine == i:
                    has_tau = (p.count > 0).tolist()
            self.tau.append(has_tau)

    def ample(self, locs: list[int], enabled: set[int]) -> set[int] | None:
        """The smallest stubborn set's enabled actions over the seeds tried; None: expand fully."""
        best: set[int] | None = None
        for seed in sorted(enabled):
            found = self._closure(seed, locs, enabled)
            if found is None:
                return None
            if best is None or len(found) < len(best):
                best = found
                if len(best) == 1:
                    break
        return best

    def _closure(self, seed: int, locs: list[int], enabled: set[int]) -> set[int] | None:
        stubborn = {seed}
        work = [seed]
        pulled: set[int] = set()
        while work:
            y = work.pop()
            parts = self.parts[y]
            if y not in enabled:  # one participant that blocks it is enough
                parts = next(((i,) for i in parts if y not in self.local[i][locs[i]]), parts)
            for i in parts:
                if i in pulled:
                    continue
                pulled.add(i)
                if self.tau[i][locs[i]]:
                    return None
                for z in self.local[i][locs[i]]:
                    if z not in stubborn:
                        stubborn.add(z)
                        work.append(z)
        return stubborn & enabled


def _edge_filter():
    """The explore() edge filter that keeps, per state, the edges of its stubborn set."""
    import numpy as np

    cache: dict[int, _Stubborn] = {}

    def keep(t: PackedTables, codes: np.ndarray, rows: np.ndarray, act: np.ndarray,
             err: np.ndarray) -> np.ndarray:
        sb = cache.get(id(t))
        if sb is None:
            sb = cache[id(t)] = _Stubborn(t)
        m = len(codes)
        locs = np.stack([t.decode(codes, i) for i in range(t.k)], axis=1).tolist() if m else []
        enabled: list[set[int]] = [set() for _ in range(m)]
        for r, a in zip(rows.tolist(), act.tolist()):
            enabled[r].add(a)
        failing: dict[int, set[int]] = {}  # row -> actions with a step into ERROR there
        bad = np.flatnonzero(err >= 0)
        for r, a in zip(rows[bad].tolist(), act[bad].tolist()):
            failing.setdefault(r, set()).add(a)
        allowed: list[set[int] | None] = []
        for r in range(m):
            en = enabled[r]
            chosen = None if (not en or 0 in en) else sb.ample(locs[r], en)
            if chosen is not None and r in failing and chosen & failing[r]:
                chosen = None  # a step into ERROR commutes with nothing: expand this state fully
            allowed.append(chosen)
        mask = [allowed[r] is None or a in allowed[r] for r, a in zip(rows.tolist(), act.tolist())]
        return np.array(mask, dtype=bool)

    return keep


def explore_reduced(product: Product, *, limits: Limits, on_progress=None) -> StateGraph:
    """Breadth-first search of `product` along stubborn sets only (see the module's soundness notes),
    within `limits`."""
    from ..model.explore import explore

    return explore(product, record_edges=False, limits=limits, on_progress=on_progress,
                   edge_filter=_edge_filter())


def first_deadlock(product: Product, *, budget: int, limits: Limits | None = None) -> dict | None:
    """Depth-first search along stubborn sets, stopping at the first deadlock (not END) it meets.

    Only for products where no component can reach ERROR (so a deadlock is the whole safety answer).
    Returns {trace, state, states, transitions} with action ids, or None when `budget` states were
    explored without meeting one (the caller then searches the whole reduced graph breadth first).
    `limits` (default: the record in force) has its clock looked at every 1,024 states.
    """
    from ..model.expand import expand
    from ..model.packed import PackedTables

    limits = limits or active()
    limits.check(product.name, product.span, "before a depth-first hunt for a deadlock")
    t = PackedTables(product, limits)
    sb = _Stubborn(t)
    start = t.start_code()
    seen = {start.tobytes()}
    # each frame: (packed state, its successors to try as (action, packed successor), next index)
    stack: list[list] = []
    n_edges = 0

    def successors(code: np.ndarray):
        rows, act, dst, _err = expand(t, code)
        if not len(rows):
            return None
        acts = act.tolist()
        enabled = set(acts)
        locs = [int(t.decode(code, i)[0]) for i in range(t.k)]
        allowed = None if 0 in enabled else sb.ample(locs, enabled)
        return [(a, dst[j: j + 1]) for j, a in enumerate(acts) if allowed is None or a in allowed]

    def push(code: np.ndarray) -> bool:
        succ = successors(code)
        if succ is None:
            return not bool(t.is_end(code)[0])  # a deadlock
        stack.append([code, succ, 0])
        return False

    if push(start):
        return {"trace": [], "state": start, "states": 1, "transitions": 0}
    while stack:
        frame = stack[-1]
        code, succ, k = frame
        if k == len(succ):
            stack.pop()
            continue
        frame[2] = k + 1
        _a, nxt = succ[k]
        n_edges += 1
        key = nxt.tobytes()
        if key in seen:
            continue
        seen.add(key)
        if len(seen) % 1024 == 0:
            limits.check(product.name, product.span, f"{len(seen):,} states reached depth first")
        if push(nxt):  # every frame's index is one past the step it took: the trace
            trace = [f[1][f[2] - 1][0] for f in stack]
            return {"trace": trace, "state": nxt, "states": len(seen), "transitions": n_edges}
        if len(seen) >= budget:
            return None
    return None
