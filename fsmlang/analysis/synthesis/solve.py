"""Synthesis of a controller for an environment and a goal: build the game, solve it, read off the result.

The game is the composition of the environment, the goal's safety properties and one observer per
fluent the goal reads (see trackers.py). Its states are the arena's; the controller may disable the
actions in `controllable` and nothing else. What is solved depends on what the goal asks:

* safety only: the maximally permissive supervisor, νZ. upre(Z);
* `nonblocking` with `marking`: the maximally permissive nonblocking supervisor, which also never
  gets stuck (every state has a move);
* liveness goals (with or without assumptions): GR(1), with a goal counter in the controller's state.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...diagnostics import FsmlangError, Span, error
from ...limits import Limits, active
from ...model.lts import LTS, unique_state_names
from ..ltl import Atom, Fluent
from . import fixpoint
from .goal import Goal, evaluate
from .trackers import action_fluent, fluent_observer, fluent_values, marking_fluent


@dataclass
class CounterStrategy:
    """How the environment wins: a trace from the start into its winning play, and the goal it defeats.

    For a safety goal the trace ends in ERROR (uncontrollable moves only: the controller cannot stop
    them); otherwise `cycle` is a loop the environment can keep the play in, on which `defeated`
    never holds (or the play gets stuck where `cycle` is empty).
    """

    defeated: str
    trace: tuple[str, ...]
    cycle: tuple[str, ...] = ()
    span: Span | None = None
    lts: LTS | None = None

    def explain(self) -> str:
        """The counter-strategy in words, for reports."""
        steps = "\n".join(f"    {a}" for a in self.trace) or "    (the start state)"
        if self.cycle:
            loop = "\n".join(f"    {a}" for a in self.cycle)
            return (f"whatever the controller does, the environment can play\n{steps}\nand then repeat"
                    f"\n{loop}\nforever, so {self.defeated} never holds again")
        if self.defeated.startswith("safety"):
            return (f"whatever the controller does, the environment can play\n{steps}\n"
                    f"and the {self.defeated} is violated")
        return (f"whatever the controller does, the environment can play\n{steps}\n"
                f"and then the controller has no move that keeps {self.defeated}")


@dataclass
class SynthesisResult:
    """A realisable goal's controller (an ordinary LTS), or an unrealisable one's counter-strategy."""

    name: str
    realisable: bool
    kind: str                       # "safety", "nonblocking" or "gr1"
    game_states: int
    winning_states: int
    controller: LTS | None = None
    counter: CounterStrategy | None = None
    engine: str = "explicit"
    details: dict[str, Any] = field(default_factory=dict)


def goal_kind(goal: Goal) -> str:
    """Which game the goal asks for."""
    if goal.liveness:
        return "gr1"
    return "nonblocking" if goal.nonblocking else "safety"


def game_components(environment: Sequence[LTS], goal: Goal) -> tuple[list[LTS], dict[str, Fluent]]:
    """The environment, the goal's properties and its observers, and the fluents the observers record.

    The controller sees actions, not the environment's state: a nondeterministic (or tau-moving)
    component is determinised first, so that every controller state knows the game state it is in
    (else `a` to a safe state and `a` to an unsafe one would look alike to it).
    """
    environment = [observed(m) for m in environment]
    env_alphabet: dict[str, None] = {}
    for lts in (*environment, *goal.safety):
        env_alphabet.update(dict.fromkeys(lts.alphabet))
    fluents: dict[str, Fluent] = {}
    for prop in (*goal.assumptions, *goal.liveness):
        for name in _atoms(prop.formula):
            fluents[name] = goal.fluents.get(name) or action_fluent(name, env_alphabet)
    if goal.nonblocking and goal.marking:
        fluents["marked"] = marking_fluent(goal.marking, env_alphabet)
    observers = [fluent_observer(f, env_alphabet) for f in fluents.values()]
    return [*environment, *goal.safety, *observers], fluents


def observed(m: LTS) -> LTS:
    """The environment component itself, which the controller must be able to follow.

    The controller sees only the actions that happen. An environment with a hidden (tau) move or
    two moves on one action from one state would leave it unsure of the environment's state, and
    then which actions are possible depends on what it cannot see: a game of imperfect information
    that this solver does not decide, so such an environment is refused at its place (MTSA, too,
    synthesises for deterministic models).
    """
    seen: dict[tuple[int, int], int] = {}
    for src, a, d in m.transitions:
        if a == 0 or (src, a) in seen:
            why = (f"a hidden move from {m.state_name(src)}" if a == 0 else
                   f"two moves on {m.actions[a]} from {m.state_name(src)} (to "
                   f"{m.state_name(seen[(src, a)])} and to {m.state_name(d)})")
            span = (m.transition_spans or {}).get((src, a, d)) or m.span or Span.unknown()
            raise FsmlangError([error(
                "env_nondeterminism",
                f"synthesis needs an environment the controller can follow: {m.name} has {why}",
                span, hint="make the environment deterministic (name the outcomes apart) and "
                           "keep its actions visible")])
        seen[(src, a)] = d
    return m


def _atoms(formula) -> list[str]:
    """The fluent (or action) names a proposition reads, in order."""
    from ...model.formulas import subformulas

    return list(dict.fromkeys(f.name for f in subformulas(formula) if isinstance(f, Atom)))


def synthesise(environment: Sequence[LTS], goal: Goal, *, name: str | None = None,
               engine: str = "explicit", max_states: int | None = None,
               limits: Limits | None = None) -> SynthesisResult:
    """The controller `name` for `environment` under `goal`, or why none exists, within the limits
    (`limits`, default the record in force, with `max_states` if given).

    >>> from fsmlang.model.lts import lts_from_labelled
    >>> env = lts_from_labelled("ENV", ["A", "B"], [(0, "go", 1), (1, "fail", -1), (1, "back", 0)])
    >>> r = synthesise([env], Goal("G", controllable=frozenset({"go"})))
    >>> r.realisable, r.controller.n_states, [a for _, a, _ in r.controller.iter_labelled()]
    (True, 1, [])
    """
    limits = (limits or active()).with_states(max_states)
    if engine == "symbolic":
        from .symbolic import synthesise_symbolic

        return synthesise_symbolic(environment, goal, name=name, limits=limits)
    components, fluents = game_components(environment, goal)
    from .explicit import ExplicitArena

    arena = ExplicitArena(components, goal.controllable, name or goal.name, limits)
    n_observers = len(fluents)
    values = _fluent_vectors(arena, len(components) - n_observers, fluents)
    return _solve(arena, goal, values, name or goal.name, len(environment),
                  "explicit")


def _fluent_vectors(arena, first_observer: int, fluents: dict[str, Fluent]) -> dict[str, np.ndarray]:
    """For each fluent, the set of game states where it holds (ERROR's slot False)."""
    out = {}
    for k, (fname, fluent) in enumerate(fluents.items()):
        local = arena.local(first_observer + k)
        truth = np.array(fluent_values(fluent), dtype=bool)
        vec = np.zeros(arena.n + 1, dtype=bool)
        vec[: arena.n] = truth[local[: arena.n]]
        out[fname] = vec
    return out


def _proposition_set(arena, formula, values):
    """The game states where a proposition holds."""
    return evaluate(formula, values, arena.all, arena.none) & arena.all


def _solve(arena, goal: Goal, values, name: str, named_components: int, engine: str,
           explain: bool = True) -> SynthesisResult:
    """Solve the game the goal asks for and build the controller or the counter-strategy."""
    kind = goal_kind(goal)
    safe = fixpoint.safe_region(arena)
    details: dict[str, Any] = {}
    if kind == "safety":
        region = safe
    elif kind == "nonblocking":
        marked = values["marked"] if "marked" in values else arena.all
        region = fixpoint.nonblocking_region(arena, marked & safe)
    else:
        assumptions = [_proposition_set(arena, p.formula, values) for p in goal.assumptions]
        goals = [_proposition_set(arena, p.formula, values) for p in goal.liveness]
        if goal.nonblocking and "marked" in values:
            goals.append(values["marked"])
        region, rings = fixpoint.gr1_region(arena, assumptions, goals, within=safe)
        details["rings"] = [len(r.rings) for r in rings]
    result = SynthesisResult(name, arena.holds_at_init(region), kind, arena.n,
                             arena.count(region), engine=engine, details=details)
    if result.realisable:
        if kind == "gr1":
            result.controller = _gr1_controller(arena, region, rings, goals, name, named_components)
        else:
            result.controller = _supervisor(arena, region, name, named_components)
    elif explain:
        result.counter = _counter_strategy(arena, goal, safe, region, values, kind)
    return result


def _supervisor(arena, region: np.ndarray, name: str, named: int) -> LTS:
    """The controlled game from the start, every move kept that stays in `region`."""
    return _controller_lts(arena, name, named, [(arena.start, 0)], lambda s, _m: [
        (a, d, 0) for a, d in arena.allowed_moves(s, region)])


def _gr1_controller(arena, region, rings, goals, name: str, named: int) -> LTS:
    """The memoryful GR(1) strategy: a controller state is (game state, goal j the play heads for).

    At a state of goal j every move that stays in the winning region is allowed and the play heads
    for goal j + 1 next. Elsewhere, in ring r of goal j, the controller allows only actions into ring
    r - 1 where it can force that, and otherwise, in the part of ring r where assumption i fails,
    actions that stay in that part (a play stuck there violates assumption i).
    """
    n_goals = len(goals)
    forced: dict[tuple[int, int], Any] = {}

    def can_force(j: int, r: int):
        if (j, r) not in forced:
            forced[(j, r)] = arena.cpre(rings[j].rings[r - 1]) if r > 0 else arena.none
        return forced[(j, r)]

    def target(s, j: int):
        r = next(r for r, ring in enumerate(rings[j].rings) if arena.contains(ring, s))
        if arena.contains(can_force(j, r), s):
            return rings[j].rings[r - 1]
        return next(x for x in rings[j].stays[r] if arena.contains(x, s))

    def moves(s, j: int):
        if arena.contains(goals[j], s):
            nxt = (j + 1) % n_goals
            return [(a, d, nxt) for a, d in arena.allowed_moves(s, region)]
        return [(a, d, j) for a, d in arena.allowed_moves(s, target(s, j))]

    return _controller_lts(arena, name, named, [(arena.start, 0)], moves, memory_names=n_goals > 1)


def _controller_lts(arena, name: str, named: int, starts, moves_of, memory_names: bool = False) -> LTS:
    """The LTS of controller states (game state, memory) reachable from `starts`, numbered breadth first.

    `moves_of(state, memory)` lists (action index, next state, next memory); the arena never offers a
    move into ERROR from its winning region (upre keeps every environment move inside it).
    """
    number: dict[tuple[int, int], int] = {}
    order: list[tuple[int, int]] = []
    rows: set[tuple[int, int, int]] = set()
    queue: deque[tuple[int, int]] = deque()
    for st in starts:
        number[st] = len(order)
        order.append(st)
        queue.append(st)
    edges = []
    while queue:
        s, m = queue.popleft()
        # canonical order (action, successor's local states): both engines number alike
        for a, d, m2 in sorted(moves_of(s, m), key=lambda mv: (mv[0], arena.key(mv[1]), mv[2])):
            key = (d, m2)
            if key not in number:
                number[key] = len(order)
                order.append(key)
                queue.append(key)
            edges.append((number[(s, m)], a, number[key]))
    rows = set(edges)
    names = []
    for s, m in order:
        label = arena.state_label(s, named)
        names.append(f"{label}@{m}" if memory_names else label)
    # strong bisimulation is a congruence for ||: the minimal controller closes the same loop, and
    # states that differ only in what the observers or properties record merge back into one
    from ...model import minimise

    lts = minimise.strong(LTS(name, tuple(names), arena.actions, tuple(sorted(rows))))
    return LTS(name, tuple(unique_state_names(lts.state_names)), lts.actions, lts.transitions)


def _counter_strategy(arena, goal: Goal, safe, region, values, kind: str) -> CounterStrategy:
    """How the environment defeats the goal from the start (see CounterStrategy)."""
    actions = arena.actions
    if not arena.holds_at_init(safe):
        path = _shortest_path(arena, np.zeros(arena.n + 1, dtype=bool), env_only=True)
        prop = next((p for p in goal.safety), None)
        what = f"safety property {prop.name}" if prop is not None and len(goal.safety) == 1 else \
            "safety requirement"
        return CounterStrategy(what, tuple(actions[a] for a in path), span=goal.span)
    losing = arena.minus(arena.all, region)
    if kind == "nonblocking":
        trace, cycle = _losing_lasso(arena, losing, values.get("marked", arena.none))
        return CounterStrategy("a marked state reachable", tuple(actions[a] for a in trace),
                               tuple(actions[a] for a in cycle), goal.span)
    defeated, span, goal_sets = _defeated_goals(arena, goal, values, safe)
    for k, (prop, g) in enumerate(goal_sets):
        trace, cycle = _losing_lasso(arena, losing, g)
        if cycle or k == len(goal_sets) - 1:
            name = defeated if len(goal_sets) == 1 else f"{defeated} (here {prop.name})"
            return CounterStrategy(name, tuple(actions[a] for a in trace),
                                   tuple(actions[a] for a in cycle), prop.span or span)
    raise AssertionError("an unrealisable GR(1) goal has liveness goals")


def _defeated_goals(arena, goal: Goal, values, safe):
    """The liveness goal the controller cannot reach infinitely often even alone, if there is one;
    else all of them (they fail together). Returns (name, place, [(goal, its states)])."""
    assumptions = [_proposition_set(arena, p.formula, values) for p in goal.assumptions]
    sets = [(p, _proposition_set(arena, p.formula, values)) for p in goal.liveness]
    for p, g in sets:
        region, _ = fixpoint.gr1_region(arena, assumptions, [g], within=safe)
        if not arena.holds_at_init(region):
            return p.name, p.span, [(p, g)]
    return " and ".join(p.name for p in goal.liveness) + " together", goal.span, sets


def _arena_moves(arena, keep):
    """moves(s) -> (action, target) of the arena's edges out of s that `keep(edge index, target)`."""
    def moves(s: int):
        lo, hi = np.searchsorted(arena.src, [s, s + 1])
        for k in range(int(lo), int(hi)):
            d = int(arena.dst[k])
            if keep(k, d):
                yield int(arena.act[k]), d
    return moves


def _shortest_path(arena, target: np.ndarray, env_only: bool) -> list[int]:
    """Actions of a shortest path from the start to ERROR (or into `target`) over environment moves."""
    from ...model import graph

    moves = _arena_moves(arena, lambda k, d: not (env_only and arena.is_ctrl[k]))
    found = graph.shortest_path(0, moves, lambda u, v: v != 0 and (v == arena.n or bool(target[v])))
    return [] if found is None else found[0]


def _losing_lasso(arena, losing: np.ndarray, avoid: np.ndarray) -> tuple[list[int], list[int]]:
    """A path from the start within the losing region to a loop of states outside `avoid` (or to a
    state with no move left in the losing region): the environment's play made concrete."""
    from ...model import graph

    inside = losing & ~avoid
    keep = inside[arena.src] & inside[arena.dst]
    index: dict[int, int] = {}  # the kept states, numbered for the graph's successor lists
    moves: list[list[tuple[int, int]]] = []  # per numbered state: (action, state), first per target
    for s, a, d in zip(arena.src[keep].tolist(), arena.act[keep].tolist(), arena.dst[keep].tolist()):
        for v in (s, d):
            if v not in index:
                index[v] = len(moves)
                moves.append([])
        out = moves[index[s]]
        if all(w != index[d] for _, w in out):
            out.append((a, index[d]))
    state = list(index)
    loops = [state[v] for v in graph.cyclic_states([[w for _, w in out] for out in moves])]
    target = np.zeros(arena.n + 1, dtype=bool)
    target[loops] = True
    if not target.any():
        return _path_within(arena, losing, losing & ~arena.cpre(losing | ~arena.all))[0], []
    path, entry = _path_within(arena, losing, target)
    cycle = graph.first_cycle(index[entry], moves)
    # walk from the entry to where the cycle found begins (it may start further on)
    head = graph.shortest_path(index[entry], lambda v: moves[v], lambda u, v: v == cycle[0][0])
    if head is not None and cycle[0][0] != index[entry]:
        path = path + head[0]
    return path, [lab for _, lab, _ in cycle]


def _path_within(arena, within: np.ndarray, target: np.ndarray) -> tuple[list[int], int]:
    """Actions of a shortest path from the start to `target` through states of `within`, and the
    state it ends in (the start itself, with no path, when none is found)."""
    from ...model import graph

    if target[0]:
        return [], 0
    moves = _arena_moves(arena, lambda k, d: d != arena.n and bool(within[d]))
    found = graph.shortest_path(0, moves, lambda u, v: bool(target[v]))
    return ([], 0) if found is None else found
