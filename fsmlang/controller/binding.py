"""Binding a spec to a robot: each state to a behaviour, each releaser to a perception predicate.

`bind` checks the binding against the spec once, up front, and reports everything missing or extra in
one error, so a simulator never meets an unbound state or a releaser nobody evaluates.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping
from numbers import Real
from typing import Any

import numpy as np

from ..diagnostics import UsageError, did_you_mean
from ..model.lts import LTS
from .runtime import Controller, TeamController
from .standalone import TableController
from .table import ControllerTable


class SchemaBlend(Mapping):
    """An immutable named set of weighted motor schemas, schema name -> weight (a behaviour as data)."""

    def __init__(self, weights: Mapping[str, float]) -> None:
        items = {}
        for name, w in weights.items():
            if not isinstance(name, str) or not name:
                raise ValueError(f"motor schema names must be non-empty strings, got {name!r}")
            if isinstance(w, bool) or not isinstance(w, Real) or not math.isfinite(w):
                raise ValueError(f"weight of motor schema {name!r} must be a finite number, got {w!r}")
            items[name] = float(w)
        self._weights = items

    def __getitem__(self, name: str) -> float:
        return self._weights[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._weights)

    def __len__(self) -> int:
        return len(self._weights)

    def __repr__(self) -> str:
        return f"SchemaBlend({self._weights!r})"


Behaviour = Callable[..., Any] | SchemaBlend
Predicate = Callable[[Any], Any]


class BindingError(UsageError):
    """The behaviours or releasers given do not match the spec's states and alphabet."""

    def __init__(self, spec: str, missing_states: list[str], extra_states: list[str],
                 missing_releasers: list[str], extra_releasers: list[str],
                 invalid: list[str]) -> None:
        self.missing_states, self.extra_states = missing_states, extra_states
        self.missing_releasers, self.extra_releasers = missing_releasers, extra_releasers
        self.invalid = invalid
        super().__init__(_binding_report(spec, missing_states, extra_states, missing_releasers,
                                         extra_releasers, invalid))


def _with_hints(names: list[str], candidates: list[str]) -> str:
    """'a, b (did you mean 'c'?)': extra names with the closest missing one as a hint."""
    out = []
    for n in names:
        hint = did_you_mean(n, candidates)
        out.append(f"{n} ({hint})" if hint else n)
    return ", ".join(out)


def _binding_report(spec: str, missing_states: list[str], extra_states: list[str],
                    missing_releasers: list[str], extra_releasers: list[str],
                    invalid: list[str]) -> str:
    """The one message that lists every mismatch of a binding."""
    lines = [f"binding does not match the spec {spec}:"]
    if missing_states:
        lines.append(f"  states without a behaviour: {', '.join(missing_states)}")
    if extra_states:
        lines.append(f"  behaviours for states the spec does not have: "
                     f"{_with_hints(extra_states, missing_states)}")
    if missing_releasers:
        lines.append(f"  releasers without a predicate: {', '.join(missing_releasers)}")
    if extra_releasers:
        lines.append(f"  predicates for releasers the spec does not have: "
                     f"{_with_hints(extra_releasers, missing_releasers)}")
    lines.extend(f"  {text}" for text in invalid)
    return "\n".join(lines)


class Binding:
    """A controller with a behaviour for every state and a predicate for every releaser."""

    def __init__(self, controller: TableController | TeamController,
                 behaviours: dict[str, Behaviour], releasers: dict[str, Predicate],
                 policy: ReleaserPolicy | None = None) -> None:
        self.controller = controller
        # which releaser fires when several are true: explicit, spec order unless told otherwise
        self.policy = ReleaserPolicy() if policy is None else policy
        self.state_names: tuple[str, ...] = controller.state_names
        self.releaser_names: tuple[str, ...] = controller.releasers
        # both in spec order, so a team can index them by state / releaser number
        self.behaviours = {s: behaviours[s] for s in self.state_names}
        self.releasers = {r: releasers[r] for r in self.releaser_names}
        self.behaviour_table: tuple[Behaviour, ...] = tuple(self.behaviours.values())

    def behaviour(self, state: str | None = None) -> Behaviour:
        """The behaviour bound to `state` (the scalar controller's current state by default)."""
        if state is None:
            if isinstance(self.controller, TeamController):
                raise UsageError("a team has no single current state; pass state=")
            state = self.controller.state
        return self.behaviours[state]

    def releaser_values(self, perception: Any) -> dict[str, bool]:
        """Every releaser's predicate evaluated on one robot's perception."""
        return {r: bool(p(perception)) for r, p in self.releasers.items()}

    def releaser_matrix(self, perception: Any) -> np.ndarray:
        """(n_robots, n_releasers) bool matrix: each predicate returns a length-n array for the team."""
        n = self.controller.n_robots if isinstance(self.controller, TeamController) else 1
        out = np.zeros((n, len(self.releaser_names)), dtype=bool)
        for k, p in enumerate(self.releasers.values()):
            out[:, k] = np.broadcast_to(np.asarray(p(perception), dtype=bool), (n,))
        return out

    def step(self, perception: Any):
        """Evaluate the releasers on `perception` and step the controller by the binding's policy;
        the new state(s)."""
        names = self.releaser_names
        if isinstance(self.controller, TeamController):
            matrix = self.releaser_matrix(perception)
            if not self.policy.is_plain:
                ctl = self.controller
                matrix = self.policy.select(ctl.enabled_table.take(ctl.states, axis=0) & matrix, names)
            return self.controller.step(matrix)
        values = self.releaser_values(perception)
        if not self.policy.is_plain:
            enabled = set(self.controller.enabled())
            live = np.array([[values[r] and r in enabled for r in names]], dtype=bool)
            chosen = self.policy.select(live, names)[0]
            values = {r: bool(c) for r, c in zip(names, chosen)}
        return self.controller.step(values)


