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

from collections.abc import Callable, Mapping
from dataclasses import dataclass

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


@dataclass(frozen=True)
class SystemEdges:
    """The system an assertion is checked on, as integer edge arrays: state 0 the start, the
    transitions of state s at `start[s]:start[s+1]` in the order the search takes them."""

    name: str
    actions: tuple[str, ...]
    start: np.ndarray   # int64[n + 1]: CSR offsets by source state
    act: np.ndarray     # action index of each transition
    dst: np.ndarray     # target of each transition (ERROR = -1)
    state_name: Callable[[int], str]
    span: Span | None = None

    @staticmethod
    def of_lts(lts: LTS) -> SystemEdges:
        """An LTS's transitions (sorted by source, action, target)."""
        tr = np.array(lts.transitions, dtype=np.int64).reshape(-1, 3)
        start = np.searchsorted(tr[:, 0], np.arange(lts.n_states + 1)).astype(np.int64)
        return SystemEdges(lts.name, lts.actions, start, tr[:, 1], tr[:, 2], lts.state_name, lts.span)

    @staticmethod
    def of_graph(graph, name: str) -> SystemEdges:
        """An explored product's recorded edges (model.stategraph.StateGraph, in LTSA's order); no
        LTS is built: state names are decoded only for the state a finding names."""
        t = graph.tables
        start = graph.edge_start.astype(np.int64, copy=False)  # (CSR offsets by source, n + 1)

        def state_name(s: int) -> str:
            if s == ERROR:
                return "ERROR"
            parts = [t.names[i][int(t.decode(graph.codes[s:s + 1], i)[0])] for i in range(t.k)]
            return "(" + ",".join(parts) + ")" if t.k > 1 else str(parts[0])
        return SystemEdges(name, tuple(t.actions), start, graph.edge_act, graph.edge_dst,
                           state_name, graph.product.span)


def check_ltl(system: LTS | SystemEdges, formula, fluents: Mapping[str, Fluent], name: str,
              max_states: int | None = None, limits: Limits | None = None) -> Finding | None:
    """The violation of `formula` by `system` as LTSA finds it (see the module doc), or None.

    The product search stops with StateExplosionError past the limits (`limits`, default the record
    in force, with `max_states` if given): its states, the memory budget, the deadline.

    The finding's `trace` leads from the start to the violation; for a liveness violation `cycle`
    is a cycle in the terminal set of states the execution stays in.
    """
    from ..model.buchi import buchi_automaton

    limits = (limits or active()).with_states(max_states)
    edges = SystemEdges.of_lts(system) if isinstance(system, LTS) else system
    ba = buchi_automaton(Not(formula))
    limits.check_time(f"LTL check of {edges.name}", edges.span, "its automaton made")
    product = _Product(edges, ba, fluents, limits, first_bad_only=ba.is_safety)
    if ba.is_safety:
        hit = product.first_bad_step()
        if hit is None:
            return None
        src, act = hit
        return _finding(edges, name, product, src, (), "safety", last=act)
    found = product.accepting_terminal_set()
    if found is None:
        return None
    entry, cycle = found
    return _finding(edges, name, product, entry, cycle, "liveness")


