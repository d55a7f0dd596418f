"""Sequential process definition -> LTS, following LTSA's StateMachine compiler step by step.

The steps, as LTSA takes them: (1) number the explicit states (the process and its local
definitions, indexed ones expanded in range order) in text order; (2) resolve aliases (`P = Q`,
`P = if c then Q else R`, `P = A;B;Q`) in text order; (3) add the transitions of every choice in
text order, giving each prefix step a fresh state; (4) collapse aliases, and renumber by LTSA's
depth-first search from the start state, dropping what is unreachable.
"""

from __future__ import annotations

import operator
from collections.abc import Sequence
from dataclasses import dataclass, field
from itertools import accumulate, chain, islice
from typing import TYPE_CHECKING

from ..diagnostics import Diagnostic, Span, did_you_mean, warning
from ..limits import active
from ..model.lts import ERROR, LTS, TAU, LazyMapping, ltsa_reachable_order, unique_state_names
from ..syntax import nodes as A
from . import scope as _scope
from .scope import Scope, Value, as_int, evaluate, expand_labels, fail, index_bindings, static_label

if TYPE_CHECKING:
    from .program import Program

StateKey = str  # LTSA's flattened name of an explicit state: "PORT.3.1.2" (values joined by '.')


def state_key(name: str, values=()) -> StateKey:
    """LTSA identifies `P[3][1.2]` and `P[3.1][2]`: both are the state named "P.3.1.2"."""
    return ".".join([name, *(str(v) for v in values)])


@dataclass
class _Machine:
    """The StateMachine under construction: pre-numbered states and transitions on action numbers.

    Invariant: `alphabet` maps each visible action to its number, 1, 2, ... in order of first
    occurrence (tau is 0), so `(TAU, *alphabet)` is the LTS's action table and a transition's action
    number is final when the transition is made.
    """

    names: list[str] = field(default_factory=list)          # pre-number -> display name
    spans: list[Span | None] = field(default_factory=list)
    explicit: dict[StateKey, int] = field(default_factory=dict)
    aliases: dict[int, int] = field(default_factory=dict)
    alias_spans: dict[int, Span] = field(default_factory=dict)
    transitions: list[tuple[int, int, int]] = field(default_factory=list)  # (src, action no., dst)
    trans_spans: list[Span | None] = field(default_factory=list)  # each transition's prefix
    alphabet: dict[str, int] = field(default_factory=dict)
    end_states: set[int] = field(default_factory=set)
    stop_state: int | None = None
    end_state: int | None = None
    budget: _Budget | None = None
    action_chars: int = 0  # [characters] of the alphabet's names so far (bounded: MAX_SET_CHARACTERS)

    def new_state(self, name: str, span: Span | None = None) -> int:
        budget = self.budget
        if budget is not None and len(self.names) + len(self.transitions) >= budget.due:
            budget.spend(len(self.names), len(self.transitions), span)
        self.names.append(name)
        self.spans.append(span)
        return len(self.names) - 1

    def action(self, name: str) -> int:
        """The number of an action, given on its first occurrence."""
        if name == TAU:
            return 0
        number = self.alphabet.get(name)
        if number is None:
            number = self.alphabet[name] = len(self.alphabet) + 1
        return number

    def add(self, src: int, action: str, dst: int, span: Span | None) -> None:
        budget = self.budget
        if budget is not None and len(self.names) + len(self.transitions) >= budget.due:
            budget.spend(len(self.names), len(self.transitions), span)
        number = self.alphabet.get(action)
        if number is None:
            self.action_chars += len(action)
            cap = _scope.MAX_SET_CHARACTERS  # read when used: tests lower it
            if self.action_chars > cap:  # long names multiplied: a label of many sets
                fail(f"the actions of this process are more than {cap:,} characters "
                     "long in all (its labels' sets and ranges multiply them)",
                     span or Span.unknown(), "use fewer or smaller sets and ranges in one label",
                     code="state_explosion")
            number = self.action(action)
        self.transitions.append((src, number, dst))
        self.trans_spans.append(span)


