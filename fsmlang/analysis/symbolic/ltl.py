"""LTSA's fluent LTL check on BDDs: the system, its fluents and the negated formula's Büchi automaton
composed symbolically, with the explicit engine's semantics (fsmlang.analysis.ltl says which).

The product state is (the components' local states, one bit per fluent the formula uses, the
automaton's state, `sink` = the completion the explicit engine adds); every system step (tau and
ERROR-free joint moves; a move into ERROR ends the execution, and a safety formula reads it) and every
free action (one the formula names but no component has) is a product step that also updates the
fluents and moves the automaton on the valuation after the step.

A violation is what the explicit engine finds. For a safety formula: the nearest reachable product
state whose automaton state is doomed, or the nearest step into ERROR that the automaton reads into
a doomed state (the execution ends there; fsmlang.analysis.ltl). Otherwise, under LTSA's fair
choice, a reachable *terminal* set of product states holding an accepting state; such sets exist
exactly when some reachable state has `AG EF accepting` (a greatest fixpoint over the least fixpoint
EF, the nesting of Emerson–Lei's scheme, for this fairness): from such a state every run ends in a
terminal set, and each of those holds an accepting state. (Plain Büchi fair cycles, Emerson–Lei's
`nu Z. EX E[Z U (Z & F)]`, would also accept cycles the system can always leave, which LTSA's fair
choice excludes.) The counterexample is a shortest trace to a terminal set nearest the start (at
most MAX_TERMINAL_SETS looked at) and a shortest cycle back to the state it enters there.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ...model.formulas import Fluent, Not
from ..findings import Finding
from .encoding import ComponentVars, bits_for

__all__ = ["symbolic_ltl"]

# Terminal sets looked at for the one nearest the start (each costs a few fixpoints; models with
# more are rare, and then the counterexample is one of the nearest found, still a valid one).
MAX_TERMINAL_SETS = 32


@dataclass(frozen=True)
class _Step:
    """One product step: its label, its relation and the variables an image quantifies and renames."""

    name: str
    relation: Any
    cur_vars: tuple[str, ...]
    next_vars: tuple[str, ...]
    next_to_cur: dict[str, str]
    cur_to_next: dict[str, str]


class _LTLProduct:
    """The symbolic product of a finished reachability `search` with the automaton `ba` and fluents."""

    def __init__(self, search, ba, fluents: Mapping[str, Fluent], tag: str):
        self.search, self.ba = search, ba
        mgr, enc = search.mgr, search.enc
        self.mgr, self.enc = mgr, enc
        used = sorted(ba.atoms)
        self.fluent_names = [x for x in used if x in fluents]
        self.fluents = fluents
        self.action_atoms = frozenset(x for x in used if x not in fluents)
        # As the explicit engine: a named action no component has is free (the system stays put).
        alphabet = {"tau"}.union(*(c.alphabet for c in search.components))
        named = set(self.action_atoms).union(*(fluents[f].initiating | fluents[f].terminating
                                               for f in self.fluent_names))
        free = sorted(named - alphabet)
        self.f_cur = tuple(f"{tag}f{k}" for k in range(len(self.fluent_names)))
        self.f_nxt = tuple(f"{tag}f{k}'" for k in range(len(self.fluent_names)))
        self.sink = ba.n_states
        width = bits_for(ba.n_states + 1)
        self.q = ComponentVars(-1, tuple(f"{tag}q{j}" for j in range(width)),
                               tuple(f"{tag}q{j}'" for j in range(width)), "")
        names: list[str] = []
        for c, n in (*zip(self.f_cur, self.f_nxt), *zip(self.q.cur, self.q.nxt)):
            names += [c, n]
        # above the system's bits: every step reads and moves them, and a set of product states is
        # then one system set per automaton state and valuation (half the time of the bottom)
        mgr.declare_first(names)
        self.own_cur = (*self.f_cur, *self.q.cur)
        self.own_nxt = (*self.f_nxt, *self.q.nxt)
        self.cur_vars = (*enc.cur_vars, *self.own_cur)
        self._ba_cache: dict[str | None, Any] = {}
        self.steps: list[_Step] = []
        by_first: dict[int, list[tuple[Any, tuple[int, ...]]]] = {}
        for step in search.rel.steps:
            if step.relation != mgr.false:
                ext = step.relation & self._fluent_update(step.name) & self._automaton_move(step.name)
                self.steps.append(self._step(step.name, ext, step.participants))
                by_first.setdefault(step.participants[0], []).append((ext, step.participants))
        for label in free:
            ext = self._fluent_update(label) & self._automaton_move(label)
            self.steps.append(self._step(label, ext, ()))
            by_first.setdefault(-1, []).append((ext, ()))
        self.clusters = self._clusters(list(by_first.values()))
        self.enabled = mgr.false
        for s in self.clusters:
            self.enabled |= mgr.exist(s.next_vars, s.relation)
        f0 = {c: fluents[f].initially for c, f in zip(self.f_cur, self.fluent_names)}
        self.start = (enc.global_state([0] * len(search.components)) & mgr.cube(f0)
                      & self._q(0))

    # ---- construction ------------------------------------------------------------------------
    def _q(self, value: int, next_state: bool = False) -> Any:
        """The automaton being in state `value` (current or next bits)."""
        return self.mgr.cube(self.q.assignment(value, next_state))

    def _states(self, values) -> Any:
        """The product states whose automaton state is one of `values`."""
        u = self.mgr.false
        for v in sorted(values):
            u |= self._q(v)
        return u

    def _step(self, label: str, relation: Any, participants: Sequence[int]) -> _Step:
        """The product step of `label`: the system's moves, the fluents' update, the automaton's move."""
        cv = [self.enc.vars[i] for i in participants]
        cur = (*(c for v in cv for c in v.cur), *self.own_cur)
        nxt = (*(n for v in cv for n in v.nxt), *self.own_nxt)
        return _Step(label, relation, cur, nxt, dict(zip(nxt, cur)), dict(zip(cur, nxt)))

    def _clusters(self, groups: list[list[tuple[Any, tuple[int, ...]]]]) -> list[_Step]:
        """The steps as few relations as images are cheapest with (as relation._clusters): grouped by
        first participant, neighbouring groups merged while a relation stays within CLUSTER_NODES;
        a step is framed on the cluster's participants it does not move."""
        from .relation import CLUSTER_NODES

        out: list[tuple[Any, frozenset[int]]] = []
        for group in groups:
            union = frozenset(i for _, parts in group for i in parts)
            rel = self.mgr.false
            for ext, parts in group:
                rel |= ext & self._frame(union - set(parts))
            if out:
                prev, prev_union = out[-1]
                wider = (prev & self._frame(union - prev_union)) | (rel & self._frame(prev_union - union))
                if wider.dag_size <= CLUSTER_NODES:
                    out[-1] = (wider, prev_union | union)
                    continue
            out.append((rel, union))
        return [self._step("", rel, sorted(union)) for rel, union in out]

    def _frame(self, components) -> Any:
        """The listed components keep their local states."""
        mgr = self.mgr
        frame = mgr.true
        for i in components:
            cv = self.enc.vars[i]
            for c, n in zip(cv.cur, cv.nxt):
                frame &= mgr.var(c).equiv(mgr.var(n))
        return frame

    def _fluent_update(self, label: str) -> Any:
        """The fluents after `label`: set by an initiating action, cleared by a terminating one."""
        mgr = self.mgr
        upd = mgr.true
        for c, n, name in zip(self.f_cur, self.f_nxt, self.fluent_names):
            fl = self.fluents[name]
            if label in fl.initiating:
                upd &= mgr.var(n)
            elif label in fl.terminating:
                upd &= ~mgr.var(n)
            else:
                upd &= mgr.var(n).equiv(mgr.var(c))
        return upd

    def _automaton_move(self, label: str) -> Any:
        """(q, fluents after the step, q'): the automaton reads the valuation after `label`; a state
        without a matching move goes to the sink, which it never leaves."""
        key = label if label in self.action_atoms else None
        if key in self._ba_cache:
            return self._ba_cache[key]
        mgr, ba = self.mgr, self.ba
        lit = {name: mgr.var(n) for name, n in zip(self.fluent_names, self.f_nxt)}
        for atom in self.action_atoms:
            lit[atom] = mgr.true if atom == label else mgr.false
        cond = []
        for r in range(ba.n_states):
            c = mgr.true
            for x in ba.positive[r]:
                c &= lit[x]
            for x in ba.negative[r]:
                c &= ~lit[x]
            cond.append(c)
        rel = self._q(self.sink) & self._q(self.sink, True)
        for q in range(ba.n_states):
            moves, matched = mgr.false, mgr.false
            for r in ba.successors[q]:
                moves |= cond[r] & self._q(r, True)
                matched |= cond[r]
            moves |= ~matched & self._q(self.sink, True)
            rel |= self._q(q) & moves
        self._ba_cache[key] = rel
        return rel

    def _error_doom(self, step, doomed_next: Any) -> Any:
        """The product states from which `step` goes into ERROR and takes the automaton into
        `doomed_next` (next automaton bits) as it reads the step."""
        moved = step.error_pre & self._fluent_update(step.name) & self._automaton_move(step.name)
        return self.mgr.exist(self.own_nxt, moved & doomed_next)

    def doomed_by_error(self, doomed) -> Any:
        """The product states with a system step into ERROR that the formula's automaton reads into a
        doomed state (`doomed`: automaton states): the execution ends there, violating it."""
        self._doomed_next = self.mgr.false
        for v in sorted(doomed):
            self._doomed_next |= self._q(v, True)
        out = self.mgr.false
        for step in self.search.rel.steps:
            if step.error_pre != self.mgr.false:
                out |= self._error_doom(step, self._doomed_next)
        return out

    def error_step(self, point: Any) -> str:
        """The label of a step from `point` into ERROR that dooms the automaton (after doomed_by_error)."""
        return next(s.name for s in self.search.rel.steps if s.error_pre != self.mgr.false
                    and point & self._error_doom(s, self._doomed_next) != self.mgr.false)

    # ---- images ------------------------------------------------------------------------------
    def image(self, step: _Step, states: Any) -> Any:
        """The states one `step` leads to from `states`."""
        moved = self.mgr.and_exists(states, step.relation, step.cur_vars)
        return self.mgr.rename(moved, step.next_to_cur)

    def preimage(self, step: _Step, states: Any) -> Any:
        """The states from which one `step` leads into `states`."""
        shifted = self.mgr.rename(states, step.cur_to_next)
        return self.mgr.and_exists(shifted, step.relation, step.next_vars)

    def post(self, states: Any) -> Any:
        """The successors of `states` (one step of any kind)."""
        out = self.mgr.false
        for step in self.clusters:
            out |= self.image(step, states)
            self.search.guard()
        return out

    def forward(self, start: Any) -> tuple[Any, Any]:
        """Everything `start` reaches (itself included), and the states reached last (breadth first:
        those farthest from `start`)."""
        reached = frontier = start
        while True:
            new = self.post(frontier) & ~reached
            if new == self.mgr.false:
                return reached, frontier
            reached |= new
            frontier = new

    def backward(self, target: Any, within: Any) -> Any:
        """Every state of `within` that reaches `target` (itself included)."""
        reached = target & within
        while True:
            before = reached
            for step in self.clusters:
                reached |= self.preimage(step, reached) & within
                self.search.guard()
            if reached == before:
                return reached

    def explore(self, stop: Any | None = None) -> tuple[list[Any], Any]:
        """BFS layers from the start (to the fixpoint, or to the first layer meeting `stop`)."""
        layers = [self.start]
        reach = frontier = self.start
        while stop is None or frontier & stop == self.mgr.false:
            new = self.post(frontier) & ~reach
            if new == self.mgr.false:
                break
            reach |= new
            layers.append(new)
            frontier = new
        return layers, reach

    # ---- points and traces -------------------------------------------------------------------
    def pick(self, u: Any) -> Any:
        """One product state of the non-empty set u, as a BDD."""
        return self.mgr.cube(self.mgr.pick(u, self.cur_vars))

    def trace_to(self, layers: list[Any], depth: int, point: Any) -> list[str]:
        """A shortest trace from the start to `point`, which lies in layer `depth`."""
        labels: list[str] = []
        for k in range(depth, 0, -1):
            for step in self.steps:
                pre = self.preimage(step, point) & layers[k - 1]
                if pre != self.mgr.false:
                    labels.append(step.name)
                    point = self.pick(pre)
                    break
            else:  # every state of layer k has a predecessor in layer k-1
                raise AssertionError(f"no predecessor in BFS layer {k - 1}")
        return labels[::-1]

    def cycle_through(self, point: Any) -> list[str]:
        """A shortest cycle from `point` back to itself (empty when `point` has no step)."""
        from .cycles import shortest_cycle

        if point & self.enabled == self.mgr.false:
            return []
        return shortest_cycle(point, self.mgr.false, self.post, self.steps, self.preimage, self.pick)

    def system_state(self, point: Any) -> tuple[int, ...]:
        """The components' local states in the product state `point`."""
        assignment = self.mgr.pick(point, self.cur_vars)
        return tuple(cv.decode(assignment) for cv in self.enc.vars)

    # ---- the sets of a violation ---------------------------------------------------------------
    def terminal_state(self, v: Any, region: Any) -> Any:
        """A state of a terminal (bottom strongly connected) set reached from the state `v` of
        `region`, a set closed under steps: a dead state, or one every state it reaches reaches back."""
        mgr = self.mgr
        dead = region & ~self.enabled
        while True:
            if v & dead != mgr.false:
                return v
            reach_v, farthest = self.forward(v)
            if reach_v & dead != mgr.false:  # a dead state is a terminal set of its own
                return self.pick(reach_v & dead)
            rest = reach_v & ~self.backward(v, reach_v)
            if rest == mgr.false:
                return v
            # rest is closed under steps and holds a terminal set; its states farthest from v are
            # the likeliest to lie in one already
            deep = rest & farthest
            v = self.pick(deep if deep != mgr.false else rest)

    def nearest_terminal_set(self, region: Any, layers: list[Any]) -> tuple[int, Any]:
        """(depth, set): the terminal set of `region` (closed under steps) that meets the earliest
        BFS layer, with that layer. Its dead states count as one set; the other sets are found one
        at a time, each round removing all that reaches the last (at most MAX_TERMINAL_SETS rounds:
        past that the nearest found so far is taken)."""
        mgr = self.mgr
        dead = region & ~self.enabled
        found: list[Any] = []
        remaining = region
        if dead != mgr.false:
            found.append(dead)
            remaining &= ~self.backward(dead, region)
        while remaining != mgr.false and len(found) < MAX_TERMINAL_SETS:
            v = self.terminal_state(self.pick(remaining & layers[_first_layer(layers, remaining,
                                                                              mgr.false)]),
                                    remaining)
            ts, _ = self.forward(v)
            found.append(ts)
            remaining &= ~self.backward(ts, remaining)
        return min(((_first_layer(layers, ts, mgr.false), ts) for ts in found), key=lambda x: x[0])


