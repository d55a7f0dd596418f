"""The lazy parallel composition (LTSA's `||`): the components, and the hiding and priority on top.

It holds no states: fsmlang.model.explore searches it, fsmlang.model.compose materialises it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from ..diagnostics import Span
from ..limits import DEFAULT_MAX_STATES  # (re-exported: the one default is fsmlang.limits')
from .lts import LTS, TAU

if TYPE_CHECKING:
    import numpy as np

__all__ = ["DEFAULT_MAX_STATES", "Product"]



@dataclass(frozen=True, eq=False)
class Product:
    """A lazy parallel composition: the components, and what LTSA applies to the composite.

    `hidden` with `expose=False` is `\\{...}` (those labels become tau), with `expose=True` it is
    `@{...}` (all others become tau); hiding changes names only, never the state space.
    `priority` with `priority_low=False` is `<< {...}`, with True it is `>> {...}`.
    """

    components: tuple[LTS, ...]
    name: str = "||"
    hidden: frozenset[str] | None = None
    expose: bool = False
    priority: frozenset[str] | None = None
    priority_low: bool = False
    span: Span | None = field(default=None, repr=False)
    # Name composite states by the components' full path-like state names (`--long-names`).
    long_names: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "components", tuple(self.components))
        if not self.components:
            raise ValueError("a composition needs at least one component")
        if self.hidden is not None:
            object.__setattr__(self, "hidden", frozenset(self.hidden))
        if self.priority is not None:
            object.__setattr__(self, "priority", frozenset(self.priority))

    @property
    def actions(self) -> tuple[str, ...]:
        """The composite alphabet before hiding: tau, then each component's actions in order, first use."""
        seen: dict[str, None] = {TAU: None}
        for c in self.components:
            for a in c.actions[1:]:
                seen.setdefault(a, None)
        return tuple(seen)

    def visible_mask(self) -> np.ndarray:
        """For each composite action, whether it stays visible after hiding (tau never is)."""
        import numpy as np  # here: a Product is built before anything needs numpy

        from .ops import covered_by

        acts = self.actions
        mask = np.ones(len(acts), dtype=bool)
        mask[0] = False
        if self.hidden is not None:
            for i, a in enumerate(acts[1:], start=1):
                inside = covered_by(a, self.hidden)
                mask[i] = inside if self.expose else not inside
        return mask