# [states + transitions] one process's default bound: a Python-object machine of this size takes about
# 2 GiB and half a minute; a composition's components are far smaller (--max-states raises it)
DEFAULT_MAX_ELABORATION = 5_000_000


class _Budget:
    """Bounds the work of elaborating one process: states plus transitions, and memory.

    Invariant: every state and transition the compiler makes is counted before it is made (states
    plus transitions made so far), so an index range such as a[i:0..9999999][j:0..9999999] stops at
    the limit, not at MemoryError; `spend` is called whenever that count has reached `due`, the next
    count at which the limit or the memory is to be looked at (below it, spending does nothing).
    """

    CHECK_EVERY = 4096  # [items] how often the resident memory is looked at

    def __init__(self, name: str, span: Span | None, max_states: int):
        self.name, self.span, self.max_states = name, span, max_states
        self.due = min(max_states, self.CHECK_EVERY - 1)

    def spend(self, states: int, transitions: int, where: Span | None) -> None:
        made = states + transitions
        self.due = min(self.max_states, made + self.CHECK_EVERY)
        if made >= self.max_states:
            from ..diagnostics import StateExplosionError, error

            span = where if where is not None and where.line > 0 else self.span
            raise StateExplosionError([error(
                "state_explosion", f"{self.name}: more than {self.max_states:,} states and "
                f"transitions while elaborating the process ({states:,} states, {transitions:,} "
                "transitions)", span or Span.unknown(),
                hint="raise --max-states, or make the index ranges smaller")])
        if (made + 1) % self.CHECK_EVERY == 0:  # every 4096th item (small processes never get here)
            from ..model import budget

            budget.check(self.name, where if where is not None and where.line > 0 else self.span,
                         f"{states:,} states and {transitions:,} transitions elaborated")


def state_display_name(key: StateKey) -> str:
    """`C[2]`, `NODE[red][0]`: the FSP spelling of an explicit state."""
    name, *values = key.split(".")
    return name + "".join(f"[{v}]" for v in values)


