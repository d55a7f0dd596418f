"""What the PettingZoo and Gymnasium environments share: one task world seen and driven robot by robot.

Each step is the simulator's own, split in two (TaskSim.sense, TaskSim.act): an observation is what
the last sense() gave, and an action takes over part of the act() that follows:

* `action="state"`: the robot's next FSM state, Discrete over the task's states, masked to those
  the assemblage enables now (its current state, and the target of every transition whose releaser
  perception makes true); a masked-out choice leaves the robot to its spec;
* `action="velocity"`: a desired velocity (Box, [m/s], clipped to v_max) steering the robot in place
  of its behaviour, while the spec still runs its states (the gripper, the kicks).

Observations per robot (a Dict): `releasers` (MultiBinary, the task's releasers in name order),
`state` (Discrete), `pose` (x [m], y [m], heading [rad]), `velocity` [m/s], `senses` (each target
the task's behaviours aim at, relative to the robot [m]: foraging's nearest visible attractors and
bins, soccer's ball and the points it steers to, formation's slot) and, with `action="state"`,
`action_mask`.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ...diagnostics import UsageError
from ..env import check_count, make_task
from ..schemas import STEER_TIME
from ..tasks.registry import get_task
from .rewards import Rewards

ACTIONS = ("state", "velocity")


def _wrap(angle: np.ndarray) -> np.ndarray:
    """Angles into [-pi, pi]."""
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


class TeamCore:
    """A task world with per-robot observations, actions and rewards (no gymnasium objects)."""

    def __init__(self, task: str, action: str = "state", max_steps: int | None = None, **params) -> None:
        if action not in ACTIONS:
            raise UsageError(f"action must be one of {', '.join(ACTIONS)}, got {action!r}")
        self.task, self.action, self.params = get_task(task).name, action, params
        self.max_steps = get_task(task).steps if max_steps is None else check_count("max_steps", max_steps)
        self.build(0)
        sim = self.sim
        self.n = sim.n
        self.state_names = tuple(dict.fromkeys(s for g in sim.groups for s in g.controller.state_names))
        self.releaser_names = tuple(sorted(self.sensed.releasers))
        self.target_names = tuple(sorted(self.sensed.pc.targets))
        a = sim.arena
        self.low = np.array([a.x_min, a.y_min, -np.pi], np.float32)
        self.high = np.array([a.x_max, a.y_max, np.pi], np.float32)
        self.reach = float(np.hypot(a.x_max - a.x_min, a.y_max - a.y_min))  # any relative position
        self.v_max = float(sim.robot.v_max)
        # per group: global state index of each of its states, and back (-1: not its state)
        self._global = [np.array([self.state_names.index(s) for s in g.controller.state_names])
                        for g in sim.groups]
        self._local = []
        for glob in self._global:
            local = np.full(len(self.state_names), -1, dtype=np.intp)
            local[glob] = np.arange(len(glob))
            self._local.append(local)

    def build(self, seed: int) -> None:
        """A fresh world from `seed`, sensed once (its first observation)."""
        self.sim = make_task(self.task, seed=seed, **self.params)
        self.sensed = self.sim.sense()
        self.rewards = Rewards(self.sim)

    # ---- observations ---------------------------------------------------------------------------
    def masks(self) -> np.ndarray:
        """(n, states) int8: the next states the assemblage enables for each robot now."""
        out = np.zeros((self.n, len(self.state_names)), dtype=np.int8)
        rel = self.sensed.releasers
        for g, glob in zip(self.sim.groups, self._global):
            ctl = g.controller
            truth = np.stack([np.asarray(rel[r], bool)[g.rows] for r in ctl.releasers], axis=1)
            nxt = ctl.next_table.take(ctl.states, axis=0)  # (rows, releasers): next state or < 0
            live = truth & (nxt >= 0)
            for k, r in enumerate(g.rows):
                out[r, glob[ctl.states[k]]] = 1  # staying is always allowed
                out[r, glob[nxt[k, live[k]]]] = 1
        return out

    def observations(self) -> list[dict[str, np.ndarray]]:
        """Every robot's observation of the last sense()."""
        sim, rel = self.sim, self.sensed.releasers
        truth = np.stack([np.asarray(rel[r], bool) for r in self.releaser_names], axis=1).astype(np.int8)
        states = np.zeros(self.n, dtype=np.int64)
        for g, glob in zip(sim.groups, self._global):
            states[g.rows] = glob[g.controller.states]
        heading = sim.heading.copy()
        if sim.options.kinematics == "holonomic":  # a holonomic disc faces the way it moves
            moving = np.einsum("ij,ij->i", sim.vel, sim.vel) > 1e-10
            heading[moving] = np.arctan2(sim.vel[moving, 1], sim.vel[moving, 0])
        pose = np.clip(np.column_stack([sim.pos, _wrap(heading)]), self.low, self.high).astype(np.float32)
        vel = np.clip(sim.vel, -2 * self.v_max, 2 * self.v_max).astype(np.float32)
        targets = self.sensed.pc.targets
        rel_pos = np.stack([np.broadcast_to(targets[t], sim.pos.shape) - sim.pos
                            for t in self.target_names], axis=1)
        senses = np.clip(rel_pos, -self.reach, self.reach).astype(np.float32)
        masks = self.masks() if self.action == "state" else None
        out = []
        for r in range(self.n):
            obs = {"releasers": truth[r], "state": states[r], "pose": pose[r], "velocity": vel[r],
                   "senses": senses[r]}
            if masks is not None:
                obs["action_mask"] = masks[r]
            out.append(obs)
        return out

    # ---- a step ---------------------------------------------------------------------------------
    def advance(self, actions: Mapping[int, object]) -> np.ndarray:
        """Act with `actions` (robot -> action; robots left out follow their specs), sense again;
        the (n,) rewards of the step."""
        choose = steer = None
        if self.action == "state":
            masks = self.masks()
            wanted = {r: int(a) for r, a in actions.items()}

            def choose(g):
                k = self.sim.groups.index(g)
                chosen = np.full(len(g.rows), -1, dtype=np.intp)
                for i, r in enumerate(g.rows):
                    a = wanted.get(int(r))
                    if a is not None and 0 <= a < masks.shape[1] and masks[r, a]:
                        chosen[i] = self._local[k][a]
                return chosen
        else:
            wanted_v = {r: np.asarray(a, float).reshape(2) for r, a in actions.items()}

            def steer(acc):
                for r, v in wanted_v.items():
                    speed = float(np.hypot(*v))
                    if speed > self.v_max:
                        v = v * (self.v_max / speed)
                    acc[r] = (v - self.sim.vel[r]) / STEER_TIME

        self.sim.act(self.sensed, choose=choose, steer=steer)
        self.sensed = self.sim.sense()
        return self.rewards.step()

    def terminated(self) -> bool:
        """The task is over."""
        return self.rewards.terminated()

    def truncated(self) -> bool:
        """The episode ran out of steps."""
        return self.sim.step_count >= self.max_steps

    def render(self) -> np.ndarray:
        """The scene now as an RGB array (H, W, 3), through the simulator's renderer."""
        from ..render import scene_image, snapshot

        return scene_image(self.sim, snapshot(self.sim))
