"""Symbolic reachability of a parallel composition: breadth-first over BDD layers, with shortest traces.

The search keeps every BFS frontier layer (when traces are wanted) so a shortest trace to a deadlock or
to ERROR is found by walking back from the first layer that holds one, a predecessor per layer.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, replace
from typing import Any

from ...diagnostics import Span, StateExplosionError, UsageError, error
from ...limits import Limits, active, resident
from ...model.lts import LTS
from ...model.naming import component_state_names
from .backend import Manager
from .encoding import Encoding
from .relation import PartitionedRelation


@dataclass(frozen=True)
class SymbolicResult:
    """What the symbolic search found.

    `states` counts reachable states as LTSA does, ERROR excluded and all END states (terminated,
    without successors) as one (an exact int: counts pass 2**64); `layers` is
    the number of BFS layers (the start state is layer 0, so the depth is layers - 1). A deadlock is a
    reachable state with no successor that is not END by LTSA's rule (relation._end_states). Traces are
    shortest from the start; `error_trace` ends with the action into ERROR, taken by
    `error_component` (a property when `error_is_property`). `deadlock_state` names each component's
    local state in the deadlock, in composition order, as the explicit engine names them.
    `transitions` is counted only when asked for.
    `bdd_nodes` is the peak number of live BDD nodes.
    """

    states: int
    layers: int
    deadlock: bool
    deadlock_trace: tuple[str, ...] | None
    deadlock_state: tuple[str, ...] | None
    error: bool
    error_trace: tuple[str, ...] | None
    error_component: str | None
    error_is_property: bool
    transitions: int | None
    bdd_nodes: int
    backend: str
    # LTSA's progress findings when asked for (symbolic/progress.py), else empty
    progress_findings: tuple = ()
    # one finding per violated LTL assertion when asked for (symbolic/ltl.py), else empty
    ltl_findings: tuple = ()


def state_label(names: Sequence[str]) -> str:
    """A composite state's name from its components' (a lone component's name as it is)."""
    return names[0] if len(names) == 1 else "(" + ",".join(names) + ")"


def _explosion(message: str, hint: str) -> StateExplosionError:
    """The error a search over its limit raises."""
    return StateExplosionError([error("state_explosion", message, Span.unknown(), hint)])


class _Search:
    """One run of the symbolic BFS over a fixed composition."""

    def __init__(self, components: Sequence[LTS], max_nodes: int | None, want_trace: bool,
                 backend: str | None, max_memory: int | None, long_names: bool = False,
                 limits: Limits | None = None):
        self.components = tuple(components)
        # the composite's names for local states, as the explicit engine gives them (model.naming);
        # a lone component is the process itself and keeps its own names
        long = long_names or len(self.components) == 1
        self.local_names = [component_state_names(c, long) for c in self.components]
        self.limits = limits or active()
        self.max_nodes = max_nodes
        self.want_trace = want_trace
        self.mgr = Manager(backend, max_memory)
        self.enc = Encoding(self.mgr, self.components)
        self.rel: PartitionedRelation | None = None
        with self.memory_capped():
            self.rel = PartitionedRelation(self.enc)
        self.layers: list[Any] = []
        self.reach = self.mgr.false
        self.depth = 0
        self.layer_done = True  # the state bound was looked at since the last layer was added

    # ---- limits ------------------------------------------------------------------------------
    def states_so_far(self) -> int:
        """Exact count of the states reached so far, END states counted once as LTSA does."""
        reached = self.mgr.count(self.reach, self.enc.n_cur)
        ends = self.mgr.count(self.reach & ~self.rel.enabled & self.rel.end, self.enc.n_cur)
        return reached - max(0, ends - 1)

    def guard(self) -> None:
        """Raise StateExplosionError when the manager holds more nodes than allowed, past the time
        limit or the memory budget (between BDD operations: CUDD's own steps are not interrupted),
        or, with a state bound asked for, past it at the end of a layer."""
        self.limits.check("symbolic search", None, f"after {self.depth + 1} BFS layers")
        if self.limits.states_given and self.rel is not None and not self.layer_done:
            self.layer_done = True
            self.limits.check_states("symbolic search", None, self.states_so_far(),
                                     f"after {self.depth + 1} BFS layers")
        if self.max_nodes is None:
            return
        nodes = self.mgr.live_nodes()
        if nodes > self.max_nodes:
            raise _explosion(
                f"symbolic search stopped: the BDD manager holds {nodes:,} nodes, over the limit of "
                f"{self.max_nodes:,}, after {self.depth + 1} BFS layers and "
                f"{self.states_so_far():,} reachable states",
                "raise the node limit (--max-nodes), or check a smaller model",
            )

    def out_of_memory(self, cause: Exception) -> StateExplosionError:
        """The error for CUDD refusing to allocate past its memory cap (builds no new BDD)."""
        cap = self.mgr.max_memory
        cap_text = f"its memory cap of {cap / 2**20:,.0f} MiB" if cap else "the available memory"
        if self.rel is None:
            where = "while building the transition relation"
        else:
            reached = self.mgr.count(self.reach, self.enc.n_cur)
            where = f"after {self.depth + 1} BFS layers and {reached:,} reachable states"
        return _explosion(
            f"symbolic search stopped: CUDD ran out of room within {cap_text} {where} ({cause})",
            "check a smaller model, order interacting components side by side, or raise the cap",
        )

    @contextmanager
    def memory_capped(self) -> Iterator[None]:
        """Turn CUDD's refusal to allocate past the memory cap into StateExplosionError."""
        try:
            yield
        except (RuntimeError, ValueError, MemoryError) as exc:
            # dd.cudd reports an allocation CUDD refused as a NULL result (or a failed swap).
            text = str(exc)
            refused = isinstance(exc, MemoryError) or any(
                mark in text for mark in ("NULL", "out of memory", "swap failed"))
            if refused and self.mgr.name == "cudd":
                raise self.out_of_memory(exc) from exc
            raise

    # ---- search ------------------------------------------------------------------------------
    def run(self) -> tuple[Any, Any]:
        """BFS to the fixpoint; returns the first layers' (index, set) holding a deadlock and an error."""
        mgr, rel = self.mgr, self.rel
        not_enabled_nor_end = ~rel.enabled & ~rel.end
        frontier = self.enc.global_state([0] * len(self.components))
        self.reach = frontier
        dead_hit = err_hit = None
        while True:
            if self.want_trace:
                self.layers.append(frontier)
            if dead_hit is None:
                dead = frontier & not_enabled_nor_end
                if dead != mgr.false:
                    dead_hit = (self.depth, dead)
            if err_hit is None:
                err = frontier & rel.error_pre
                if err != mgr.false:
                    err_hit = (self.depth, err)
            new = mgr.false
            for cluster in rel.clusters:
                new |= rel.image(cluster, frontier)
                self.guard()
            new &= ~self.reach
            if new == mgr.false:
                return dead_hit, err_hit
            self.reach |= new
            frontier = new
            self.depth += 1
            self.layer_done = False
            self.guard()

    # ---- traces ------------------------------------------------------------------------------
    def trace_to(self, depth: int, state: tuple[int, ...]) -> tuple[str, ...]:
        """A shortest trace from the start to `state`, which lies in BFS layer `depth`."""
        labels: list[str] = []
        for k in range(depth, 0, -1):
            target = self.enc.global_state(state)
            for step in self.rel.steps:
                pre = self.rel.preimage(step, target) & self.layers[k - 1]
                if pre != self.mgr.false:
                    labels.append(step.name)
                    state = self.enc.pick_state(pre)
                    break
            else:  # every state of layer k has a predecessor in layer k-1
                raise AssertionError(f"no predecessor in BFS layer {k - 1}")
        return tuple(reversed(labels))

    def cycle_through(self, state: tuple[int, ...], within: Any) -> tuple[str, ...]:
        """A shortest cycle from `state` back to itself inside `within` (a terminal set holding it,
        so closed under steps); empty when `state` has no step."""
        from .cycles import shortest_cycle

        point = self.enc.global_state(state)
        if point & self.rel.enabled == self.mgr.false:
            return ()

        def post(states: Any) -> Any:
            out = self.mgr.false
            for cluster in self.rel.clusters:
                out |= self.rel.image(cluster, states)
                self.guard()
            return out

        return tuple(shortest_cycle(point, self.mgr.false, post, self.rel.steps, self.rel.preimage,
                                    lambda u: self.enc.global_state(self.enc.pick_state(u)), within))

    def state_names(self, state: tuple[int, ...]) -> tuple[str, ...]:
        """Each component's local state name, as the explicit engine names it."""
        return tuple(names[s] for names, s in zip(self.local_names, state))

    def state_label(self, state: tuple[int, ...]) -> str:
        """The composite state's name as the explicit engine gives it: `(P,1,STOP)`."""
        return state_label(self.state_names(state))

    def error_step(self, state: tuple[int, ...]) -> tuple[str, int]:
        """The action taking `state` into ERROR and the component that goes there (properties first)."""
        point = self.enc.global_state(state)
        for step in self.rel.steps:
            if point & step.error_pre != self.mgr.false:
                culprits = [i for i, local in zip(step.participants, step.local_error)
                            if point & local != self.mgr.false]
                culprits.sort(key=lambda i: not self.components[i].is_property)
                return step.name, culprits[0]
        raise AssertionError("state has no step into ERROR")

    def transitions(self) -> int:
        """Reachable transitions as LTSA counts them: one per joint alternative of each action,
        ERROR alternatives included, each component's tau move on its own."""
        total = 0
        for step in self.rel.steps:
            total += self.mgr.count(self.reach & step.alternatives,
                                    self.enc.n_cur + len(step.alternative_vars))
        return total


def _bounds(limits: Limits, max_nodes: int | None, max_memory: int | None) -> tuple[int | None, int | None]:
    """(node bound, CUDD's memory cap): the arguments, else the limits' (CUDD gets what the memory
    budget leaves when one was given; else its own default)."""
    if max_nodes is None:
        max_nodes = limits.max_nodes
    if max_memory is None and limits.max_memory is not None:
        max_memory = max(limits.max_memory - resident(), 32 * 2 ** 20)
    return max_nodes, max_memory


def symbolic_check(
    components: Sequence[LTS],
    *,
    max_nodes: int | None = None,
    want_trace: bool = True,
    count_transitions: bool = False,
    backend: str | None = None,
    max_memory: int | None = None,
    progress: Sequence | None = None,
    visible=None,
    ltl: Sequence[tuple[Any, ...]] = (),
    fluents: Mapping[str, Any] | None = None,
    long_names: bool = False,
    limits: Limits | None = None,
) -> SymbolicResult:
    """Reachable states, deadlock and ERROR of `||components`, found with BDDs.

    `max_nodes` bounds the BDD manager's live nodes (StateExplosionError past it); CUDD's memory is
    always capped (`max_memory` bytes, default half the memory available) so an exploding run raises
    StateExplosionError instead of being killed. `backend` is "cudd" or "autoref" (default: cudd when
    importable). With `progress` (ProgressSpecs, empty for LTSA's default check) the progress check
    runs too; `visible(label)` says which labels hiding keeps (default: all). Each (name, formula)
    or (name, formula, span: where its errors are placed) of `ltl` is checked with `fluents` as
    the explicit engine checks it (symbolic/ltl.py), on the unhidden composition. State names are
    the explicit engine's (the components' long, path-like names with `long_names`). `limits`
    (default: the record in force) gives the node bound, the memory cap and the deadline where the
    arguments do not, and its state bound, when one was asked for, stops the search too.
    """
    components = tuple(components)
    if not components:
        raise UsageError("symbolic_check needs at least one component")
    for i, c in enumerate(components):
        if not isinstance(c, LTS):
            raise UsageError(f"symbolic_check: component {i} is a {type(c).__name__}, not an LTS")
    if max_nodes is not None and max_nodes <= 0:
        raise UsageError(f"symbolic_check: max_nodes must be positive, got {max_nodes}")
    limits = limits or active()
    max_nodes, max_memory = _bounds(limits, max_nodes, max_memory)
    search = _Search(components, max_nodes, want_trace, backend, max_memory, long_names, limits)
    with search.memory_capped():
        dead_hit, err_hit = search.run()

        deadlock_trace = deadlock_state = None
        if dead_hit is not None:
            depth, dead = dead_hit
            state = search.enc.pick_state(dead)
            deadlock_state = search.state_names(state)
            if want_trace:
                deadlock_trace = search.trace_to(depth, state)

        error_trace = error_component = None
        error_is_property = False
        if err_hit is not None:
            depth, err = err_hit
            state = search.enc.pick_state(err)
            label, culprit = search.error_step(state)
            error_component = components[culprit].name
            error_is_property = components[culprit].is_property
            if want_trace:
                error_trace = search.trace_to(depth, state) + (label,)
        found_progress: tuple = ()
        if progress is not None:
            from .progress import symbolic_progress

            alphabet = list(dict.fromkeys(a for c in components for a in c.alphabet))
            found_progress = tuple(symbolic_progress(search, progress, alphabet,
                                                     visible or (lambda _label: True)))
        found_ltl: list = []
        if ltl:
            from .ltl import symbolic_ltl

            for k, (name, formula, *where) in enumerate(ltl):
                try:
                    found = symbolic_ltl(search, formula, fluents or {}, name, tag=f"l{k}_",
                                         state_label=search.state_label)
                except StateExplosionError as e:  # an automaton too large: placed at its assertion
                    if where and where[0] is not None:
                        e.diagnostics = tuple(d if d.span.line > 0 else replace(d, span=where[0])
                                              for d in e.diagnostics)
                    raise
                if found is not None:
                    found_ltl.append(found)
        result = SymbolicResult(
            states=search.states_so_far(),
            layers=search.depth + 1,
            deadlock=dead_hit is not None,
            deadlock_trace=deadlock_trace,
            deadlock_state=deadlock_state,
            error=err_hit is not None,
            error_trace=error_trace,
            error_component=error_component,
            error_is_property=error_is_property,
            transitions=search.transitions() if count_transitions else None,
            bdd_nodes=search.mgr.peak_nodes(),
            backend=search.mgr.name,
            progress_findings=found_progress,
            ltl_findings=tuple(found_ltl),
        )
    return result
