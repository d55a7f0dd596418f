"""Per-robot rewards and the end of an episode for each task (the learning interfaces' task rules).

Foraging: the attractors a robot delivered this step (the episode ends when none is left to
deliver). Soccer: +1 for every goal of the robot's team this step, -1 for every goal against it.
Formation: minus the robot's distance to its slot [m] after the step (the episode ends when the unit
reaches the goal). Numbers only: no gymnasium here.
"""

from __future__ import annotations

import numpy as np


class Rewards:
    """Reward per robot for the last step, from the change of the task's own counters."""

    def __init__(self, sim) -> None:
        self.sim = sim
        self._last = self._counters()

    def _counters(self) -> np.ndarray:
        """The per-robot running totals the rewards are the change of (formation: none)."""
        sim = self.sim
        if sim.name == "foraging":
            return sim.delivered_by.astype(float)
        if sim.name == "soccer":
            own = np.asarray(sim.goals, float)[sim.team]
            against = np.asarray(sim.goals, float)[1 - sim.team]
            return own - against
        return np.zeros(sim.n)

    def step(self) -> np.ndarray:
        """(n,) rewards of the step just taken."""
        now = self._counters()
        gain = now - self._last
        self._last = now
        if self.sim.name == "formation":
            return -np.asarray(self.sim.errors, float)
        return gain

    def terminated(self) -> bool:
        """Whether the task is over (not merely out of time)."""
        sim = self.sim
        if sim.name == "foraging":
            return not any((status == 0).any() or (status == 1).any()
                           for status in sim.attractor_status.values())
        if sim.name == "formation":
            return sim.goal_at is not None
        return False  # soccer: a match ends by its clock (truncation)