def _behaviour(state: str, b: Any, invalid: list[str]) -> Behaviour | None:
    """A callable as is, a mapping as a SchemaBlend; anything else noted as invalid."""
    if callable(b):
        return b
    if isinstance(b, Mapping):
        try:
            return SchemaBlend(b)
        except ValueError as e:
            invalid.append(f"behaviour of {state}: {e}")
            return None
    invalid.append(f"behaviour of {state} must be a callable or a mapping schema -> weight, "
                   f"got {type(b).__name__}")
    return None


def bind(lts_or_controller: LTS | ControllerTable | Controller | TeamController,
         behaviours: Mapping[str, Callable[..., Any] | Mapping[str, float]],
         releasers: Mapping[str, Predicate], policy: ReleaserPolicy | None = None) -> Binding:
    """Bind every state to a behaviour and every releaser to a predicate; BindingError lists all mismatches.

    `policy` says which releaser fires when several are true at once (default: spec order, the
    priority `check --controllers` reports; `ReleaserPolicy(order=...)` ranks, `"fair"` randomises).

    An LTS or table is wrapped in a new `Controller`; a Controller, TeamController or the Controller
    of a generated module is used as is.
    """
    if isinstance(lts_or_controller, (LTS, ControllerTable)):
        controller = Controller(lts_or_controller)
    else:  # a runtime, team or generated controller: anything with this interface
        controller = lts_or_controller
        if not all(hasattr(controller, a) for a in ("state_names", "releasers", "step")):
            raise TypeError(f"bind() needs an LTS or a controller, got {type(controller).__name__}")
    states, alphabet = list(controller.state_names), list(controller.releasers)
    missing_s = [s for s in states if s not in behaviours]
    extra_s = sorted(s for s in behaviours if s not in set(states))
    missing_r = [r for r in alphabet if r not in releasers]
    extra_r = sorted(r for r in releasers if r not in set(alphabet))
    invalid: list[str] = []
    bound = {s: _behaviour(s, b, invalid) for s, b in behaviours.items() if s in set(states)}
    for r, p in releasers.items():
        if r in set(alphabet) and not callable(p):
            invalid.append(f"predicate of {r} must be callable, got {type(p).__name__}")
    if missing_s or extra_s or missing_r or extra_r or invalid:
        raise BindingError(controller.name, missing_s, extra_s, missing_r, extra_r, invalid)
    if policy is not None:
        unknown = [r for r in policy.order if r not in set(alphabet)]
        if unknown:
            raise UsageError(f"releaser priority names {', '.join(unknown)}, not releasers of "
                             f"{controller.name} ({', '.join(alphabet)})")
    return Binding(controller, bound, dict(releasers), policy)


class ReleaserPolicy:
    """Which releaser fires when several are true at once in a state: the binding's priority, made explicit.

    "spec-order" (the default, what `Controller.step` does): the first releaser in the spec's alphabet
    order, or in `order` when given (releasers not named keep spec order after the named ones).
    "fair": one of the true, enabled releasers chosen uniformly at random, from a generator seeded by
    `seed`, so a run stays reproducible. `select` turns a team's (robots, releasers) truth matrix into
    one where at most the chosen releaser of each robot is true.
    """

    def __init__(self, kind: str = "spec-order", order: tuple[str, ...] = (), seed: int | None = None
                 ) -> None:
        if kind not in ("spec-order", "fair"):
            raise UsageError(f"releaser policy must be 'spec-order' or 'fair', got {kind!r}")
        self.kind, self.order = kind, tuple(order)
        self._rng = np.random.default_rng(seed) if kind == "fair" else None

    @property
    def is_plain(self) -> bool:
        """True when the controller's own first-in-spec-order choice is the policy (no work needed)."""
        return self.kind == "spec-order" and not self.order

    def ranking(self, releasers: tuple[str, ...]) -> tuple[str, ...]:
        """The releasers from highest to lowest priority (spec order for the fair policy's ties)."""
        named = [r for r in self.order if r in releasers]
        return tuple(named) + tuple(r for r in releasers if r not in named)

    def describe(self, releasers: tuple[str, ...]) -> str:
        """One line for reports: 'fair (seeded random among the true releasers)' or 'a > b > c'."""
        if self.kind == "fair":
            return "fair (seeded random choice among the true releasers)"
        return " > ".join(self.ranking(releasers))

    def select(self, live: np.ndarray, releasers: tuple[str, ...]) -> np.ndarray:
        """`live` (robots, releasers: true and enabled) reduced to the one releaser each robot fires."""
        if self.is_plain or not live.size:
            return live
        out = np.zeros_like(live)
        rows = np.flatnonzero(live.any(axis=1))
        if not len(rows):
            return out
        if self.kind == "fair":
            # a uniform key per true releaser; the largest key among a robot's true ones wins
            keys = np.where(live[rows], self._rng.random((len(rows), live.shape[1])), -1.0)
            out[rows, keys.argmax(axis=1)] = True
            return out
        rank = np.array([releasers.index(r) for r in self.ranking(releasers)], dtype=np.intp)
        first = live[rows][:, rank].argmax(axis=1)  # position in the ranking of the first true one
        out[rows, rank[first]] = True
        return out
