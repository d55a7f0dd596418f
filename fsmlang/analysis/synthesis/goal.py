"""What a controller must achieve: MTSA's `controllerSpec`, as plain data the solvers read."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ...diagnostics import Span
from ...model.lts import LTS
from ..ltl import And, Atom, FalseF, Fluent, Iff, Implies, Not, Or, TrueF

# A goal or assumption is a proposition over fluents: an Atom names a fluent, the connectives combine.
PROPOSITIONAL = (TrueF, FalseF, Atom, Not, And, Or, Implies, Iff)


@dataclass(frozen=True)
class Proposition:
    """A named state predicate over fluents (an `assert` of MTSA's assumption/liveness lists)."""

    name: str
    formula: object
    span: Span | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Goal:
    """MTSA's `controllerSpec G = {safety = {...} assumption = {...} liveness = {...} controllable =
    {...} marking = {...} nonblocking}`.

    Invariants: `safety` are property LTSs (their ERROR is the violation); assumptions and liveness
    goals are propositions over `fluents` (an atom that names no fluent is an action: true just after
    it happened, as in LTSA's LTL); actions outside `controllable` are the environment's.
    """

    name: str
    controllable: frozenset[str]
    safety: tuple[LTS, ...] = ()
    assumptions: tuple[Proposition, ...] = ()
    liveness: tuple[Proposition, ...] = ()
    fluents: Mapping[str, Fluent] = field(default_factory=dict)
    marking: frozenset[str] = frozenset()
    nonblocking: bool = False
    span: Span | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        for p in self.assumptions + self.liveness:
            _check_propositional(p.formula, p.name, self.fluents)


def _check_propositional(formula, name: str, fluents: Mapping[str, Fluent]) -> None:
    """Raise ValueError where a goal uses a temporal operator or an undefined fluent."""
    if not isinstance(formula, PROPOSITIONAL):
        raise ValueError(f"{name}: a goal must be a proposition over fluents, not a temporal formula "
                         f"({type(formula).__name__})")
    for attr in ("operand", "left", "right"):
        sub = getattr(formula, attr, None)
        if sub is not None:
            _check_propositional(sub, name, fluents)


def evaluate(formula, value_of: Mapping[str, Any], true: Any, false: Any) -> Any:
    """The set where a proposition holds, from the set of each fluent (`true`/`false`: all, none).

    Sets need only `&`, `|` and `~` (numpy boolean vectors or BDDs); the caller intersects the result
    with its state space, since `~` complements within whatever universe the sets live in.
    """
    if isinstance(formula, TrueF):
        return true
    if isinstance(formula, FalseF):
        return false
    if isinstance(formula, Atom):
        return value_of[formula.name]
    if isinstance(formula, Not):
        return ~evaluate(formula.operand, value_of, true, false)
    left = evaluate(formula.left, value_of, true, false)
    right = evaluate(formula.right, value_of, true, false)
    if isinstance(formula, And):
        return left & right
    if isinstance(formula, Or):
        return left | right
    if isinstance(formula, Implies):
        return ~left | right
    return (~left | right) & (left | ~right)  # Iff
