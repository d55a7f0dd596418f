"""The PettingZoo ParallelEnv of a task: one agent per robot (see core.py for what each sees and does)."""

from __future__ import annotations

import numpy as np
from pettingzoo import ParallelEnv

from .core import TeamCore
from .spaces import action_space, observation_space


class TaskParallelEnv(ParallelEnv):
    """Every robot of a task world an agent `robot_i`; rewards per robot (core.Rewards)."""

    metadata = {"render_modes": ["rgb_array"], "name": "fsmlang_v0"}

    def __init__(self, task: str, render_mode: str | None = None, **params) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.core = TeamCore(task, **params)
        self.possible_agents = [f"robot_{i}" for i in range(self.core.n)]
        self.agents = list(self.possible_agents)
        self._obs_space = observation_space(self.core)
        self._act_space = action_space(self.core)
        self._rng = np.random.default_rng()
        self.metadata = {**self.metadata, "name": f"fsmlang_{self.core.task}_v0"}

    def observation_space(self, agent: str):
        """The same Dict space for every robot."""
        return self._obs_space

    def action_space(self, agent: str):
        """The same action space for every robot."""
        return self._act_space

    def _observe(self) -> dict:
        return dict(zip(self.agents, self.core.observations()))

    def reset(self, seed: int | None = None, options: dict | None = None):
        """A new world (seeded by `seed`, else by the env's own stream); (observations, infos)."""
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        world_seed = int(seed) if seed is not None else int(self._rng.integers(2**31))
        self.core.build(world_seed)
        self.agents = list(self.possible_agents)
        return self._observe(), {a: {} for a in self.agents}

    def step(self, actions: dict):
        """One simulator step with the agents' actions; PettingZoo's five dicts."""
        index = {a: i for i, a in enumerate(self.possible_agents)}
        rewards = self.core.advance({index[a]: act for a, act in actions.items() if a in index})
        terminated, truncated = self.core.terminated(), self.core.truncated()
        obs = self._observe()
        agents = self.agents
        out = (obs, {a: float(rewards[index[a]]) for a in agents},
               {a: terminated for a in agents}, {a: truncated for a in agents}, {a: {} for a in agents})
        if terminated or truncated:
            self.agents = []
        return out

    def render(self):
        """The scene as an RGB array (render_mode "rgb_array"), else None."""
        return self.core.render() if self.render_mode == "rgb_array" else None

    def close(self) -> None:
        """Nothing to release."""
