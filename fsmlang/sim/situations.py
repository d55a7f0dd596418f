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

MAX_RELEASERS = 40  # a situation is packed into one int64: team | state (16 bits) | releasers
STATE_BITS = 16
BUFFERED = 1 << 20  # situation codes held before they are folded into counts


@dataclass(frozen=True)
class Situations:
    """Visited situations of one team: row i is state `states[i]` with releasers `valuations[i]`
    (columns `releasers`), met `weights[i]` robot-steps."""

    states: tuple[str, ...]
    valuations: np.ndarray  # (m, k) bool
    releasers: tuple[str, ...]
    weights: np.ndarray  # (m,) robot-steps


class SituationLog:
    """Robot-step counts of (team, state, releaser valuation), filled by TaskSim.step.

    A step only packs each robot's situation into an int64 code and buffers it (cheap beside the
    step); codes are counted when BUFFERED have gathered and when the counts are read.
    """

    def __init__(self, team_of_robot: Sequence[str]) -> None:
        self.teams = tuple(dict.fromkeys(team_of_robot))
        self._team = np.array([self.teams.index(t) for t in team_of_robot], dtype=np.int64)
        self.releasers: tuple[str, ...] | None = None  # fixed at the first record (sorted names)
        self._state_names: list[tuple[str, ...]] = []  # per group, its controller's states
        self._buffer: list[list[np.ndarray]] = []  # per group, codes not yet counted
        self._buffered = 0
        self._counts: list[dict[int, int]] = []  # per group, code -> robot-steps

    def record(self, groups: Sequence, releasers: Mapping[str, np.ndarray]) -> None:
        """Buffer each group's robots' (team, current state, releaser valuation) of this step."""
        if self.releasers is None:
            names = tuple(sorted(releasers))
            if len(names) > MAX_RELEASERS:
                raise ValueError(f"a situation log packs at most {MAX_RELEASERS} releasers, "
                                 f"got {len(names)}")
            self.releasers = names
            self._state_names = [tuple(g.controller.state_names) for g in groups]
            self._buffer = [[] for _ in groups]
            self._counts = [{} for _ in groups]
            k = len(names)
            self._team_bits = self._team << (k + STATE_BITS)
            self._bits = np.left_shift(1, np.arange(k, dtype=np.int64))
        k = len(self.releasers)
        truth = np.stack([releasers[name] for name in self.releasers], axis=1)  # (n, k) bool
        code = truth.view(np.uint8) @ self._bits  # one small matrix product packs the bits
        code |= self._team_bits
        for gi, g in enumerate(groups):
            states = g.controller.states.astype(np.int64) << k
            self._buffer[gi].append(states | code[g.rows] if len(g.rows) != len(code) or not
                                    g.covers_all else states | code)
            self._buffered += len(g.rows)
        if self._buffered >= BUFFERED:
            self._fold()

    def _fold(self) -> None:
        """Count the buffered codes."""
        for gi, parts in enumerate(self._buffer):
            if not parts:
                continue
            found, counts = np.unique(np.concatenate(parts), return_counts=True)
            into = self._counts[gi]
            for c, m in zip(found.tolist(), counts.tolist()):
                into[c] = into.get(c, 0) + m
            parts.clear()
        self._buffered = 0

    def of_team(self, team: str) -> Situations:
        """The situations the robots of `team` met, with how often."""
        self._fold()
        t = self.teams.index(team)
        names = self.releasers or ()
        k = len(names)
        merged: dict[tuple[str, int], int] = {}
        for states, counts in zip(self._state_names, self._counts):
            for c, m in counts.items():
                if c >> (k + STATE_BITS) != t:
                    continue
                key = (states[(c >> k) & ((1 << STATE_BITS) - 1)], c & ((1 << k) - 1))
                merged[key] = merged.get(key, 0) + m
        items = sorted(merged.items())
        codes = np.array([c for (_, c), _ in items], dtype=np.int64)
        vals = ((codes[:, None] >> np.arange(k, dtype=np.int64)) & 1).astype(bool)
        return Situations(tuple(s for (s, _), _ in items), vals.reshape(len(items), k), names,
                          np.array([m for _, m in items], dtype=float))