def _finding(system: SystemEdges, name: str, product: _Product, state: int, cycle, kind: str,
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
    """The reachable product of the system, its fluents and the automaton, explored breadth first
    in compiled code (ltljit.py).

    A product state is (system state, fluent bits, automaton state); the automaton state `sink`
    is the completion: entered when no automaton move accepts the valuation, never left. For a
    safety check (`first_bad_only`) the search stops at the first step into a doomed state, keeping
    no edges: that step ends the shortest counterexample.
    """

    def __init__(self, system: LTS | SystemEdges, ba, fluents: Mapping[str, Fluent], limits: Limits,
                 first_bad_only: bool = False):
        if isinstance(system, LTS):
            system = SystemEdges.of_lts(system)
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
        self.n_f = 1 << len(fluent_names)  # fluent valuations (action bits are never stored)
        self.f0 = sum(1 << bit[f] for f in fluent_names if fluents[f].initially)
        self.pos = [sum(1 << bit[x] for x in ba.positive[q]) for q in range(ba.n_states)]
        self.neg = [sum(1 << bit[x] for x in ba.negative[q]) for q in range(ba.n_states)]
        self.sink = ba.n_states
        self.n_q = ba.n_states + 1
        self._explore(limits, stop_at_bad=first_bad_only)

    def _ba_moves(self, q: int, val: int, cache: dict) -> tuple[int, ...]:
        """The automaton states q may enter reading `val` (the sink when none may)."""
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

    def _explore(self, limits: Limits, stop_at_bad: bool) -> None:
        from .ltljit import TOO_MANY, product_search

        sys_, ba = self.system, self.ba
        if (len(sys_.start) - 1) * self.n_f * self.n_q >= 1 << 62:
            raise self._explosion("the product's states do not fit one 64-bit key")
        ba_start = np.zeros(ba.n_states + 1, dtype=np.int64)
        np.cumsum([len(s) for s in ba.successors], out=ba_start[1:])
        ba_succ = np.array([r for s in ba.successors for r in s], dtype=np.int64)
        doomed = np.zeros(self.n_q, dtype=bool)
        doomed[list(ba.doomed)] = True
        i64 = np.int64
        system = (sys_.start, sys_.act, sys_.dst, np.arange(len(sys_.actions), len(self.names)),
                  np.array(self.set_mask, i64), np.array(self.clear_mask, i64),
                  np.array(self.act_bits, i64))
        automaton = (ba_start, ba_succ, np.array(self.pos + [0], i64), np.array(self.neg + [0], i64),
                     doomed)

        max_states = limits.max_states

        def checkpoint(states: int, edges: int) -> None:  # the memory and time budgets
            limits.check(f"LTL check of {sys_.name}", sys_.span,
                         f"{states:,} product states, {edges:,} transitions")
        got = product_search(system, automaton, self.f0, self.n_f, max_states,
                             want_edges=not stop_at_bad, stop_at_bad=stop_at_bad,
                             checkpoint=checkpoint)
        if got["status"] == TOO_MANY:
            raise self._explosion(f"more than {max_states:,} product states")
        self.keys, self.parent, self.via = got["keys"], got["parent"], got["via"]
        self.src, self.dst, self.edge_act = got["src"], got["dst"], got["act"]
        self.first_bad = got["first_bad"]  # (product state, action, system target) or None

    def _explosion(self, why: str) -> StateExplosionError:
        return StateExplosionError([Diagnostic(
            "error", "state_explosion", f"LTL check of {self.system.name}: {why}",
            self.system.span or Span.unknown(),
            hint="raise --max-states, or hide or minimise the parts the assertion does not name")])

    @property
    def states(self) -> _States:
        """Each product state as (system state, fluent bits, automaton state), by number."""
        return _States(self.keys, self.n_f, self.n_q)

    def trace_to(self, state: int) -> list[int]:
        """The action indices of the breadth-first (shortest) path from the start to `state`."""
        out = []
        parent, via = self.parent, self.via
        while state > 0:
            out.append(int(via[state]))
            state = int(parent[state])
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

        comp, leaves = graph.terminal_labels(self._offsets(), self.dst)  # no edge leaves the leaves
        accepting = np.zeros(self.n_q, dtype=bool)
        accepting[list(self.ba.accepting)] = True
        has_accept = np.zeros_like(leaves)
        has_accept[comp[accepting[self.keys % self.n_q]]] = True
        bad = leaves & has_accept
        # states are numbered breadth first, so the smallest number is the nearest entry
        hits = np.flatnonzero(bad[comp])
        if len(hits) == 0:
            return None
        entry = int(hits[0])
        return entry, self._cycle_through(entry)

    def _offsets(self) -> np.ndarray:
        """The product's edges by source as CSR offsets (its edges are made in source order)."""
        start = np.zeros(len(self.keys) + 1, dtype=np.int64)
        np.cumsum(np.bincount(self.src, minlength=len(self.keys)), out=start[1:])
        return start

    def _cycle_through(self, entry: int) -> list[int]:
        """A shortest cycle from `entry` back to itself, as action indices (`entry` lies in a
        terminal set, so every path from it stays inside)."""
        from ..model import graph

        path = graph.shortest_cycle(self._offsets(), self.dst, entry)
        return self.edge_act[np.asarray(path, dtype=np.int64)].tolist()


class _States:
    """Product state number -> (system state, fluent bits, automaton state), decoded on demand."""

    def __init__(self, keys: np.ndarray, n_f: int, n_q: int):
        self.keys, self.n_f, self.n_q = keys, n_f, n_q

    def __len__(self) -> int:
        return len(self.keys)

    def __getitem__(self, i: int) -> tuple[int, int, int]:
        k = int(self.keys[i])
        return k // (self.n_q * self.n_f), (k // self.n_q) % self.n_f, k % self.n_q

    def __iter__(self):
        return (self[i] for i in range(len(self.keys)))