def _first_layer(layers: list[Any], states: Any, false: Any) -> int:
    """The first BFS layer that meets `states`."""
    return next(k for k, layer in enumerate(layers) if layer & states != false)


def symbolic_ltl(search, formula, fluents: Mapping[str, Fluent], name: str, tag: str = "l",
                 state_label=None) -> Finding | None:
    """The violation of `formula` by the composition of a finished symbolic `search`, as the explicit
    engine (fsmlang.analysis.ltl.check_ltl) finds it, or None.

    `tag` prefixes the product's own BDD variables (one tag per formula checked on one manager);
    `state_label(local states)` names the system state (default: local state numbers).
    """
    from ...model.buchi import buchi_automaton

    ba = buchi_automaton(Not(formula))
    p = _LTLProduct(search, ba, fluents, tag)
    mgr = p.mgr
    label = state_label or (lambda st: "(" + ",".join(map(str, st)) + ")")
    if ba.is_safety:  # the first step into a doomed automaton state, steps into ERROR included
        doomed = p._states(ba.doomed)
        into_error = p.doomed_by_error(ba.doomed)
        layers, _ = p.explore(stop=doomed | into_error)
        hit = layers[-1] & doomed
        if hit != mgr.false:
            point = p.pick(hit)
            return _finding(name, p.trace_to(layers, len(layers) - 1, point), [],
                            label(p.system_state(point)), "safety")
        hit = layers[-1] & into_error
        if hit == mgr.false:
            return None
        point = p.pick(hit)
        trace = [*p.trace_to(layers, len(layers) - 1, point), p.error_step(point)]
        return _finding(name, trace, [], "ERROR", "safety")
    layers, reach = p.explore()
    accepting = p._states(ba.accepting) & reach
    eventually = p.backward(accepting, reach)  # EF accepting
    bad = reach & ~p.backward(reach & ~eventually, reach)  # AG EF accepting
    if bad == mgr.false:
        return None
    depth, ts = p.nearest_terminal_set(bad, layers)
    point = p.pick(ts & layers[depth])
    return _finding(name, p.trace_to(layers, depth, point), p.cycle_through(point),
                    label(p.system_state(point)), "liveness")


def _finding(name: str, trace, cycle, state: str, kind: str) -> Finding:
    """The finding in the explicit engine's words."""
    return Finding(check="ltl", severity="error", message=f"Violation of LTL property: {name}",
                   trace=tuple(trace), cycle=tuple(cycle), state=state,
                   details={"assertion": name, "kind": kind})
