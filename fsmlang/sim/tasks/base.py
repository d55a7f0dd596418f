"""What every task shares: spec loading, binding checks, the perceive-decide-act step and its records.

A task binds each FSM state to a behaviour (motor schemas) and each releaser to a perception
predicate. The step is: perceive -> releasers -> TeamController.step -> behaviours -> physics ->
task events (pick-ups, kicks, goals). Robots driven by different specs form separate groups.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...diagnostics import UsageError, did_you_mean
from ...model.lts import LTS
from ..schemas import Behaviour, Percepts
from ..world import (
    Arena,
    RepulsionGains,
    RobotSpec,
    integrate,
    neighbour_pairs,
    resolve_contacts,
    search_radius,
    total_repulsion,
    wander_directions,
)

WANDER_PERSISTENCE = 2.0  # [s] how long the noise schema keeps one heading


def load_spec(spec: str | Path | LTS) -> LTS:
    """An LTS from an LTS or a spec file compiled with fsmlang.compile_lts."""
    if isinstance(spec, LTS):
        return spec
    path = Path(spec)
    if not path.is_file():
        raise UsageError(f"spec file {str(path)!r} does not exist")
    import fsmlang

    compile_lts = getattr(fsmlang, "compile_lts", None)
    if compile_lts is None:
        raise UsageError("this fsmlang build cannot compile specs yet (fsmlang.compile_lts missing)")
    return compile_lts(path)


def check_binding(task: str, lts: LTS, states: Sequence[str], releasers: Sequence[str], *,
                  subset: bool = False) -> None:
    """Raise UsageError unless the spec's states and alphabet are exactly those the task binds
    (with `subset`, only some of them: a specialist binds part of the task)."""
    problems = []
    for kind, have, bound in (("state", lts.state_names, states),
                              ("releaser", lts.alphabet, releasers)):
        for name in have:
            if name not in bound:
                hint = did_you_mean(name, bound)
                problems.append(f"{kind} {name!r} of {lts.name} has no {task} binding"
                                + (f" ({hint})" if hint else ""))
        for name in () if subset else bound:
            if name not in have:
                problems.append(f"{task} binds {kind} {name!r}, which {lts.name} does not have")
    if problems:
        raise UsageError(f"spec {lts.name} does not match the {task} task: " + "; ".join(problems)
                         + f". The {task} task binds states {', '.join(states)} and releasers "
                         + f"{', '.join(releasers)}")


def make_team_controller(lts: LTS, n: int):
    """The vectorised controller of fsmlang.controller.runtime for `n` robots running `lts`."""
    from ...controller.runtime import TeamController

    return TeamController(lts, n)


Releaser = Callable[[np.ndarray], np.ndarray]  # rows -> bool per row


@dataclass
class Group:
    """Robots (`rows`) that run one spec, with its controller, behaviours and releasers."""

    lts: LTS
    rows: np.ndarray
    behaviours: Mapping[str, Behaviour]
    controller: object = None
    visits: dict[str, int] = field(default_factory=dict)
    covers_all: bool = field(default=False, init=False)  # rows are 0, 1, ..., len(rows) - 1

    def __post_init__(self) -> None:
        self.controller = make_team_controller(self.lts, len(self.rows))
        self.covers_all = bool(np.array_equal(self.rows, np.arange(len(self.rows))))
        names = tuple(self.controller.state_names)
        self.visits = {s: 0 for s in names}
        for s in self.controller.states:
            self.visits[names[int(s)]] += 1

    def state_names_of(self) -> list[str]:
        """Current state name of each robot in the group."""
        names = self.controller.state_names
        return [names[int(s)] for s in self.controller.states]


class TaskSim(ABC):
    """Base of the three tasks: owns robot arrays, groups, the random generator and the records.

    Subclasses set `name`, build `groups` and implement `perceive()` (releasers and targets),
    `after_move()` (task events) and `metrics()`.
    """

    name = "task"
    dt = 0.1  # [s] fixed time step

    def __init__(self, arena: Arena, robot: RobotSpec, gains: RepulsionGains, pos: np.ndarray,
                 rng: np.random.Generator) -> None:
        self.arena, self.robot, self.gains = arena, robot, gains
        self.rng = rng
        n = len(pos)
        self.pos = np.asarray(pos, float)
        self.vel = np.zeros((n, 2))
        self.wander = np.zeros((n, 2))
        self.wander_timer = np.zeros(n)
        self.step_count = 0
        self.nan_events = 0  # commands that came out non-finite (zeroed); must stay 0
        self.unavoidable_events = 0  # Ge & Cui "collision unavoidable" terms, saturated
        self.trace: list[dict] = []
        self.groups: list[Group] = []
        self.radius = search_radius(robot, gains)
        self.history: list[dict] = []
        self.last_percepts: Percepts | None = None

    @property
    def n(self) -> int:
        """Number of robots."""
        return len(self.pos)

    def states_by_robot(self) -> list[str]:
        """The FSM state name of every robot, robot order."""
        out = [""] * self.n
        for g in self.groups:
            for r, s in zip(g.rows, g.state_names_of()):
                out[int(r)] = s
        return out

    # ---- hooks ---------------------------------------------------------------------------------
    @abstractmethod
    def perceive(self, percepts: Percepts) -> dict[str, np.ndarray]:
        """Fill percepts.targets and return releaser name -> bool (n,) over all robots."""

    def on_transition(self, group: Group, rows: np.ndarray, old: list[str], new: list[str]) -> None:
        """React to state changes of `rows` (old -> new names); default: nothing."""
        return None  # an optional hook, not an abstract one

    def after_move(self) -> None:
        """Task events after the physics step (grasping, kicking, scoring); default: nothing."""
        return None  # an optional hook, not an abstract one

    def metrics(self) -> dict:
        """The task's metrics so far."""
        return {"steps": self.step_count}

    def sample(self) -> dict:
        """The metrics recorded into `history` every step (for plots over time)."""
        return {}

    # ---- the step ------------------------------------------------------------------------------
    def step(self) -> None:
        """Advance the world by one fixed time step."""
        pairs = neighbour_pairs(self.pos, self.radius)
        rep = total_repulsion(self.pos, self.vel, pairs, self.arena, self.robot, self.gains)
        self.unavoidable_events += int(rep.unavoidable.sum())
        self.wander, self.wander_timer = wander_directions(
            self.wander, self.wander_timer, self.rng, self.dt, WANDER_PERSISTENCE)
        pc = Percepts(self.pos, self.vel, self.robot.v_max, self.robot.radius, rep.force,
                      self.wander, self.arena.obstacles, pairs)
        releasers = self.perceive(pc)
        self.last_percepts = pc  # what the behaviours saw this step (force maps read it)
        acc = np.zeros((self.n, 2))
        for g in self.groups:
            ctl = g.controller
            if g.covers_all and len(g.rows) == self.n:  # rows 0..n-1 in order: no gathers needed
                matrix = np.stack([releasers[a] for a in ctl.releasers], axis=1)
            else:
                matrix = np.stack([releasers[a][g.rows] for a in ctl.releasers], axis=1)
            before = ctl.states.copy()
            ctl.step(matrix)
            after = ctl.states
            changed = np.nonzero(before != after)[0]
            if len(changed):
                names = ctl.state_names
                old = [names[int(s)] for s in before[changed]]
                new = [names[int(s)] for s in after[changed]]
                fired = getattr(ctl, "last_actions", None)
                for k, o, nw in zip(changed, old, new):
                    g.visits[nw] += 1
                    entry = {"step": self.step_count, "robot": int(g.rows[k]), "from": o, "to": nw}
                    if fired is not None and fired[k] >= 0:
                        entry["action"] = ctl.releasers[int(fired[k])]
                    self.trace.append(entry)
                self.on_transition(g, g.rows[changed], old, new)
            for s, name in enumerate(ctl.state_names):
                local = np.nonzero(after == s)[0]
                if len(local):
                    rows = g.rows[local]
                    acc[rows] = g.behaviours[name].command(pc, rows)
        bad = ~np.isfinite(acc).all(axis=1)
        if bad.any():
            self.nan_events += int(bad.sum())
            acc[bad] = 0.0
        pos, vel = integrate(self.pos, self.vel, acc, self.dt, self.robot)
        self.pos, self.vel = resolve_contacts(pos, vel, pairs, self.arena, self.robot)
        self.step_count += 1
        self.after_move()
        sample = self.sample()
        if sample:
            self.history.append({"step": self.step_count, **sample})

    def reset_controllers(self) -> None:
        """Every group's controller back to its start state."""
        for g in self.groups:
            g.controller.reset()

    def state_visits(self) -> dict[str, int]:
        """Entries into each state (the start counts), summed over robots and groups."""
        out: dict[str, int] = {}
        for g in self.groups:
            for s, k in g.visits.items():
                out[s] = out.get(s, 0) + k
        return out