class SequentialCompiler:
    """Compiles one sequential process definition (with given parameter values) to an LTS."""

    def __init__(self, program: Program, pdef: A.ProcessDef, params: dict[str, Value],
                 instance_name: str):
        self.program = program
        self.pdef = pdef
        self.scope = Scope(program.globals, params, {})
        self.name = instance_name
        self.m = _Machine()
        limits = active()  # a state bound asked for bounds elaboration too
        self.m.budget = _Budget(instance_name, pdef.name_span,
                                limits.max_states if limits.states_given else DEFAULT_MAX_ELABORATION)
        # references to undefined states, one entry per place in the text:
        # (first state named, count, whether the name itself is undefined)
        self._undefined: dict[Span, list] = {}
        self._local_names: set[str] | None = None  # (made when a reference names no state)
        self._definitions: list[tuple[StateKey, A.Term, Scope, Span]] = []
        self._accepting: set[StateKey] = set()  # `P@ = ...` (LTSA's accepting states)

    @property
    def local_names(self) -> set[str]:
        """The process's name and its local processes' names (asked only about an undefined state)."""
        if self._local_names is None:
            self._local_names = {self.pdef.name} | {d.name for d in self.pdef.locals}
        return self._local_names

    # ---- step 1: explicit states ----------------------------------------------------------------
    def _explicit_states(self) -> None:
        pdef = self.pdef
        key = state_key(pdef.name)
        self.m.explicit[key] = self.m.new_state(pdef.name, pdef.name_span)
        self._definitions.append((key, pdef.body, self.scope, pdef.name_span))
        if pdef.accept:
            self._accepting.add(key)
        m, scope, definitions = self.m, self.scope, self._definitions
        explicit = m.explicit
        for loc in pdef.locals:
            name, indices, span = loc.name, loc.indices, loc.span
            if name in ("STOP", "END", "ERROR"):
                fail(f"'{name}' is reserved and cannot name a local process", span)
            if not indices and name not in explicit:  # `S1 = ...`, as exported specs are written
                explicit[name] = m.new_state(name, span)
                definitions.append((name, loc.body, scope, span))
                if loc.accept:
                    self._accepting.add(name)
                continue
            bindings = index_bindings(indices, scope) if indices else (((), scope),)
            for values, sc in bindings:
                key = state_key(loc.name, values) if values else loc.name  # (a name has no '.')
                if key in self.m.explicit:
                    fail(f"{state_display_name(key)} is defined twice in {pdef.name}", loc.span,
                         code="duplicate")
                self.m.explicit[key] = self.m.new_state(state_display_name(key) if values else key,
                                                        loc.span)
                self._definitions.append((key, loc.body, sc, loc.span))
                if loc.accept and not loc.indices:
                    self._accepting.add(key)

    # ---- states named by references -------------------------------------------------------------
    def _special(self, term) -> int | None:
        m = self.m
        if isinstance(term, A.Stop):
            if m.stop_state is None:
                m.stop_state = m.new_state("STOP", term.span)
            return m.stop_state
        if isinstance(term, A.End):
            if m.end_state is None:
                m.end_state = m.new_state("END", term.span)
                m.end_states.add(m.end_state)
            return m.end_state
        if isinstance(term, A.Error):
            return ERROR
        return None

    def _ref_state(self, ref: A.Ref, scope: Scope) -> int:
        """The state a reference names. A state the process does not define (an index outside
        the defined range, or a name that is no local process, even a top-level one) is ERROR
        with a warning, as in LTSA ("Q defined to be ERROR")."""
        key = state_key(ref.name, [evaluate(e, scope) for e in ref.indices]) if ref.indices \
            else ref.name
        state = self.m.explicit.get(key)
        if state is not None:
            return state
        entry = self._undefined.setdefault(
            ref.span, [state_display_name(key), 0, ref.name not in self.local_names, ref.name])
        entry[1] += 1
        return ERROR

    def _target(self, term: A.Term, scope: Scope, origin: str, span: Span | None) -> int:
        """The state that a prefix leads to: a named state, or a fresh state for a choice."""
        special = self._special(term)
        if special is not None:
            return special
        if isinstance(term, A.Ref):
            if term.args is not None:
                return self._insert([term], None, scope, origin)
            return self._ref_state(term, scope)
        if isinstance(term, A.Seq):
            return self._insert(list(term.parts[:-1]), term.parts[-1], scope, origin)
        if isinstance(term, A.If):
            while isinstance(term, A.If):  # a chain of `if`s is walked, not recursed into
                chosen = term.then if as_int(evaluate(term.cond, scope), term.cond) else term.orelse
                if chosen is None:
                    return self._special(A.Stop(term.span))
                term = chosen
            return self._target(term, scope, origin, span)
        if isinstance(term, A.Choice):
            state = self.m.new_state(origin, span)
            self._choice(state, term, scope)
            return state
        raise TypeError(f"not a process term: {term!r}")

    # ---- sequential composition -----------------------------------------------------------------
    def _insert(self, parts: list, last, scope: Scope, origin: str, start: int | None = None) -> int:
        """Insert the machines of `A;B;...` before the state `last` names; returns the entry state."""
        # order matters for the state numbers: the parts are compiled first, then the state after
        # them is made, then the inserted machines' states (as LTSA numbers them)
        machines = self._inserted_machines(parts, scope)
        after = self._state_after(last, scope, origin)
        if not machines:
            if start is not None:
                self._alias(start, after, None)
            return after
        return self._entry_of_inserted(machines, after, start)

    def _inserted_machines(self, parts: list, scope: Scope) -> list[LTS]:
        """The compiled machines of the parts before the last ';' (those that are just END left out)."""
        machines: list[LTS] = []
        for p in parts:
            if not isinstance(p, A.Ref) or p.indices:
                fail("only top-level processes (with arguments if they take them) may stand before "
                     "';' in a sequential composition", p.span)
            args = None if p.args is None else tuple(evaluate(a, scope) for a in p.args)
            lts = self.program.compile_sequential(p.name, args, p.span)
            if not lts.end_states:
                fail(f"{p.name} never terminates (it has no END), so nothing can follow it in "
                     "a sequential composition", p.span)
            if lts.n_transitions == 0 and 0 in lts.end_states:
                continue  # a machine that is just END contributes nothing, as in LTSA
            machines.append(lts)
        return machines

    def _state_after(self, last, scope: Scope, origin: str) -> int:
        """The state a sequential composition goes on to: its last part's (END when there is none)."""
        if last is None:
            return self._special(A.End(Span.unknown()))
        return self._target(last, scope, origin, None) if not isinstance(last, A.Ref) or \
            last.args is not None else self._ref_state(last, scope)

    def _entry_of_inserted(self, machines: list[LTS], after: int, start: int | None) -> int:
        """The entry state of `machines` copied in one after another: each END goes to the next
        machine's start, the last one's to `after`; the first machine starts at `start` if given."""
        blocks = []  # blocks[k][i]: the state here of machines[k]'s state i
        for k, lts in enumerate(machines):
            ids = []
            for i, nm in enumerate(lts.state_names):
                if k == 0 and i == 0 and start is not None:
                    ids.append(start)
                else:
                    ids.append(self.m.new_state(f"{lts.name}.{nm}", None))
            blocks.append(ids)
        for k, lts in enumerate(machines):
            ids = blocks[k]
            nxt = blocks[k + 1][0] if k + 1 < len(machines) else after
            for s, a, d in lts.transitions:
                action = lts.actions[a]
                if d == ERROR:
                    dst = ERROR
                elif d in lts.end_states:
                    dst = nxt
                else:
                    dst = ids[d]
                self.m.add(ids[s], action, dst, None)
            for action in lts.alphabet:  # an inserted machine brings its whole alphabet
                self.m.action(action)
        return blocks[0][0]

    # ---- step 2: aliases --------------------------------------------------------------------------
    def _alias(self, state: int, target: int, span: Span | None) -> None:
        if state != target:
            self.m.aliases[state] = target
            if span is not None:
                self.m.alias_spans[state] = span

    def _crunch(self, key: StateKey, body: A.Term, scope: Scope, span: Span) -> None:
        state = self.m.explicit[key]
        origin = state_display_name(key)
        while isinstance(body, A.If):
            chosen = body.then if as_int(evaluate(body.cond, scope), body.cond) else body.orelse
            body = chosen if chosen is not None else A.Stop(body.span)
        if isinstance(body, A.Choice):
            return
        if isinstance(body, A.Seq):
            self._insert(list(body.parts[:-1]), body.parts[-1], scope, origin, start=state)
            return
        if isinstance(body, A.Ref) and body.args is not None:
            self._insert([body], None, scope, origin, start=state)
            return
        target = self._special(body)
        if target is None:
            target = self._ref_state(body, scope)
        if target == state:
            fail(f"{origin} is defined as itself: a process must do an action before recursing",
                 span, code="unguarded_recursion")
        self._alias(state, target, span)

    # ---- step 3: transitions ----------------------------------------------------------------------
    def _choice(self, state: int, choice: A.Choice, scope: Scope) -> None:
        m = self.m
        explicit, alphabet, budget = m.explicit, m.alphabet, m.budget
        trans, trans_spans, names = m.transitions, m.trans_spans, m.names
        for item in choice.items:
            guard = item.guard
            if guard is not None and not as_int(evaluate(guard, scope), guard):
                continue
            actions, then = item.actions, item.then
            if len(actions) == 1 and type(then) is A.Ref and then.args is None:
                # `a.b[2] -> S1`, as exported specs are written: no stack, no scopes, one lookup
                label = actions[0]
                name = static_label(label)
                if name is not None:
                    dst = None if then.indices else explicit.get(then.name)
                    if dst is None:
                        dst = self._ref_state(then, scope)
                    number = alphabet.get(name)
                    if number is None or len(names) + len(trans) >= budget.due:
                        m.add(state, name, dst, label.span)  # a new action, or the budget is due
                    else:  # what m.add does for a known action below the budget's next look
                        trans.append((state, number, dst))
                        trans_spans.append(label.span)
                    continue
            self._chain(state, actions, then, scope, names[state], item.span)

    def _chain(self, state: int, actions: Sequence[A.Labels], then: A.Term, scope: Scope,
               origin: str, span: Span) -> None:
        """The transitions of `a -> b -> ... -> then` from `state`, each step to a fresh state.

        Depth first in LTSA's order (every value of the first label with all of its continuations
        before the next value), on an explicit stack so that a chain of 100,000 steps needs no
        recursion; prefix-state names are kept short (see _step_name).
        """
        n = len(actions)
        stack = [(expand_labels(actions[0], scope), state, 0, origin)]
        while stack:
            values, src, k, org = stack[-1]
            try:
                name, sc = next(values)
            except StopIteration:
                stack.pop()
                continue
            step_origin = _step_name(org, name)
            label = actions[k]
            if k + 1 < n:
                nxt = self.m.new_state(step_origin, label.span)
                self.m.add(src, name, nxt, label.span)
                stack.append((expand_labels(actions[k + 1], sc), nxt, k + 1, step_origin))
            else:
                dst = self._target(then, sc, step_origin, label.span)
                self.m.add(src, name, dst, label.span)

    def _transitions(self, key: StateKey, body: A.Term, scope: Scope) -> None:
        state = self.m.explicit[key]
        alias = isinstance(body, (A.Ref, A.Seq, A.Stop, A.End, A.Error))
        while isinstance(body, A.If):
            chosen = body.then if as_int(evaluate(body.cond, scope), body.cond) else body.orelse
            if chosen is None:
                return
            body = chosen
        if isinstance(body, A.Choice):
            self._choice(state, body, scope)
        if key in self._accepting and not alias:
            # LTSA marks an accepting state by a self-loop on `@NAME` (not on an alias)
            self.m.add(state, "@" + self.name, state, None)

    # ---- step 4: collapse and renumber ----------------------------------------------------------
    def _resolved(self) -> list[int]:
        """The state each pre-state stands for once aliases are collapsed (ERROR included).

        Invariant: the list has one entry more than there are pre-states, the last being ERROR, so
        that `rmap[d]` is right for `d == ERROR` (-1) too. Each alias chain is followed once (what a
        chain reaches is remembered), in the order the aliases were made, so the first cycle met is
        the one reported, as when every chain was walked from its start.
        """
        m = self.m
        rmap = [*range(len(m.names)), ERROR]
        done: set[int] = set()
        for first in m.aliases:
            path: list[int] = []
            place: dict[int, int] = {}  # state on this chain -> its place in `path`
            s = first
            while s in m.aliases and s not in done:
                if s in place:
                    cycle = " = ".join(m.names[x] for x in [*path[place[s]:], s])
                    fail(f"unguarded recursion: {cycle} never does an action",
                         m.alias_spans.get(s) or self.pdef.span, code="unguarded_recursion")
                place[s] = len(path)
                path.append(s)
                s = m.aliases[s]
            target = rmap[s]  # s is not an alias (or ERROR), or its chain is already resolved
            for x in path:
                rmap[x] = target
            done.update(path)
        return rmap

    def _collapsed(self, rmap: list[int]) -> tuple[list[tuple[int, int, int]], list[Span | None]]:
        """The transitions between the states aliases stand for, with their places in the text.

        A move of an alias of ERROR (an accepting mark on it) is dropped: no search reaches it. When
        no transition touches an alias (an exported spec: only `P = S0` is one), they are as made.
        """
        m = self.m
        trans, spans = m.transitions, m.trans_spans
        aliased = m.aliases.keys()
        if not trans or not aliased:
            return trans, spans
        if aliased.isdisjoint({s for s, _, _ in trans}) and \
                aliased.isdisjoint({d for _, _, d in trans}):
            return trans, spans
        kept = [((rmap[s], a, rmap[d]), sp) for (s, a, d), sp in zip(trans, spans)
                if rmap[s] != ERROR]
        return [t for t, _ in kept], [sp for _, sp in kept]

    def compile(self) -> tuple[LTS, list[Diagnostic], list[tuple[str, Span]]]:
        """The LTS, the warnings, and the explicit states that are never reached (name, span)."""
        self._explicit_states()
        for key, body, scope, span in self._definitions:
            if type(body) is not A.Choice:  # (a choice is no alias: it has no step 2)
                self._crunch(key, body, scope, span)
        self._all_transitions()
        m = self.m
        rmap = self._resolved()
        start = rmap[0]
        if start == ERROR:
            # `P = ERROR` (or an undefined name): LTSA makes it one state with tau to ERROR
            m.transitions, m.trans_spans = [(0, 0, ERROR)], [None]
            m.aliases.clear()
            rmap = [*range(len(m.names)), ERROR]
            start = 0
        trans, spans = self._collapsed(rmap)
        moves = sorted(trans)  # each state's moves adjacent, by action then target: LTSA's order
        targets: list[list[int]] = [[] for _ in range(len(m.names))]
        for s, _, d in moves:
            targets[s].append(d)
        order = ltsa_reachable_order(targets, start)
        number: list[int | None] = [None] * (len(m.names) + 1)  # pre-state -> state; None: unreached
        for i, s in enumerate(order):
            number[s] = i
        number[-1] = ERROR
        transitions = _renumbered(moves, targets, order, number)
        ends = frozenset(number[e] for e in m.end_states if number[e] is not None)
        names = [m.names[s] for s in order]
        lts = LTS(self.name, tuple(names if len(set(names)) == len(names) else
                                   unique_state_names(names)),
                  (TAU, *m.alphabet), transitions, ends,
                  state_spans=tuple(map(m.spans.__getitem__, order)),
                  transition_spans=LazyMapping(lambda: _first_spans(trans, spans, number,
                                                                    len(transitions))),
                  span=self.pdef.name_span)
        unreachable = self._unreachable(rmap, number) if len(order) < len(m.names) else []
        return lts, self._warnings(), unreachable

    def _all_transitions(self) -> None:
        """Step 3 over every definition in text order; a plain choice goes straight to _choice."""
        explicit, accepting = self.m.explicit, self._accepting
        for key, body, scope, _span in self._definitions:
            if type(body) is A.Choice and key not in accepting:
                self._choice(explicit[key], body, scope)  # what _transitions does for it
            else:
                self._transitions(key, body, scope)

    def _unreachable(self, rmap: list[int], number: list[int | None]) -> list[tuple[str, Span | None]]:
        """The explicit states never reached (name, place of definition), each name once, in
        definition order; a state whose alias target is reached counts as reached."""
        m = self.m
        unreachable = []
        if all(rmap[pre] == ERROR or number[rmap[pre]] is not None
               for pre, k in enumerate(number[:-1]) if k is None):
            return unreachable  # (each state not reached stands for one reached, as `P = S0`)
        reported: set[str] = set()
        for key, pre in m.explicit.items():
            target = rmap[pre]
            if target != ERROR and number[target] is None and number[pre] is None:
                label = state_display_name(key)
                if label not in reported:
                    reported.add(label)
                    unreachable.append((label, m.spans[pre]))
        return unreachable

    def _warnings(self) -> list[Diagnostic]:
        """One warning per reference that named undefined states, however many it named."""
        out = []
        for span, (first, count, unknown_name, name) in self._undefined.items():
            rest = count - 1
            more = f" (and {rest} more state{'s' if rest > 1 else ''} from this reference)" if rest else ""
            if not unknown_name:
                out.append(warning("undefined_state", f"{first} is not defined (an index outside "
                                   f"the range of its definition){more}: taken to be ERROR, as "
                                   "LTSA does", span))
                continue
            prog = self.program
            if name in prog.processes or name in prog.composites or name in prog.imports:
                hint = (f"'{name}' is a top-level process, not a local process of {self.pdef.name}: "
                        f"to run it as a sub-task write {name};NEXT where {name} ends in END, or "
                        "compose it with ||")
            else:
                hint = did_you_mean(name, [*self.local_names, *prog.processes])
            out.append(warning("undefined_state", f"{first} is not a local process of "
                               f"{self.pdef.name}{more}: taken to be ERROR, as LTSA does", span,
                               hint))
        return out


