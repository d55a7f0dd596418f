"""The symbolic arena: the same game on BDDs (dd), over the project's partitioned transition relation.

Sets are BDDs over the components' current-state bits, always within the reachable states; a step
into ERROR is excluded by each step's `error_pre`. The fixpoints of fixpoint.py run unchanged, so the
explicit and symbolic engines decide the same games by the same equations.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ...limits import Limits, active
from ...model.lts import ERROR, LTS
from ...model.product import Product
from ..symbolic.reach import _Search
from .goal import Goal


class SymbolicArena:
    """The reachable game of the composition of `components`, its sets and predecessors as BDDs."""

    def __init__(self, components: Sequence[LTS], controllable: frozenset[str],
                 limits: Limits | None = None):
        """The game within `limits` (default: the record in force), its clock looked at per step."""
        self.components = tuple(components)
        self.limits = limits or active()
        search = _Search(self.components, self.limits.max_nodes, False, None, None,
                         limits=self.limits)
        search.run()
        self.mgr, self.enc, self.rel = search.mgr, search.enc, search.rel
        mgr = self.mgr
        self.actions = Product(self.components).actions
        self._index = {a: i for i, a in enumerate(self.actions)}
        self.all = search.reach
        self.none = mgr.false
        self.start = tuple(0 for _ in self.components)
        self.init = self.enc.global_state(self.start)
        self.ctrl_steps = [s for s in self.rel.steps if s.name in controllable and s.name != "tau"]
        self.env_steps = [s for s in self.rel.steps if s not in self.ctrl_steps]
        self.has_env_move = mgr.false
        for s in self.env_steps:
            self.has_env_move |= s.enabled
        self.n = mgr.count(self.all, self.enc.n_cur)

    # ---- sets ------------------------------------------------------------------------------------
    def minus(self, a: Any, b: Any) -> Any:
        """a without b."""
        return a & ~b

    def same(self, a: Any, b: Any) -> bool:
        """Whether two sets are equal (canonical BDDs: one node each); each fixpoint's step, so the
        clock is looked at."""
        self.limits.check_time("symbolic synthesis", None, "a fixpoint over the game")
        return a == b

    def holds_at_init(self, x: Any) -> bool:
        """Whether the start state is in x."""
        return (x & self.init) != self.mgr.false

    def contains(self, x: Any, state: tuple[int, ...]) -> bool:
        """Whether a state is in x."""
        return (x & self.enc.global_state(state)) != self.mgr.false

    def count(self, x: Any) -> int:
        """How many states x holds."""
        return int(self.mgr.count(x, self.enc.n_cur))

    def local_set(self, component: int, values: Sequence[int]) -> Any:
        """The reachable states where a component is in one of `values`."""
        return self.enc.local_set(component, values) & self.all

    # ---- predecessors ----------------------------------------------------------------------------
    def _stays(self, step, x: Any) -> Any:
        """Where `step`, if taken, surely stays in x (no outcome outside x, none into ERROR)."""
        return ~(self.rel.preimage(step, ~x) | step.error_pre)

    def upre(self, x: Any) -> Any:
        """States whose environment moves all stay in x."""
        out = self.all
        for s in self.env_steps:
            out &= self._stays(s, x)
        return out

    def cpre(self, x: Any) -> Any:
        """upre(x) where a controllable action stays in x or the environment can move."""
        ok = self.has_env_move
        for s in self.ctrl_steps:
            ok |= s.enabled & self._stays(s, x)
        return self.upre(x) & ok

    def epre(self, x: Any) -> Any:
        """States with some move into x."""
        out = self.mgr.false
        for s in self.rel.steps:
            out |= self.rel.preimage(s, x)
        return out & self.all

    # ---- strategies ------------------------------------------------------------------------------
    def _successors(self, step, state: tuple[int, ...]) -> list[tuple[int, ...]]:
        """The states one `step` leads to from `state` (ERROR excluded)."""
        mgr, enc = self.mgr, self.enc
        here = enc.global_state(state)
        cur = list(step.cur_to_next)
        moved = mgr.and_exists(here, step.relation, cur)
        succ = mgr.rename(moved, {n: c for c, n in step.cur_to_next.items()})
        models = mgr.bdd.pick_iter(succ, care_vars=set(enc.cur_vars))
        return sorted({tuple(cv.decode(m) for cv in enc.vars) for m in models})

    def allowed_moves(self, state: tuple[int, ...], into: Any) -> list[tuple[int, Any]]:
        """Every environment move of `state`, and its controllable actions whose outcomes all lie in
        `into` (as (action index, next state); ERROR is -1)."""
        here = self.enc.global_state(state)
        moves: list[tuple[int, Any]] = []
        for step in self.rel.steps:
            if (here & step.enabled) == self.mgr.false:
                continue
            succ = self._successors(step, state)
            errs = (here & step.error_pre) != self.mgr.false
            a = self._index[step.name]
            if step in self.ctrl_steps:
                if errs or not all(self.contains(into, t) for t in succ):
                    continue
            moves.extend((a, t) for t in succ)
            if errs:
                moves.append((a, ERROR))
        return moves

    def key(self, state: tuple[int, ...]) -> tuple[int, ...]:
        """A state's local states, component by component (it is its own key)."""
        return state

    def state_label(self, state: tuple[int, ...], named: int) -> str:
        """A state's composite name over its first `named` components (not the observers)."""
        parts = [self.components[i].state_names[state[i]] for i in range(named)]
        return parts[0] if len(parts) == 1 else "(" + ",".join(parts) + ")"


def synthesise_symbolic(environment: Sequence[LTS], goal: Goal, *, name: str | None = None,
                        max_states: int | None = None, limits: Limits | None = None):
    """`synthesise` on BDDs: the same verdict, regions and controller as the explicit engine.

    A counter-strategy is made concrete on the explicit game (a trace needs explicit states anyway).
    """
    from . import solve
    from .trackers import fluent_values

    limits = (limits or active()).with_states(max_states)
    components, fluents = solve.game_components(environment, goal)
    arena = SymbolicArena(components, goal.controllable, limits)
    first = len(components) - len(fluents)
    values = {}
    for k, (fname, fluent) in enumerate(fluents.items()):
        truth = fluent_values(fluent)
        values[fname] = arena.local_set(first + k, [v for v in (0, 1) if truth[v]])
    named = len(environment)  # states are named after the environment's, as the simulator binds them
    result = solve._solve(arena, goal, values, name or goal.name, named, "symbolic", explain=False)
    if not result.realisable:
        explicit = solve.synthesise(environment, goal, name=name, limits=limits)
        result.counter = explicit.counter
    return result
