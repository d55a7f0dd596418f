"""What a controller must achieve: MTSA's `controllerSpec`, as plain data the solvers read."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ...diagnostics import Span
from ...model.formulas import subformulas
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
    for f in subformulas(formula):
        if not isinstance(f, PROPOSITIONAL):
            raise ValueError(f"{name}: a goal must be a proposition over fluents, not a temporal "
                             f"formula ({type(f).__name__})")


def evaluate(formula, value_of: Mapping[str, Any], true: Any, false: Any) -> Any:
    """The set where a proposition holds, from the set of each fluent (`true`/`false`: all, none).

    Sets need only `&`, `|` and `~` (numpy boolean vectors or BDDs); the caller intersects the result
    with its state space, since `~` complements within whatever universe the sets live in. Post
    order on an explicit stack (a proposition may be any depth); a shared subformula once.
    """
    done: dict[int, Any] = {}
    stack = [(formula, False)]
    while stack:
        f, expanded = stack.pop()
        if id(f) in done:
            continue
        if isinstance(f, TrueF):
            done[id(f)] = true
        elif isinstance(f, FalseF):
            done[id(f)] = false
        elif isinstance(f, Atom):
            done[id(f)] = value_of[f.name]
        elif not expanded:
            stack.append((f, True))
            stack.extend((sub, False) for sub in _operands(f))
        elif isinstance(f, Not):
            done[id(f)] = ~done[id(f.operand)]
        else:
            done[id(f)] = _connective(f, done[id(f.left)], done[id(f.right)])
    return done[id(formula)]


def _operands(f) -> tuple:
    """The direct subformulas of a connective."""
    return (f.operand,) if isinstance(f, Not) else (f.right, f.left)


def _connective(f, left: Any, right: Any) -> Any:
    """The set of `left op right` for the connective f."""
    if isinstance(f, And):
        return left & right
    if isinstance(f, Or):
        return left | right
    if isinstance(f, Implies):
        return ~left | right
    return (~left | right) & (left | ~right)  # Iff
