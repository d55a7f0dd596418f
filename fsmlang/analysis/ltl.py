"""Fluent linear temporal logic over an LTS, with LTSA's semantics.

Formulas are frozen dataclasses (the lead lowers FSP `assert`s into them, `forall`/`exists` and
indexed fluents already expanded). An `Atom` names a fluent when one of that name is given, else an
action: the action atom holds exactly when that action was the last one taken.

LTSA's semantics, which `check_ltl` reproduces (from its ltl package, ProgressCheck and Analyser):
  * The formula is read on the sequence of states *after* each step: position 0 is the state after
    the first action (LTSA's SYNC process lets the Büchi automaton read a valuation only after an
    action), so e.g. a state formula `QUIESCENT` fails with a one-action trace.
  * Every step counts, tau included: a step by an action named in no fluent and no atom is LTSA's
    '*' move. Fluents change on their initiating / terminating actions and hold otherwise.
  * Fair choice (LTSA's default `strongFairFlag`): the negated formula's automaton, made complete by
    a non-accepting sink, is composed with the system; a violation is a reachable *terminal*
    strongly connected set of product states (no way out) that contains an accepting state. So an
    execution that could always leave a loop is assumed to leave it eventually.
  * A state with no successor (deadlock or END) is such a terminal set by itself: the execution
    ends there and violates the formula when the automaton's state at its end is accepting.
  * When every accepting state of the automaton accepts whatever follows (a safety formula), the
    counterexample is the shortest trace that enters such a state, with no cycle, as LTSA reports
    it after turning the automaton into a safety property.
  * The property is composed with the system as one more process, so an action the formula names
    (in a fluent or as an atom) that is not in the system's alphabet is unconstrained: it may
    happen at any time. (LTSA: `CONVOY` fails `[]!(RED && BLUE)` by `red.1.enter, blue.1.enter`.)
  * A step into ERROR (a property process of the system, e.g. an `ltl_property` composed in the
    target, is violated) ends the execution, but it is a step of it: the automaton reads it, and a
    safety formula is violated when that step takes the automaton into a doomed state (MTSA's
    `||ExpectedC = FLTLP.` with `ltl_property FLTLP = F`: `p, p` leads FLTLP into ERROR and
    violates F; LTSA checks a safety formula by one safety search of the system with the formula's
    property, which meets both ERRORs on that step). A step into ERROR that the formula allows is
    the safety check's finding only (LTSA names that property), as it is for a liveness formula.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..diagnostics import Diagnostic, Span, StateExplosionError
from ..limits import Limits, active

# The formula vocabulary lives in fsmlang.model.formulas; re-exported: the checker's public names
from ..model.formulas import (  # noqa: F401
    Always,
    And,
    Atom,
    Eventually,
    FalseF,
    Fluent,
    Formula,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    TrueF,
    Until,
    WeakUntil,
    atoms_of,
)
from ..model.lts import ERROR, LTS
from .findings import Finding

# ---- the check -----------------------------------------------------------------------------------
_CHECK_EVERY = (1 << 12) - 1  # the limits' clock and memory are looked at every 4,096 states


def check_ltl(system: LTS, formula, fluents: Mapping[str, Fluent], name: str,
              max_states: int | None = None, limits: Limits | None = None) -> Finding | None:
    """The violation of `formula` by `system` as LTSA finds it (see the module doc), or None.

    The product search stops with StateExplosionError past the limits (`limits`, default the record
    in force, with `max_states` if given): its states, the memory budget, the deadline.

    The finding's `trace` leads from the start to the violation; for a liveness violation `cycle`
    is a cycle in the terminal set of states the execution stays in.
    """
    from ..model.buchi import buchi_automaton

    limits = (limits or active()).with_states(max_states)
    ba = buchi_automaton(Not(formula))
    limits.check_time(f"LTL check of {system.name}", system.span, "its automaton made")
    product = _Product(system, ba, fluents, limits)
    if ba.is_safety:
        hit = product.first_bad_step()
        if hit is None:
            return None
        src, act = hit
        return _finding(system, name, product, src, (), "safety", last=act)
    found = product.accepting_terminal_set()
    if found is None:
        return None
    entry, cycle = found
    return _finding(system, name, product, entry, cycle, "liveness")


def _finding(system: LTS, name: str, product: _Product, state: int, cycle, kind: str,
             last: int | None = None) -> Finding:
    """The finding for a violation reached at product `state`, or by the step `last` out of it."""
    trace = product.trace_to(state)
    if last is None:
        where = product.states[state][0]
    else:
        trace.append(last)
        where = product.step_target(state, last)
    return Finding(
        check="ltl",
        severity="error",
        message=f"Violation of LTL property: {name}",
        trace=tuple(product.names[a] for a in trace),
        cycle=tuple(product.names[a] for a in cycle),
        state=system.state_name(where),
        details={"assertion": name, "kind": kind},
    )


class _Product:
    """The reachable product of the system, its fluents and the automaton, explored breadth first.

    A product state is (system state, fluent bits, automaton state); the automaton state `sink`
    is the completion: entered when no automaton move accepts the valuation, never left.
    """

    def __init__(self, system: LTS, ba, fluents: Mapping[str, Fluent], limits: Limits):
        self.system, self.ba = system, ba
        used = sorted(ba.atoms)
        fluent_names = [x for x in used if x in fluents]
        action_names = [x for x in used if x not in fluents]
        bit = {x: i for i, x in enumerate(fluent_names + action_names)}
        # The formula's own actions that the system's alphabet lacks are free: LTSA composes the
        # property with the system, and an action in one machine's alphabet only is unconstrained.
        named = set(action_names).union(*(fluents[f].initiating | fluents[f].terminating
                                          for f in fluent_names))
        self.free = sorted(named - set(system.actions))
        self.names = (*system.actions, *self.free)
        n_act = len(self.names)
        self.set_mask = [0] * n_act
        self.clear_mask = [0] * n_act
        self.act_bits = [0] * n_act
        for i, act in enumerate(self.names):
            for f in fluent_names:
                if act in fluents[f].initiating:
                    self.set_mask[i] |= 1 << bit[f]
                elif act in fluents[f].terminating:
                    self.clear_mask[i] |= 1 << bit[f]
            if act in bit and act not in fluents:
                self.act_bits[i] = 1 << bit[act]
        f0 = sum(1 << bit[f] for f in fluent_names if fluents[f].initially)
        self.pos = [sum(1 << bit[x] for x in ba.positive[q]) for q in range(ba.n_states)]
        self.neg = [sum(1 << bit[x] for x in ba.negative[q]) for q in range(ba.n_states)]
        self.sink = ba.n_states
        # the first step, in breadth-first order, into a doomed automaton state (ERROR steps too)
        self.first_bad: tuple[int, int, int] | None = None  # (product state, action, system target)
        self._explore((0, f0, 0), limits)

    def _ba_moves(self, q: int, val: int, cache: dict) -> tuple[int, ...]:
        key = (q, val)
        got = cache.get(key)
        if got is None:
            if q == self.sink:
                got = (self.sink,)
            else:
                got = tuple(r for r in self.ba.successors[q]
                            if val & self.pos[r] == self.pos[r] and not val & self.neg[r])
                got = got or (self.sink,)
            cache[key] = got
        return got

    def _explore(self, start: tuple[int, int, int], limits: Limits) -> None:
        base = len(self.system.actions)
        free_moves = [(base + k, None) for k in range(len(self.free))]
        table = self.system.out_table()
        index = {start: 0}
        states = [start]
        parent = [-1]
        via = [-1]
        src: list[int] = []
        dst: list[int] = []
        eact: list[int] = []
        cache: dict = {}
        doomed = self.ba.doomed
        max_states, subject = limits.max_states, f"LTL check of {self.system.name}"
        i = 0
        while i < len(states):
            if not i & _CHECK_EVERY:
                limits.check(subject, self.system.span, f"{len(states):,} product states reached")
            m, f, q = states[i]
            for act, d in (*table[m], *free_moves):
                if d is None:  # a free action: the system stays where it is
                    d = m
                f2 = (f | self.set_mask[act]) & ~self.clear_mask[act]
                val = f2 | self.act_bits[act]
                moves = self._ba_moves(q, val, cache)
                if self.first_bad is None and q not in doomed and any(r in doomed for r in moves):
                    self.first_bad = (i, act, d)
                if d == ERROR:  # the execution ends here: no product state beyond
                    continue
                for r in moves:
                    key = (d, f2, r)
                    j = index.get(key)
                    if j is None:
                        j = len(states)
                        if j >= max_states:
                            raise StateExplosionError([Diagnostic(
                                "error", "state_explosion",
                                f"{subject}: more than {max_states:,} product states",
                                self.system.span or Span.unknown(),
                                hint="raise --max-states, or hide or minimise the parts the "
                                     "assertion does not name")])
                        index[key] = j
                        states.append(key)
                        parent.append(i)
                        via.append(act)
                    src.append(i)
                    dst.append(j)
                    eact.append(act)
            i += 1
        self.states, self.parent, self.via = states, parent, via
        self.src = np.asarray(src, dtype=np.int64)
        self.dst = np.asarray(dst, dtype=np.int64)
        self.edge_act = eact

    def trace_to(self, state: int) -> list[int]:
        """The action indices of the breadth-first (shortest) path from the start to `state`."""
        out = []
        while state > 0:
            out.append(self.via[state])
            state = self.parent[state]
        return out[::-1]

    def first_bad_step(self) -> tuple[int, int] | None:
        """(product state, action) of the first step in breadth-first order (so ending a shortest
        trace) that takes the automaton into a doomed state, the system's steps into ERROR included."""
        return None if self.first_bad is None else self.first_bad[:2]

    def step_target(self, state: int, act: int) -> int:
        """The system state the first bad step out of product `state` on `act` enters."""
        assert self.first_bad is not None and self.first_bad[:2] == (state, act)
        return self.first_bad[2]

    def accepting_terminal_set(self) -> tuple[int, list[int]] | None:
        """The terminal strongly connected set with an accepting state nearest the start: its first
        reached state and a shortest cycle through it (empty when the set is one dead state)."""
        from ..model import graph

        n = len(self.states)
        comp = graph.strong_components(graph.csr_by_source(n, self.src, self.dst))
        leaves = graph.terminal_components(comp, self.src, self.dst)  # no edge leaves them
        accepting = np.fromiter((s[2] in self.ba.accepting for s in self.states), bool, n)
        has_accept = np.zeros_like(leaves)
        has_accept[comp[accepting]] = True
        bad = leaves & has_accept
        # states are numbered breadth first, so the smallest number is the nearest entry
        hits = np.flatnonzero(bad[comp])
        if len(hits) == 0:
            return None
        entry = int(hits[0])
        return entry, self._cycle_through(entry)

    def _cycle_through(self, entry: int) -> list[int]:
        """A shortest cycle from `entry` back to itself, as action indices (`entry` lies in a
        terminal set, so every path from it stays inside)."""
        from ..model import graph

        order = np.argsort(self.src, kind="stable")
        starts = np.searchsorted(self.src[order], np.arange(len(self.states) + 1))
        acts, dst = self.edge_act, self.dst

        def moves(u: int):
            return ((acts[e], int(dst[e])) for e in order[starts[u]:starts[u + 1]].tolist())
        found = graph.shortest_path(entry, moves, lambda u, v: v == entry)
        return [] if found is None else found[0]
