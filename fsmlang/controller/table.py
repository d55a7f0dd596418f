"""The controller table of a deterministic LTS: (state, releaser) -> next state, or a refusal with reasons.

Every controller fsmlang builds (runtime, team, generated module, JSON, C) is read off this one table,
so they agree by construction on which specs compile and what each move does.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..diagnostics import ControllerSpecError, Diagnostic, Span, error
from ..model.lts import ERROR, LTS

NOT_ENABLED = -2  # table entry for an action the state does not offer (ERROR stays -1 in the LTS)


@dataclass(frozen=True)
class ControllerTable:
    """A total next-state table over the visible alphabet.

    Invariants: `next_state[s][a]` is a state index in 0..n-1 or NOT_ENABLED; `releasers` is the LTS's
    visible alphabet in action-index (spec) order; state 0 is the start state.
    """

    name: str
    state_names: tuple[str, ...]
    releasers: tuple[str, ...]
    next_state: tuple[tuple[int, ...], ...]
    end_states: frozenset[int] = frozenset()

    @property
    def n_states(self) -> int:
        """Number of states."""
        return len(self.state_names)

    def moves(self, state: int) -> tuple[tuple[int, int], ...]:
        """(releaser index, next state) pairs offered in `state`, in spec order."""
        return tuple((a, d) for a, d in enumerate(self.next_state[state]) if d != NOT_ENABLED)


def _where(lts: LTS, transition: tuple[int, int, int]) -> Span:
    """The best known position of a transition: its prefix, else its state, else the process."""
    if lts.transition_spans and transition in lts.transition_spans:
        return lts.transition_spans[transition]
    if lts.state_spans and lts.state_spans[transition[0]] is not None:
        return lts.state_spans[transition[0]]
    return lts.span or Span.unknown()


def _names(names: list[str]) -> str:
    """'X', 'X and Y', 'X, Y and Z'."""
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def controller_problems(lts: LTS) -> list[Diagnostic]:
    """Why `lts` cannot be a controller: one diagnostic per nondeterministic choice, tau or ERROR move."""
    problems: list[Diagnostic] = []
    by_choice: dict[tuple[int, int], list[tuple[int, int, int]]] = {}
    for t in lts.transitions:  # sorted (src, action, dst): a choice's targets are adjacent
        by_choice.setdefault((t[0], t[1]), []).append(t)
    for (s, a), ts in by_choice.items():
        state, action = lts.state_name(s), lts.actions[a]
        if a == 0:
            targets = _names([lts.state_name(d) for _, _, d in ts])
            problems.append(error(
                "controller_tau",
                f"state {state} has an internal (tau) transition to {targets}; "
                "a controller moves only on releasers",
                _where(lts, ts[0]),
                "remove the hiding of that action, or minimise the process first"))
            continue
        if len(ts) > 1:
            count = "two" if len(ts) == 2 else str(len(ts))
            targets = _names([f"to {lts.state_name(d)}" for _, _, d in ts])
            problems.append(error(
                "nondeterminism",
                f"state {state} has {count} transitions on {action}: {targets}",
                _where(lts, ts[1]),
                "rename one of the actions, or declare the process 'deterministic'"))
        for t in ts:
            if t[2] == ERROR:
                problems.append(error(
                    "controller_error",
                    f"state {state} reaches ERROR on {action}; a controller must never enter ERROR",
                    _where(lts, t),
                    "keep ERROR in properties and run them as monitors (fsmlang.controller.Monitor)"))
    return problems


def controller_table(lts: LTS) -> ControllerTable:
    """The next-state table of `lts`, or ControllerSpecError listing every reason it is not one."""
    problems = controller_problems(lts)
    if problems:
        raise ControllerSpecError(problems)
    n_rel = len(lts.alphabet)
    rows = [[NOT_ENABLED] * n_rel for _ in range(lts.n_states)]
    for s, a, d in lts.transitions:  # a >= 1 here: tau was refused above
        rows[s][a - 1] = d
    return ControllerTable(lts.name, lts.state_names, lts.alphabet,
                           tuple(tuple(r) for r in rows), frozenset(lts.end_states))
