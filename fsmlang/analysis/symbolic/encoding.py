"""Binary encoding of each component's local state over BDD variables, current and next interleaved."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ...model.lts import LTS
from .backend import Manager


def bits_for(n_states: int) -> int:
    """Bits needed to number `n_states` local states (0 for a one-state component)."""
    return max(0, (n_states - 1).bit_length())


@dataclass(frozen=True)
class ComponentVars:
    """The BDD variables of one component: bit j of its local state, most significant first."""

    index: int
    cur: tuple[str, ...]
    nxt: tuple[str, ...]
    # Set on a move into ERROR; only transition counting reads it (ERROR is no local state code).
    err_next: str

    def assignment(self, value: int, next_state: bool = False) -> dict[str, bool]:
        """The literal values that encode local state `value` on the current (or next) bits."""
        names = self.nxt if next_state else self.cur
        width = len(names)
        return {name: bool((value >> (width - 1 - j)) & 1) for j, name in enumerate(names)}

    def decode(self, assignment: dict[str, bool]) -> int:
        """The local state an assignment of the current bits encodes."""
        value = 0
        for name in self.cur:
            value = (value << 1) | int(assignment[name])
        return value


class Encoding:
    """Variables for a list of components, declared in composition order.

    Invariant: the order is comp0.bit0, comp0.bit0', comp0.bit1, comp0.bit1', ..., comp0.err',
    comp1.bit0, ...:
    one component's bits are contiguous, each current bit directly above its next-state twin, and
    components keep the order they are composed in (specifications compose interacting processes
    side by side, as LTSA's `forall [i] (phil[i]:PHIL || fork[i]:FORK)` does).
    """

    def __init__(self, manager: Manager, components: Sequence[LTS]):
        self.manager = manager
        self.components = tuple(components)
        self.vars: list[ComponentVars] = []
        names: list[str] = []
        for i, lts in enumerate(self.components):
            width = bits_for(lts.n_states)
            cur = tuple(f"s{i}_{j}" for j in range(width))
            nxt = tuple(f"s{i}_{j}'" for j in range(width))
            self.vars.append(ComponentVars(i, cur, nxt, f"e{i}'"))
            for c, n in zip(cur, nxt):
                names += [c, n]
            names.append(f"e{i}'")
        manager.declare(names)
        self.cur_vars: tuple[str, ...] = tuple(v for cv in self.vars for v in cv.cur)
        self.n_cur = len(self.cur_vars)

    def local_state(self, i: int, value: int, next_state: bool = False) -> Any:
        """The BDD of component i being in local state `value` (on its current or next bits)."""
        return self.manager.cube(self.vars[i].assignment(value, next_state))

    def local_set(self, i: int, values) -> Any:
        """The BDD of component i being in any of the local states `values` (current bits)."""
        u = self.manager.false
        for v in sorted(set(values)):
            u = u | self.local_state(i, v)
        return u

    def global_state(self, values: Sequence[int]) -> Any:
        """The BDD of the one global state whose local states are `values`."""
        assignment: dict[str, bool] = {}
        for cv, v in zip(self.vars, values):
            assignment.update(cv.assignment(v))
        return self.manager.cube(assignment)

    def pick_state(self, u: Any) -> tuple[int, ...]:
        """One global state (local state numbers, in component order) of the non-empty set u."""
        assignment = self.manager.pick(u, self.cur_vars)
        return tuple(cv.decode(assignment) for cv in self.vars)
