"""`constraint` and `ltl_property`: an LTL safety formula turned into a process, as LTSA does it.

LTSA builds the Büchi automaton of the negated formula, composes it with the fluents' processes,
hides them, determinises and minimises it, and turns a safety formula into a property: a move
that makes a violation certain goes to ERROR. An `ltl_property` is that property process (it can be
composed like `property P`); a `constraint` is the same process without its moves to ERROR, so
composing it restricts a system to the behaviours that satisfy the formula.

Here the automaton is fsmlang.model.buchi's (the one `assert` uses), read with the same
semantics as fsmlang.analysis.ltl: the formula is read on the states after each action, fluents
change on their initiating and terminating actions. The subset construction runs over
(fluent values, automaton state) pairs; a run the automaton cannot continue can no longer lead to
a violation (it stays in the accepting-nothing sink), and a subset with a run in a doomed state
(every continuation violates) is ERROR. The alphabet is the formula's actions and its fluents', then
the definition's alphabet extension if it has one.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from ..model.lts import ERROR, LTS, TAU
from ..syntax import nodes as A
from .scope import Scope, Value, fail, set_values

if TYPE_CHECKING:
    from .program import Program

_SINK = (-1, -1)  # the run was rejected by the automaton: nothing it sees can violate the formula


def formula_process(program: Program, adef: A.AssertDef, params: dict[str, Value],
                    name: str) -> LTS:
    """The process of a `constraint` (no ERROR) or an `ltl_property` (a property with ERROR)."""
    from ..model.formulas import atoms_of
    from .temporal import fluents

    scope = Scope(program.globals, params, {})
    formula, ba = _safety_automaton(program, adef, scope)
    flu = fluents(program)
    atoms = atoms_of(formula)
    used_fluents = sorted(a for a in atoms if a in flu)
    actions = _alphabet(atoms, used_fluents, flu, adef, scope)
    step = _run_step(ba, [flu[f] for f in used_fluents])
    start_bits = sum(1 << i for i, f in enumerate(used_fluents) if flu[f].initially)
    n_subsets, transitions = _subset_transitions(frozenset({(start_bits, 0)}), actions, step)
    return _formula_lts(name, adef, n_subsets, actions, transitions)


def _safety_automaton(program: Program, adef: A.AssertDef, scope: Scope):
    """The lowered formula and the Büchi automaton of its negation; refused unless it is safety."""
    from ..model.buchi import buchi_automaton
    from ..model.formulas import Not
    from .temporal import Lowering

    formula = Lowering(program).formula(adef.formula, scope)
    ba = buchi_automaton(Not(formula))
    if not ba.is_safety:
        fail(f"the {adef.kind} {adef.name} is not a safety formula: LTSA builds a process only "
             "from a formula whose violations are finite traces", adef.name_span or adef.span,
             code="ltl_not_safety")
    return formula, ba


def _alphabet(atoms: set[str], used_fluents: list[str], flu: dict, adef: A.AssertDef,
              scope: Scope) -> list[str]:
    """The process's actions in order: the formula's actions, its fluents' initiating and terminating
    actions, then the definition's own alphabet extension (each action once, first place kept)."""
    alphabet: dict[str, None] = {}
    for a in sorted(atoms - set(used_fluents)):
        alphabet.setdefault(a, None)
    for f in used_fluents:
        for a in sorted(flu[f].initiating | flu[f].terminating):
            alphabet.setdefault(a, None)
    if adef.alpha is not None:
        for a in set_values(adef.alpha, scope):
            alphabet.setdefault(a, None)
    return list(alphabet)


def _run_step(ba, used: list) -> Callable[[tuple[int, int], str], frozenset | None]:
    """The move of one automaton run on an action: a run is (fluent bits, automaton state), bit i
    the value of the fluent `used[i]`, or _SINK once the automaton has rejected it."""
    pos = [frozenset(ba.positive[q]) for q in range(ba.n_states)]
    neg = [frozenset(ba.negative[q]) for q in range(ba.n_states)]

    def step(pair: tuple[int, int], action: str) -> frozenset | None:
        """The pairs one run moves to on `action` (None: a certain violation)."""
        if pair == _SINK:
            return frozenset({_SINK})
        bits, q = pair
        for i, fluent in enumerate(used):
            if action in fluent.initiating:
                bits |= 1 << i
            elif action in fluent.terminating:
                bits &= ~(1 << i)
        true = {fluent.name for i, fluent in enumerate(used) if bits >> i & 1} | {action}
        out = set()
        for r in ba.successors[q]:
            if pos[r] <= true and not (neg[r] & true):
                if r in ba.doomed:
                    return None
                out.add((bits, r))
        return frozenset(out or {_SINK})

    return step


def _subset_transitions(start: frozenset, actions: list[str],
                        step: Callable[[tuple[int, int], str], frozenset | None],
                        ) -> tuple[int, set[tuple[int, int, int]]]:
    """The subset construction from `start`: the number of subsets and the transitions between them
    (action k is actions[k - 1]; a subset with a run that violates on the action goes to ERROR)."""
    subsets = [start]
    index = {start: 0}
    transitions: set[tuple[int, int, int]] = set()
    i = 0
    while i < len(subsets):  # breadth first, subsets numbered as found
        for k, action in enumerate(actions, start=1):
            target = _subset_after(subsets[i], action, step)
            if target is None:
                transitions.add((i, k, ERROR))
                continue
            if target not in index:
                index[target] = len(subsets)
                subsets.append(target)
            transitions.add((i, k, index[target]))
        i += 1
    return len(subsets), transitions


def _subset_after(subset: frozenset, action: str, step) -> frozenset | None:
    """The runs of `subset` after `action` (None: one of them violates, which makes it certain)."""
    target: set = set()
    for pair in subset:
        moved = step(pair, action)
        if moved is None:
            return None
        target |= moved
    return frozenset(target)


def _formula_lts(name: str, adef: A.AssertDef, n_subsets: int, actions: list[str],
                 transitions: set[tuple[int, int, int]]) -> LTS:
    """The minimised process of the subset construction: a property, or for a `constraint` the same
    process without its moves to ERROR."""
    from ..model import minimise
    from ..model.ops import reachable_part

    raw = LTS(name, tuple(str(j) for j in range(n_subsets)), (TAU, *actions),
              tuple(sorted(transitions)), span=adef.name_span, is_property=True)
    lts = reachable_part(minimise.strong(raw))
    lts = LTS(name, tuple(str(j) for j in range(lts.n_states)), lts.actions, lts.transitions,
              span=adef.name_span, is_property=True)
    if adef.kind == "constraint":  # LTSA's unMakeProperty: the moves to ERROR are dropped
        lts = LTS(name, lts.state_names, lts.actions,
                  tuple(t for t in lts.transitions if t[2] != ERROR), span=adef.name_span)
    return lts
