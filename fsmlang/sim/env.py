"""A gym-like front to the three tasks: make_task() builds one from checked arguments; SimEnv steps it.

    env = SimEnv("formation", seed=1)
    obs = env.reset(); obs, reward, done, info = env.step()
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..diagnostics import UsageError, did_you_mean
from ..model.lts import LTS
from .tasks.base import TaskSim, load_spec

TASKS = ("foraging", "soccer", "formation")
DEFAULT_ROBOTS = {"foraging": 4, "soccer": 10, "formation": 4}
DEFAULT_STEPS = {"foraging": 3000, "soccer": 12000, "formation": 3000}
SOCCER_ROBOTS = 10  # two teams of five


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


def check_task(task: str) -> str:
    """`task` if it is one of TASKS, else UsageError with a hint."""
    if task not in TASKS:
        hint = did_you_mean(str(task), TASKS)
        raise UsageError(f"unknown task {task!r}; choose one of {', '.join(TASKS)}"
                         + (f" ({hint})" if hint else ""))
    return task


def _soccer_specs(specs: Sequence[LTS]) -> tuple[LTS | None, LTS | None]:
    """(forward, goal keeper) from up to two specs, each placed by the role whose binding it fits."""
    from .tasks import soccer

    forward = keeper = None
    for lts in specs:
        try:
            soccer.check_binding("soccer goal keeper", lts, soccer.KEEPER_STATES,
                                 soccer.KEEPER_RELEASERS)
            keeper = lts
            continue
        except UsageError:
            pass
        soccer.check_binding("soccer forward", lts, soccer.FORWARD_STATES, soccer.FORWARD_RELEASERS)
        forward = lts
    return forward, keeper


def make_task(task: str, spec: str | Path | LTS | Sequence | None = None, robots: int | None = None,
              seed: int = 0, shape: str = "wedge", reference: str = "unit-centre") -> TaskSim:
    """A ready-to-step task world from checked arguments (see run_simulation)."""
    check_task(task)
    seed = check_count("seed", seed, 0)
    n = DEFAULT_ROBOTS[task] if robots is None else check_count("robots", robots)
    specs = [] if spec is None else [spec] if isinstance(spec, (str, Path, LTS)) else list(spec)
    lts = [load_spec(s) for s in specs]
    rng = np.random.default_rng(seed)
    if task == "soccer":
        if n != SOCCER_ROBOTS:
            raise UsageError(f"soccer is played by two teams of five: robots must be "
                             f"{SOCCER_ROBOTS}, got {n}")
        if len(lts) > 2:
            raise UsageError("soccer takes at most two specs (forward and goal keeper)")
        from .tasks.soccer import Soccer

        return Soccer(*_soccer_specs(lts), rng)
    if len(lts) > 1:
        raise UsageError(f"{task} takes one spec, got {len(lts)}")
    one = lts[0] if lts else None
    if task == "foraging":
        from .tasks.foraging import Foraging

        return Foraging(one, n, rng)
    from .tasks.formation import Formation

    return Formation(one, n, rng, shape=shape, reference=reference)


class SimEnv:
    """Gym-like environment: reset() -> observation; step() -> (observation, reward, done, info).

    Actions come from the compiled specs, so step() takes none; the reward is the step's gain in the
    task score (deliveries, the west team's goal difference, minus the formation's mean slot error).
    """

    def __init__(self, task: str, spec=None, robots: int | None = None, seed: int = 0,
                 shape: str = "wedge", max_steps: int | None = None) -> None:
        self._args = {"task": task, "spec": spec, "robots": robots, "shape": shape}
        self.seed = seed
        self.max_steps = DEFAULT_STEPS[check_task(task)] if max_steps is None else \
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
        m = self.sim.metrics()
        if "delivered" in m:
            return float(sum(m["delivered"].values()))
        if "goals" in m:
            return float(m["goals"]["west"] - m["goals"]["east"])
        return -float(self.sim.errors.mean())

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
