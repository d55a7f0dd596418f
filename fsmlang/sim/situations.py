"""The situations a run's robots meet: how often each (team, FSM state, releaser valuation) occurs.

Balch's behavioural difference compares what two controllers would do in a situation; weighting the
situations by how often the robots of a team actually meet them (instead of every releaser
combination alike, ones perception never produces included) makes the social entropy measure the
differences that show in the task. TaskSim.step records into a SituationLog when one is attached
(`sim.situations = SituationLog(sim.teams_of_robots())`), at the start of each step: the state a
robot is in and the releasers perception gave it, before the controller moves.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

MAX_RELEASERS = 62  # a valuation is packed into one int64 code


@dataclass(frozen=True)
class Situations:
    """Visited situations of one team: row i is state `states[i]` with releasers `valuations[i]`
    (columns `releasers`), met `weights[i]` robot-steps."""

    states: tuple[str, ...]
    valuations: np.ndarray  # (m, k) bool
    releasers: tuple[str, ...]
    weights: np.ndarray  # (m,) robot-steps


class SituationLog:
    """Robot-step counts of (team, state, releaser valuation), filled by TaskSim.step."""

    def __init__(self, team_of_robot: Sequence[str]) -> None:
        self.teams = tuple(dict.fromkeys(team_of_robot))
        self._team = np.array([self.teams.index(t) for t in team_of_robot], dtype=np.int64)
        self.releasers: tuple[str, ...] | None = None  # fixed at the first record (sorted names)
        self._bits: np.ndarray | None = None
        self.counts: dict[tuple[int, str, int], int] = {}  # (team index, state, code) -> robot-steps

    def record(self, groups: Sequence, releasers: Mapping[str, np.ndarray]) -> None:
        """Count each group's robots' (team, current state, releaser valuation) of this step."""
        if self.releasers is None:
            self.releasers = tuple(sorted(releasers))[:MAX_RELEASERS]
            self._bits = np.left_shift(1, np.arange(len(self.releasers), dtype=np.int64))
        for g in groups:
            rows = g.rows
            truth = np.stack([np.asarray(releasers[r], bool)[rows] for r in self.releasers], axis=1)
            code = truth.astype(np.int64) @ self._bits
            keys = np.stack([self._team[rows], g.controller.states.astype(np.int64), code])
            found, counts = np.unique(keys, axis=1, return_counts=True)
            names = g.controller.state_names
            for (team, state, c), k in zip(found.T.tolist(), counts.tolist()):
                key = (team, names[state], c)
                self.counts[key] = self.counts.get(key, 0) + k

    def of_team(self, team: str) -> Situations:
        """The situations the robots of `team` met, with how often."""
        t = self.teams.index(team)
        items = sorted((s, c, k) for (tt, s, c), k in self.counts.items() if tt == t)
        names = self.releasers or ()
        codes = np.array([c for _, c, _ in items], dtype=np.int64)
        vals = ((codes[:, None] >> np.arange(len(names), dtype=np.int64)) & 1).astype(bool)
        return Situations(tuple(s for s, _, _ in items), vals.reshape(len(items), len(names)),
                          names, np.array([k for _, _, k in items], dtype=float))
