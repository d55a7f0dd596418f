"""A gym-like front to the three tasks: make_task() builds one from checked arguments; SimEnv steps it
(for learning, fsmlang.sim.envs has PettingZoo and Gymnasium environments).

    env = SimEnv("formation", seed=1)
    obs = env.reset(); obs, reward, done, info = env.step()
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..diagnostics import UsageError
from ..model.lts import LTS
from .tasks.base import TaskSim, load_spec
from .tasks.registry import check_task, get_task

__all__ = ["SimEnv", "check_count", "check_task", "make_task"]



def check_count(name: str, value, minimum: int = 1) -> int:
    """`value` as an int >= minimum, or UsageError naming the parameter."""
    if isinstance(value, bool) or value is None:
        raise UsageError(f"{name} must be an integer >= {minimum}, got {value!r}")
    if isinstance(value, float) and (math.isnan(value) or math.isinf(value)
                                     or value != int(value)):
        raise UsageError(f"{name} must be an integer >= {minimum}, got {value!r}")
    try:
        number = int(value)
    except (TypeError, ValueError):
        raise UsageError(f"{name} must be an integer >= {minimum}, got {value!r}") from None
    if number < minimum:
        raise UsageError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return number


def _soccer_team(specs: Sequence[LTS]) -> list[tuple[LTS, int]] | None:
    """The command line's soccer specs as one side's roles: a spec with DEFEND keeps goal, the
    other plays the field; a missing one is the paper's (read from its spec file)."""
    from .tasks.soccer import paper_team

    if not specs:
        return None
    if len(specs) > 2:
        raise UsageError("soccer takes at most two specs (forward and goal keeper)")
    keepers = [s for s in specs if "DEFEND" in s.state_names]
    fields = [s for s in specs if "DEFEND" not in s.state_names]
    if len(keepers) > 1 or len(fields) > 1:
        raise UsageError("soccer takes one field player spec and one goal keeper spec (the one "
                         "with a DEFEND state)")
    paper = paper_team()
    keeper = keepers[0] if keepers else paper[0]
    field = fields[0] if fields else paper[1]
    return [(keeper, 1), (field, len(paper) - 1)]


def make_task(task: str, spec: str | Path | LTS | Sequence | None = None, robots: int | None = None,
              seed: int = 0, shape: str | None = None, reference: str | None = None,
              team: Sequence[tuple[LTS, int]] | None = None, **params) -> TaskSim:
    """A ready-to-step task world from checked arguments (see run_simulation).

    `spec`: one spec (file or LTS) every robot runs (soccer: up to two, field player and keeper);
    `team`: [(LTS, count)] for a mixed team instead; `params`: the task's registry parameters.
    """
    info = get_task(task)
    seed = check_count("seed", seed, 0)
    n = info.robots if robots is None else check_count("robots", robots)
    if info.fixed_robots is not None and n != info.fixed_robots:
        raise UsageError(f"{task} is played by two teams of five: robots must be "
                         f"{info.fixed_robots}, got {n}")
    for name, value in (("shape", shape), ("reference", reference)):
        if value is not None:
            params[name] = value
    unknown = [k for k in params if k not in info.all_params()]
    if unknown:
        raise UsageError(f"{task} has no parameter {', '.join(map(repr, unknown))} (it has: "
                         f"{', '.join(info.all_params())})")
    specs = [] if spec is None else [spec] if isinstance(spec, (str, Path, LTS)) else list(spec)
    lts = [load_spec(s) for s in specs]
    if team is not None and lts:
        raise UsageError(f"{task} takes either specs or a team of (spec, count), not both")
    if team is None and lts:
        if task == "soccer":
            team = _soccer_team(lts)
        elif len(lts) > 1:
            raise UsageError(f"{task} takes one spec, got {len(lts)}")
        else:
            team = [(lts[0], n)]
    return info.build(team, n, np.random.default_rng(seed), **params)


class SimEnv:
    """Gym-like environment: reset() -> observation; step() -> (observation, reward, done, info).

    Actions come from the compiled specs, so step() takes none; the reward is the step's gain in the
    task score (deliveries, the west team's goal difference, minus the formation's mean slot error).
    """

    def __init__(self, task: str, spec=None, robots: int | None = None, seed: int = 0,
                 shape: str | None = None, max_steps: int | None = None, **params) -> None:
        self._args = {"task": task, "spec": spec, "robots": robots, "shape": shape, **params}
        self.seed = seed
        self.max_steps = get_task(task).steps if max_steps is None else \
            check_count("max_steps", max_steps)
        self.sim: TaskSim = make_task(seed=seed, **self._args)

    def reset(self, seed: int | None = None) -> dict:
        """Rebuild the world (with a new seed if given) and return the first observation."""
        if seed is not None:
            self.seed = seed
        self.sim = make_task(seed=self.seed, **self._args)
        return self.observation()

    def observation(self) -> dict:
        """Positions, velocities and FSM state names of all robots, and the step number."""
        return {"positions": self.sim.pos.copy(), "velocities": self.sim.vel.copy(),
                "states": self.sim.states_by_robot(), "step": self.sim.step_count}

    def _score(self) -> float:
        return get_task(self._args["task"]).score(self.sim.metrics())

    def step(self) -> tuple[dict, float, bool, dict]:
        """One fixed time step."""
        before = self._score()
        self.sim.step()
        reward = self._score() - before
        done = self.sim.step_count >= self.max_steps
        return self.observation(), reward, done, {"metrics": self.sim.metrics()}

    def render(self, path: str | Path | None = None) -> np.ndarray:
        """The current scene as an RGB array (H, W, 3); also saved as PNG when `path` is given."""
        from .render import scene_image, snapshot

        return scene_image(self.sim, snapshot(self.sim), path)