def _renumbered(moves: list[tuple[int, int, int]], targets: list[list[int]], order: list[int],
                number: list[int | None]) -> tuple[tuple[int, int, int], ...]:
    """The moves of the reached states renumbered, sorted and without duplicates: the LTS's
    transitions (what `sorted(set(...))` of the renumbered moves gives).

    `moves` is sorted, so a state's moves are adjacent (targets[s] holds as many as it has) and in
    action order; they are taken state by state in the new order (the states' slices chained in C),
    which is then sorted already unless a state has two moves on one action (their targets' new
    numbers may come in another order, or coincide): only then is the whole sorted.
    """
    first = list(accumulate(map(len, targets), initial=0))
    slices = map(slice, map(first.__getitem__, order), map(first.__getitem__, map((1).__add__, order)))
    out = [(number[s], a, number[d]) for s, a, d in chain.from_iterable(map(moves.__getitem__, slices))]
    if all(map(operator.lt, out, islice(out, 1, None))):
        return tuple(out)
    return tuple(sorted(set(out)))


def _first_spans(trans: list[tuple[int, int, int]], spans: list[Span | None],
                 number: list[int | None], n_transitions: int) -> dict[tuple[int, int, int], Span]:
    """Each renumbered transition's place in the text: the first place it was written (as LTSA's
    first transition), keyed in the order the transitions were made; unreached ones left out.

    When every move was reached, each is one transition and each has a place, that is the moves'
    keys zipped with their places (built in C)."""
    srcs = list(map(number.__getitem__, [s for s, _, _ in trans]))  # (None: not reached)
    keys = list(zip(srcs, [a for _, a, _ in trans], map(number.__getitem__, [d for _, _, d in trans])))
    # (a Span is always true, None is not: all() finds a missing place without calling Span.__eq__)
    if n_transitions == len(trans) and all(spans) and None not in srcs:
        return dict(zip(keys, spans))
    tspans: dict[tuple[int, int, int], Span] = {}
    for key, sp in zip(keys, spans):
        if sp is not None and key[0] is not None and key not in tspans:
            tspans[key] = sp
    return tspans


