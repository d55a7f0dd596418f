"""Gymnasium single-agent environments: one learning robot, its teammates driven by their compiled
specs (fsmlang/Foraging-v0, fsmlang/Soccer-v0, fsmlang/Formation-v0; see core.py)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from ...diagnostics import UsageError
from .core import TeamCore
from .spaces import action_space, observation_space

ENV_IDS = {"foraging": "fsmlang/Foraging-v0", "soccer": "fsmlang/Soccer-v0",
           "formation": "fsmlang/Formation-v0"}


class TaskEnv(gym.Env):
    """Robot `learner` of a task world as a Gymnasium environment; its own reward (core.Rewards)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, task: str, learner: int = 0, render_mode: str | None = None, **params) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.core = TeamCore(task, **params)
        if isinstance(learner, bool) or not isinstance(learner, (int, np.integer)) \
                or not 0 <= learner < self.core.n:
            raise UsageError(f"learner must be a robot index in 0..{self.core.n - 1}, got {learner!r}")
        self.learner = int(learner)
        self.observation_space = observation_space(self.core)
        self.action_space = action_space(self.core)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """A new world, seeded from the env's np_random (itself seeded by `seed`)."""
        super().reset(seed=seed)
        self.core.build(int(self.np_random.integers(2**31)))
        return self.core.observations()[self.learner], {}

    def step(self, action):
        """One simulator step: the learner acts, every other robot follows its spec."""
        rewards = self.core.advance({self.learner: action})
        obs = self.core.observations()[self.learner]
        return obs, float(rewards[self.learner]), self.core.terminated(), self.core.truncated(), {}

    def render(self):
        """The scene as an RGB array (render_mode "rgb_array"), else None."""
        return self.core.render() if self.render_mode == "rgb_array" else None


def register_envs() -> None:
    """Register the three environments with Gymnasium (once; importing fsmlang.sim.envs does it)."""
    for task, env_id in ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point="fsmlang.sim.envs.single:TaskEnv",
                         kwargs={"task": task})
