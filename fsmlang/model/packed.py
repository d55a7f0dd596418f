"""A product as integer tables: global actions, each one's participants, radix packing, END rule, priority.

A product state is a mixed-radix number over the components' local states, packed in as few int64
words as the sizes allow; explore.py, expand.py and the partial-order reduction read these tables.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..limits import Limits
from .naming import component_state_names
from .product import Product

__all__ = ["LocalMoves", "PackedTables"]

_WORD_LIMIT = 1 << 62            # the radix product packed into one int64 word stays below this


@dataclass
class LocalMoves:
    """One component's transitions on one global action: per local state a count and CSR targets."""

    machine: int
    count: np.ndarray    # int32[n_states]: transitions on this action from each local state
    start: np.ndarray    # int64[n_states]: offset of the first target in `targets`
    targets: np.ndarray  # int32: targets (ERROR = -1), in the component's transition order
    nxt: np.ndarray | None  # int32[n_states] when deterministic: the target, or -2 when not enabled
    # when deterministic: int64[n_states], what the step adds to the component's word (ERROR: as 0)
    delta: np.ndarray | None = None
    can_fail: bool = False  # some transition on this action goes to ERROR


class PackedTables:
    """Integer tables for a product: global actions, participants, radix packing, END rule, priority."""

    def __init__(self, product: Product, limits: Limits | None = None):
        """The tables of `product`; `limits` (if given) has its clock looked at per component."""
        comps = product.components
        self.k = len(comps)
        self.actions = product.actions
        index = {a: i for i, a in enumerate(self.actions)}
        self.n_actions = len(self.actions)
        self.sizes = np.array([c.n_states for c in comps], dtype=np.int64)
        # Radix packing: components fill words greedily; base[i] is i's place value inside word[i].
        self.word = np.zeros(self.k, dtype=np.int64)
        self.base = np.zeros(self.k, dtype=np.int64)
        w, place = 0, 1
        for i, n in enumerate(self.sizes.tolist()):
            if place * n >= _WORD_LIMIT:
                w, place = w + 1, 1
            self.word[i], self.base[i] = w, place
            place *= n
        self.n_words = w + 1
        # Per global action, the participating components' tables (tau: every component with a tau).
        self.local: list[list[LocalMoves]] = [[] for _ in range(self.n_actions)]
        for i, c in enumerate(comps):
            if limits is not None:
                limits.check_time(product.name, product.span,
                                  f"packing the tables of {i:,} of {self.k:,} components")
            gmap = np.array([index[a] for a in c.actions], dtype=np.int64)
            tr = np.array(c.transitions, dtype=np.int64).reshape(-1, 3)
            ga = gmap[tr[:, 1]] if len(tr) else np.zeros(0, dtype=np.int64)
            # rows grouped by global action once (a stable sort keeps each group's (src, action,
            # dst) order): one slice per action, linear in the alphabet instead of quadratic
            order = np.argsort(ga, kind="stable")
            tr, ga = tr[order], ga[order]
            lo = np.searchsorted(ga, gmap, side="left")
            hi = np.searchsorted(ga, gmap, side="right")
            for g, a, b in zip(gmap.tolist(), lo.tolist(), hi.tolist()):
                sel = tr[a:b]
                if g == 0 and len(sel) == 0:
                    continue  # tau is nobody's to share: only components that have a tau step
                count = np.bincount(sel[:, 0], minlength=c.n_states).astype(np.int32)
                start = np.zeros(c.n_states, dtype=np.int64)
                np.cumsum(count[:-1], out=start[1:])
                targets = sel[:, 2].astype(np.int32)  # sel is sorted by (src, action, dst)
                nxt = delta = None
                if count.max(initial=0) <= 1:
                    nxt = np.full(c.n_states, -2, dtype=np.int32)
                    nxt[sel[:, 0]] = targets
                    delta = (np.maximum(nxt, 0).astype(np.int64) - np.arange(c.n_states)) * int(self.base[i])
                can_fail = bool((targets < 0).any())
                self.local[g].append(LocalMoves(i, count, start, targets, nxt, delta, can_fail))
        # LTSA's END rule (Analyser.isEND): endseq is the component's END state or -1.
        self.endseq = np.array([min(c.end_states) if c.end_states else -1 for c in comps], dtype=np.int64)
        terminating: set[str] = set()
        nonterminating: set[str] = set()
        for c, e in zip(comps, self.endseq.tolist()):
            (terminating if e > 0 else nonterminating).update(c.actions)
        self.can_terminate = bool(np.any(self.endseq >= 0)) and nonterminating <= terminating
        # Priority: which global actions count as high (Analyser's highAction bit set).
        self.high: np.ndarray | None = None
        if product.priority is not None:
            from .ops import covered_by

            marked = np.array([covered_by(a, product.priority) for a in self.actions], dtype=bool)
            self.high = ~marked if product.priority_low else marked
            self.high[0] = product.priority_low  # tau is high exactly under `>>`
        self.visible = product.visible_mask()
        self.emit_order = [g for g in range(1, self.n_actions) if not self.visible[g]] + \
            [g for g in range(1, self.n_actions) if self.visible[g]]
        # component state names as LTSA gives them (named states by name, the others by number);
        # a lone component is the process itself and keeps its own names
        long = product.long_names or len(comps) == 1
        self.names = [component_state_names(c, long) for c in comps]
        self.comp_names = [c.name for c in comps]
        self.is_property = [c.is_property for c in comps]

    def start_code(self) -> np.ndarray:
        """The packed start state (every component in its state 0)."""
        return np.zeros((1, self.n_words), dtype=np.int64)

    def decode(self, codes: np.ndarray, i: int) -> np.ndarray:
        """Component i's local states (int32) in the packed `codes`."""
        return ((codes[:, self.word[i]] // self.base[i]) % self.sizes[i]).astype(np.int32)

    def is_end(self, codes: np.ndarray) -> np.ndarray:
        """LTSA's isEND for each packed state (only meaningful where there are no successors)."""
        out = np.full(len(codes), self.can_terminate, dtype=bool)
        if not self.can_terminate:
            return out
        for i in np.flatnonzero(self.endseq >= 0).tolist():
            out &= self.decode(codes, i) == self.endseq[i]
        return out


