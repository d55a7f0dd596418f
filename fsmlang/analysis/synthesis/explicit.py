"""The explicit arena: the composed game's reachable states, and the fixpoint operators as numpy scatters.

Sets are boolean vectors over the reached states plus one trailing slot for ERROR, always False, so
a move into ERROR is a move out of every set.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ...limits import Limits, active
from ...model.explore import explore
from ...model.lts import LTS
from ...model.product import Product
from ...model.stategraph import StateGraph


class ExplicitArena:
    """The game of the composition of `components`; `controllable[g]` for each global action g."""

    def __init__(self, components: Sequence[LTS], controllable: frozenset[str], name: str,
                 limits: Limits | None = None):
        """The game, explored within `limits` (default: the record in force), whose clock every
        fixpoint step looks at too."""
        self.limits = limits or active()
        self.name = name
        self.graph: StateGraph = explore(Product(tuple(components), name), record_edges=True,
                                         limits=self.limits)
        self.components = tuple(components)
        g = self.graph
        self.n = n = g.n_reached
        self.actions = g.tables.actions
        ctrl_action = np.array([a in controllable for a in self.actions], dtype=bool)
        ctrl_action[0] = False  # tau is the environment's
        src = g.edge_sources().astype(np.int64)
        act = g.edge_act.astype(np.int64)
        dst = np.where(g.edge_dst >= 0, g.edge_dst, n).astype(np.int64)  # ERROR -> slot n
        self.src, self.act, self.dst = src, act, dst
        self.is_ctrl = ctrl_action[act]
        unc = ~self.is_ctrl
        self._u_src, self._u_dst = src[unc], dst[unc]
        self.has_env_move = np.bincount(self._u_src, minlength=n + 1) > 0
        c = np.flatnonzero(self.is_ctrl)
        # controllable moves grouped by (source, action): the controller picks an action, the
        # environment resolves its nondeterminism, so an action is safe iff all its outcomes are
        keys = src[c] * len(self.actions) + act[c]
        uniq, self._c_group = np.unique(keys, return_inverse=True)
        self._c_dst = dst[c]
        self._group_src = uniq // len(self.actions)
        self.n_groups = len(uniq)
        self.all = np.zeros(n + 1, dtype=bool)
        self.all[:n] = True
        self.none = np.zeros(n + 1, dtype=bool)
        self.init = self.none.copy()
        self.init[0] = True
        self.start = 0

    # ---- sets ------------------------------------------------------------------------------------
    def minus(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """a without b."""
        return a & ~b

    def same(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Whether two sets are equal (each fixpoint's step: the clock is looked at)."""
        self.limits.check_time(f"synthesis of {self.name}", None, f"a fixpoint over {self.n:,} states")
        return bool(np.array_equal(a, b))

    def holds_at_init(self, x: np.ndarray) -> bool:
        """Whether the start state is in x."""
        return bool(x[0])

    def contains(self, x: np.ndarray, state: int) -> bool:
        """Whether a state is in x."""
        return bool(x[state])

    def count(self, x: np.ndarray) -> int:
        """How many states x holds."""
        return int(np.count_nonzero(x))

    def local(self, component: int) -> np.ndarray:
        """Each reached state's local state in one component (ERROR's slot reads -1)."""
        g = self.graph
        out = np.full(self.n + 1, -1, dtype=np.int64)
        out[: self.n] = g.tables.decode(g.codes, component)
        return out

    # ---- predecessors ----------------------------------------------------------------------------
    def upre(self, x: np.ndarray) -> np.ndarray:
        """States whose environment moves all stay in x."""
        leaves = np.bincount(self._u_src, weights=~x[self._u_dst], minlength=self.n + 1) > 0
        return self.all & ~leaves

    def safe_actions(self, x: np.ndarray) -> np.ndarray:
        """For each controllable (state, action) group, whether all its outcomes lie in x."""
        bad = np.bincount(self._c_group, weights=~x[self._c_dst], minlength=self.n_groups) > 0
        return ~bad

    def cpre(self, x: np.ndarray) -> np.ndarray:
        """upre(x) where a controllable action stays in x or the environment can move."""
        ok = np.bincount(self._group_src, weights=self.safe_actions(x), minlength=self.n + 1) > 0
        return self.upre(x) & (ok | self.has_env_move)

    def epre(self, x: np.ndarray) -> np.ndarray:
        """States with some move into x."""
        return (np.bincount(self.src, weights=x[self.dst], minlength=self.n + 1) > 0) & self.all

    # ---- strategies ------------------------------------------------------------------------------
    def allowed_moves(self, state: int, into: np.ndarray) -> list[tuple[int, int]]:
        """The (action, target) moves of `state` a controller keeping the play in `into` allows:
        every environment move, and the controllable actions all of whose outcomes lie in `into`."""
        lo, hi = np.searchsorted(self.src, [state, state + 1])
        moves = []
        for k in range(lo, hi):
            a, d = int(self.act[k]), int(self.dst[k])
            if not self.is_ctrl[k]:
                moves.append((a, d))
        ctrl = [(int(self.act[k]), int(self.dst[k])) for k in range(lo, hi) if self.is_ctrl[k]]
        by_action: dict[int, list[int]] = {}
        for a, d in ctrl:
            by_action.setdefault(a, []).append(d)
        for a, ds in by_action.items():
            if all(into[d] for d in ds):
                moves.extend((a, d) for d in ds)
        return [(a, -1 if d == self.n else d) for a, d in moves]

    def key(self, state: int) -> tuple[int, ...]:
        """A state's local states, component by component (the same key the symbolic arena uses)."""
        g = self.graph
        row = g.codes[state: state + 1]
        return tuple(int(g.tables.decode(row, i)[0]) for i in range(g.tables.k))

    def state_label(self, state: int, named: int) -> str:
        """A reached state's composite name over its first `named` components (not the observers)."""
        local = self.key(state)  # the components' own state names, as the symbolic arena reads them
        parts = [self.components[i].state_names[local[i]] for i in range(named)]
        return parts[0] if len(parts) == 1 else "(" + ",".join(parts) + ")"
