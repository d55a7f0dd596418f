"""The one task registry: {name: Task} with each task's defaults, sweepable parameters, metric and score.

Everything that used to list task names (the CLI verbs, make_task, the sweep grid, the runner, the
gym-like score, the default plotted metric) reads this table, so adding a task is one entry here
plus its world class. Building a world imports the task's module only then (the CLI starts fast).
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from ...diagnostics import UsageError, did_you_mean

SHAPES = ("line", "column", "diamond", "wedge")
REFERENCES = ("unit-centre", "leader", "neighbour")
KINEMATICS = ("holonomic", "unicycle")
POLICIES = ("spec-order", "fair")


@dataclass(frozen=True)
class Param:
    """A sweepable parameter: its default and its kind ("positive", "non-negative" or a choice tuple)."""

    default: object
    kind: str | tuple[str, ...] = "positive"  # or "non-negative", "count", "probability", "range"


# Parameters every task has: the robots' kinematics, their sensors and the releaser policy.
COMMON_PARAMS: dict[str, Param] = {
    "kinematics": Param("holonomic", KINEMATICS),
    "sensor_noise": Param(0.0, "non-negative"),  # [m] std dev of perceived positions' error
    "noise_tau": Param(0.0, "non-negative"),  # [s] its correlation time (AR(1)); 0: fresh each step
    "sensor_bias": Param(0.0, "non-negative"),  # [m] std dev of each robot's constant offset
    "miss_prob": Param(0.0, "probability"),  # chance a look misses an object it could see
    "false_rate": Param(0.0, "non-negative"),  # [1/s] false detections per robot per second
    "sensor_range": Param(math.inf, "range"),  # [m] detection range; inf: the task's own only
    "fov": Param(360.0, "positive"),  # [deg] field of view around the heading
    "policy": Param("spec-order", POLICIES),
    "obstacles": Param(0, "count"),  # random disc obstacles added to the task's own
}


@dataclass(frozen=True)
class Task:
    """One task: how to build its world and what its numbers are."""

    name: str
    world: str  # "module:function(lts_team, robots, rng, **params) -> TaskSim", relative to tasks
    robots: int  # default team size
    steps: int  # default run length [steps]
    metric: str  # the sweep's default plotted metric (a flattened metrics column)
    score: Callable[[Mapping], float]  # the gym-like score of a metrics dict (reward = its gain)
    params: Mapping[str, Param] = field(default_factory=dict)
    fixed_robots: int | None = None  # the only allowed team size, if any
    side: int | None = None  # robots a mixed team's shares are dealt over (soccer: one side's five)
    binds: str = ""  # "module:function() -> (states, releasers)" the task binds, relative to tasks

    def all_params(self) -> dict[str, Param]:
        """The task's own parameters, then the common ones."""
        return {**self.params, **COMMON_PARAMS}

    def bound_names(self) -> tuple[tuple[str, ...], tuple[str, ...]]:
        """(states, releasers) a spec of this task may use."""
        module, _, fn = self.binds.partition(":")
        return getattr(importlib.import_module(f"{__package__}.{module}"), fn)()

    def defaults(self) -> dict[str, object]:
        """Every parameter at its default."""
        return {k: p.default for k, p in self.all_params().items()}

    def build(self, team, robots: int, rng, **params):
        """The task's world for `team` ([(LTS, count)] or None for the shipped specs)."""
        module, _, fn = self.world.partition(":")
        return getattr(importlib.import_module(f"{__package__}.{module}"), fn)(team, robots, rng,
                                                                                **params)


def _goal_difference(m: Mapping) -> float:
    return float(m["goals"]["west"] - m["goals"]["east"])


TASKS: dict[str, Task] = {t.name: t for t in (
    Task("foraging", "foraging:build", 4, 3000, "delivered",
         lambda m: float(sum(m["delivered"].values())),
         {"radius": Param(0.15), "v_max": Param(0.5), "a_max": Param(1.0), "eta": Param(0.02),
          "rho_0": Param(0.5),
          # = foraging.ATTRACTORS_PER_COLOUR_PER_ROBOT; not `attractors`, the metric of how many in all
          "attractors_per_colour_per_robot": Param(10.0),
          "give_up": Param(30.0, "non-negative")},  # [s] = foraging.GIVE_UP; 0: never
         binds="foraging:bound_names"),
    Task("soccer", "soccer:build", 10, 12000, "goal_difference", _goal_difference,
         {"opponent": Param("same", ("same", "paper"))}, fixed_robots=10, side=5,
         binds="soccer_rules:bound_names"),
    Task("formation", "formation:build", 4, 3000, "mean_position_error",
         lambda m: -float(m["mean_position_error"] or 0.0),
         {"shape": Param("wedge", SHAPES), "reference": Param("unit-centre", REFERENCES),
          "spacing": Param(1.0)}, binds="formation:bound_names"),
)}
TASK_NAMES = tuple(TASKS)


# The tasks' default specs, package data (pyproject.toml) so that an installed fsmlang has them; the
# repository's specs/ holds links to these files, the one copy.
SHIPPED_SPECS = Path(str(resources.files(__package__).joinpath("specs")))


def read_spec(path: str | Path):
    """The LTS of a spec file, through the one loader (fsmlang.loading).

    The simulator is given LTSs; it reads a file itself only for a spec named by path (a task's
    default assemblage, a sweep's spec), and then through the loader, never the parser: the one
    upward import the layer contract names (pyproject.toml).
    """
    from ...loading import load_lts

    return load_lts(str(path))


def shipped_spec(name: str):
    """The LTS of a spec shipped with the package (the tasks' default assemblages: one source, the file)."""
    path = SHIPPED_SPECS / name
    if not path.is_file():
        raise UsageError(f"the shipped spec {name} is missing (looked in {SHIPPED_SPECS})")
    return read_spec(path)


def tasks_binding(lts, but: str) -> list[str]:
    """The tasks other than `but` that bind every state and releaser of `lts` (a spec given to
    the wrong task names the right one)."""
    fits = []
    for task in TASKS.values():
        if task.name == but:
            continue
        states, releasers = task.bound_names()
        if set(lts.state_names) <= set(states) and set(lts.alphabet) <= set(releasers):
            fits.append(task.name)
    return fits


def get_task(name: str) -> Task:
    """The registered task `name`, else UsageError with a hint."""
    if name not in TASKS:
        hint = did_you_mean(str(name), TASK_NAMES)
        raise UsageError(f"unknown task {name!r}; choose one of {', '.join(TASK_NAMES)}"
                         + (f" ({hint})" if hint else ""))
    return TASKS[name]


def check_task(name: str) -> str:
    """`name` if it is a registered task, else UsageError with a hint."""
    return get_task(name).name
