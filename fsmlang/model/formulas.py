"""The properties the checks read, as plain data: fluent LTL formulas, fluents, progress sets.

They sit below the front end (which lowers FSP's `assert`, `fluent` and `progress` into them) and
below the analyses that check them, so neither depends on the other for its vocabulary.
"""

from __future__ import annotations

from collections.abc import Iterator

from ..diagnostics import Span
from ..records import record, seal


# ---- formulas ------------------------------------------------------------------------------------
@record
class TrueF:
    """true"""


@record
class FalseF:
    """false"""


@record
class Atom:
    """A fluent name, or an action name meaning 'that action just happened'."""

    name: str


@record
class Not:
    """!operand"""

    operand: Formula


@record
class And:
    """left && right"""

    left: Formula
    right: Formula


@record
class Or:
    """left || right"""

    left: Formula
    right: Formula


@record
class Implies:
    """left -> right"""

    left: Formula
    right: Formula


@record
class Iff:
    """left <-> right"""

    left: Formula
    right: Formula


@record
class Next:
    """X operand"""

    operand: Formula


@record
class Always:
    """[] operand"""

    operand: Formula


@record
class Eventually:
    """<> operand"""

    operand: Formula


@record
class Until:
    """left U right (strong: right must happen)"""

    left: Formula
    right: Formula


@record
class WeakUntil:
    """left W right (left U right, or left forever)"""

    left: Formula
    right: Formula


Formula = (TrueF | FalseF | Atom | Not | And | Or | Implies | Iff | Next | Always | Eventually
           | Until | WeakUntil)


@record
class Fluent:
    """LTSA's `fluent NAME = <{initiating}, {terminating}> initially B`."""

    name: str
    initiating: frozenset[str]
    terminating: frozenset[str]
    initially: bool = False

    def __post_init__(self) -> None:
        both = self.initiating & self.terminating
        if both:
            raise ValueError(f"fluent {self.name}: initiating and terminating sets share "
                             f"{', '.join(sorted(both))} (LTSA: 'True & False sets must be disjoint')")


def subformulas(formula) -> Iterator:
    """`formula` and each subformula in pre-order (operand, left, right), a shared object once: on
    an explicit stack, since a formula may be any depth (`F && F && ...` 50,000 long)."""
    stack = [formula]
    seen: set[int] = set()
    while stack:
        f = stack.pop()
        if id(f) in seen:
            continue
        seen.add(id(f))
        yield f
        for attr in ("right", "left", "operand"):  # pushed last first: popped in reading order
            sub = getattr(f, attr, None)
            if sub is not None:
                stack.append(sub)


def atoms_of(formula) -> frozenset[str]:
    """The atom names a formula uses (walked on an explicit stack: a formula may be any depth)."""
    out: set[str] = set()
    stack = [formula]
    seen: set[int] = set()  # subformula objects visited (a shared one is walked once)
    while stack:
        f = stack.pop()
        if id(f) in seen:
            continue
        seen.add(id(f))
        if isinstance(f, Atom):
            out.add(f.name)
            continue
        for attr in ("operand", "left", "right"):
            sub = getattr(f, attr, None)
            if sub is not None:
                stack.append(sub)
    return frozenset(out)


# ---- progress ----------------------------------------------------------------------------------
@record
class ProgressSpec:
    """`progress name = actions` or, with a condition, `progress name = if condition then actions`."""

    name: str
    actions: frozenset[str]
    condition: frozenset[str] | None = None
    span: Span | None = None

    def violated_by(self, present: frozenset[str]) -> bool:
        """Whether a terminal set whose actions are `present` violates this progress property."""
        if self.condition is None:
            return not (present & self.actions)
        return bool(present & self.condition) and not (present & self.actions)


seal(__name__)  # the records above get their methods, made at once
