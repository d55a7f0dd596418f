"""Runtime monitors compiled from `property` processes: watch a controller's actions, report violations.

A property's alphabet actions that its current state does not allow lead to ERROR (the property is
completed here whether or not the LTS already was); actions outside its alphabet are ignored. ERROR is
absorbing: the first violation is recorded, with the trace that led to it, and kept.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from ..model.lts import ERROR, LTS
from .runtime import Controller, TeamController
from .table import ControllerSpecError, controller_problems


@dataclass(frozen=True)
class MonitorViolation:
    """A property violated: the observed trace (offending action last), and where the property was."""

    property: str
    trace: tuple[str, ...]
    action: str
    state: str  # the property's state before the offending action
    robot: int | None = None

    def __str__(self) -> str:
        who = "" if self.robot is None else f" (robot {self.robot})"
        return "\n".join([f"Trace to property violation in {self.property}{who}:",
                          *(f"\t{a}" for a in self.trace)])


class SafetyViolation(RuntimeError):
    """Raised, when asked for, as soon as a monitored property is violated."""

    def __init__(self, violation: MonitorViolation) -> None:
        super().__init__(str(violation))
        self.violation = violation


def _property_table(lts: LTS) -> tuple[dict[str, int], list[list[int]]]:
    """Action index and completed next-state rows (ERROR for alphabet actions not allowed)."""
    problems = [d for d in controller_problems(lts) if d.code != "controller_error"]
    if problems:  # ERROR moves are what a property is for; nondeterminism and tau are not
        raise ControllerSpecError(problems)
    index = {a: i for i, a in enumerate(lts.alphabet)}
    rows = [[ERROR] * len(index) for _ in range(lts.n_states)]
    for s, a, d in lts.transitions:
        rows[s][a - 1] = d
    return index, rows


class Monitor:
    """One property watching one robot's actions.

    >>> from fsmlang.model.lts import lts_from_labelled
    >>> m = Monitor(lts_from_labelled("ONCE", ["S", "T"], [(0, "pick", 1), (1, "drop", 0)]))
    >>> m.observe("pick"), m.observe("wander"), m.observe("pick"), m.violation.trace
    (True, True, False, ('pick', 'wander', 'pick'))
    """

    def __init__(self, property_lts: LTS, raise_on_violation: bool = False,
                 history_limit: int = 10_000) -> None:
        self.lts = property_lts
        self.name = property_lts.name
        self._index, self._rows = _property_table(property_lts)
        self.raise_on_violation = raise_on_violation
        self._state = 0  # ERROR (-1) once violated, and then for ever
        self.trace: deque = deque(maxlen=history_limit)  # every action observed, oldest first
        self.violation: MonitorViolation | None = None

    @property
    def state(self) -> str:
        """The property's current state name ('ERROR' once violated)."""
        return self.lts.state_name(self._state)

    @property
    def ok(self) -> bool:
        """Whether no violation has been seen."""
        return self.violation is None

    def observe(self, action: str) -> bool:
        """Feed one action; False once the property is violated (SafetyViolation if asked to raise)."""
        if self._state == ERROR:
            return False
        self.trace.append(action)
        a = self._index.get(action)
        if a is None:  # outside the property's alphabet: not its business
            return True
        before, self._state = self._state, self._rows[self._state][a]
        if self._state != ERROR:
            return True
        self.violation = MonitorViolation(self.name, tuple(self.trace), action,
                                          self.lts.state_name(before))
        if self.raise_on_violation:
            raise SafetyViolation(self.violation)
        return False

    def _on_fire(self, action: str, source: str, target: str) -> None:
        self.observe(action)

    def attach(self, controller: Controller) -> Monitor:
        """Observe every action `controller` fires from now on; returns self."""
        controller.add_observer(self._on_fire)
        return self

    def detach(self, controller: Controller) -> None:
        """Stop observing `controller`."""
        controller.remove_observer(self._on_fire)

    def reset(self) -> None:
        """Back to the property's start state, violation and trace forgotten."""
        self._state, self.violation = 0, None
        self.trace.clear()


class TeamMonitor:
    """One property, one monitor state per robot of a TeamController, advanced with numpy look-ups."""

    def __init__(self, property_lts: LTS, team: TeamController,
                 raise_on_violation: bool = False) -> None:
        self.lts = property_lts
        self.name = property_lts.name
        index, rows = _property_table(property_lts)
        self.team = team
        self.raise_on_violation = raise_on_violation
        # table[m, k]: next monitor state after the team's releaser k; k outside the property's
        # alphabet leaves the monitor where it is; ERROR is -1
        table = np.repeat(np.arange(property_lts.n_states)[:, None], len(team.releasers), axis=1)
        for k, r in enumerate(team.releasers):
            if r in index:
                table[:, k] = [row[index[r]] for row in rows]
        self.table = table.astype(np.intp)
        self.states = np.zeros(team.n_robots, dtype=np.intp)
        self.violations: list[MonitorViolation] = []
        team.add_observer(self._on_move)

    @property
    def violated(self) -> np.ndarray:
        """Bool mask of the robots whose property is violated."""
        return self.states == ERROR

    def _on_move(self, actions: np.ndarray, previous: np.ndarray, states: np.ndarray) -> None:
        moved = np.flatnonzero((actions >= 0) & (self.states != ERROR))
        if not moved.size:
            return
        before = self.states[moved]
        after = self.table[before, actions[moved]]
        self.states[moved] = after
        for i, m in zip(moved[after == ERROR], before[after == ERROR]):
            i = int(i)
            self.violations.append(MonitorViolation(
                self.name, self.team.robot_trace(i), self.team.releasers[int(actions[i])],
                self.lts.state_name(int(m)), robot=i))
        if self.raise_on_violation and (after == ERROR).any():
            raise SafetyViolation(self.violations[-1])

    def detach(self) -> None:
        """Stop observing the team."""
        self.team.remove_observer(self._on_move)

    def reset(self) -> None:
        """All robots' monitors back to the start state, violations forgotten."""
        self.states[:] = 0
        self.violations.clear()
