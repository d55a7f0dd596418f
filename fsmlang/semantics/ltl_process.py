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
(every continuation violates) is ERROR. The alphabet is the formula's actions and its fluents'.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..model.lts import ERROR, LTS, TAU
from ..syntax import ast as A
from .scope import Scope, Value, fail, set_values

if TYPE_CHECKING:
    from .program import Program

_SINK = (-1, -1)  # the run was rejected by the automaton: nothing it sees can violate the formula


def formula_process(program: Program, adef: A.AssertDef, params: dict[str, Value],
                    name: str) -> LTS:
    """The process of a `constraint` (no ERROR) or an `ltl_property` (a property with ERROR)."""
    from ..model import minimise
    from ..model.buchi import buchi_automaton
    from ..model.formulas import Not, atoms_of
    from ..model.ops import reachable_part
    from .temporal import Lowering, fluents

    scope = Scope(program.globals, params, {})
    formula = Lowering(program).formula(adef.formula, scope)
    ba = buchi_automaton(Not(formula))
    if not ba.is_safety:
        fail(f"the {adef.kind} {adef.name} is not a safety formula: LTSA builds a process only "
             "from a formula whose violations are finite traces", adef.name_span or adef.span,
             code="ltl_not_safety")
    flu = fluents(program)
    atoms = atoms_of(formula)
    used_fluents = sorted(a for a in atoms if a in flu)
    alphabet: dict[str, None] = {}
    for a in sorted(atoms - set(used_fluents)):
        alphabet.setdefault(a, None)
    for f in used_fluents:
        for a in sorted(flu[f].initiating | flu[f].terminating):
            alphabet.setdefault(a, None)
    if adef.alpha is not None:
        for a in set_values(adef.alpha, scope):
            alphabet.setdefault(a, None)
    actions = list(alphabet)

    bit = {f: i for i, f in enumerate(used_fluents)}
    pos = [frozenset(ba.positive[q]) for q in range(ba.n_states)]
    neg = [frozenset(ba.negative[q]) for q in range(ba.n_states)]

    def step(pair: tuple[int, int], action: str) -> frozenset | None:
        """The pairs one run moves to on `action` (None: a certain violation)."""
        if pair == _SINK:
            return frozenset({_SINK})
        bits, q = pair
        for f in used_fluents:
            if action in flu[f].initiating:
                bits |= 1 << bit[f]
            elif action in flu[f].terminating:
                bits &= ~(1 << bit[f])
        true = {f for f in used_fluents if bits >> bit[f] & 1} | {action}
        out = set()
        for r in ba.successors[q]:
            if pos[r] <= true and not (neg[r] & true):
                if r in ba.doomed:
                    return None
                out.add((bits, r))
        return frozenset(out or {_SINK})

    start_bits = sum(1 << bit[f] for f in used_fluents if flu[f].initially)
    subsets = [frozenset({(start_bits, 0)})]
    index = {subsets[0]: 0}
    transitions: set[tuple[int, int, int]] = set()
    i = 0
    while i < len(subsets):  # breadth first, subsets numbered as found
        for k, action in enumerate(actions, start=1):
            target: set = set()
            for pair in subsets[i]:
                moved = step(pair, action)
                if moved is None:
                    target = None
                    break
                target |= moved
            if target is None:
                transitions.add((i, k, ERROR))
                continue
            key = frozenset(target)
            if key not in index:
                index[key] = len(subsets)
                subsets.append(key)
            transitions.add((i, k, index[key]))
        i += 1
    raw = LTS(name, tuple(str(j) for j in range(len(subsets))), (TAU, *actions),
              tuple(sorted(transitions)), span=adef.name_span, is_property=True)
    lts = reachable_part(minimise.strong(raw))
    lts = LTS(name, tuple(str(j) for j in range(lts.n_states)), lts.actions, lts.transitions,
              span=adef.name_span, is_property=True)
    if adef.kind == "constraint":  # LTSA's unMakeProperty: the moves to ERROR are dropped
        lts = LTS(name, lts.state_names, lts.actions,
                  tuple(t for t in lts.transitions if t[2] != ERROR), span=adef.name_span)
    return lts