_NAME_LIMIT = 240  # longer prefix-state names keep their head and tail (no quadratic growth)


def _step_name(origin: str, action: str) -> str:
    """The name of the state after `action` from a state named `origin`: `P.a.b`, kept short."""
    name = f"{origin}.{action}"
    if len(name) <= _NAME_LIMIT:
        return name
    half = _NAME_LIMIT // 2 - 2
    return f"{name[:half]}...{name[-half:]}"


def parameter_values(pdef, args: tuple[Value, ...] | None, scope: Scope, span: Span) -> dict[str, Value]:
    """Parameter values: defaults, overridden by the actual arguments (arity checked)."""
    params = {}
    if args is not None and len(args) != len(pdef.params):
        fail(f"{pdef.name} takes {len(pdef.params)} argument(s), {len(args)} given", span,
             code="arity")
    for k, p in enumerate(pdef.params):
        params[p.name] = args[k] if args is not None else evaluate(p.default, scope.with_params(params))
    return params


def instance_name(name: str, args: tuple[Value, ...] | None) -> str:
    """LTSA's name for a compiled instance: `BIN(2)` when arguments were given."""
    if not args:
        return name
    return f"{name}({','.join(str(a) for a in args)})"


__all__ = ["SequentialCompiler", "parameter_values", "instance_name", "state_display_name"]
