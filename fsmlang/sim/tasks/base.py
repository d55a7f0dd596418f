"""What every task shares: spec loading, binding checks, the perceive-decide-act step and its records.

A task binds each FSM state to a behaviour (motor schemas) and each releaser to a perception
predicate. The step is: perceive -> releasers -> TeamController.step -> behaviours -> physics ->
task events (pick-ups, kicks, goals). Robots driven by different specs form separate groups.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...diagnostics import UsageError, did_you_mean
from ...model.lts import LTS
from ..commands import CommandPlan
from ..dense import DenseField, compiled_move, compiled_repulsion
from ..kernels import step_taken
from ..schemas import Behaviour, Percepts
from ..sensors import Sensors
from ..world import (
    DENSE_MAX_ROBOTS,
    Arena,
    RepulsionGains,
    RobotSpec,
    facing_of,
    integrate,
    integrate_unicycle,
    neighbour_pairs,
    resolve_contacts,
    search_radius,
    total_repulsion,
    wander_directions,
)

WANDER_PERSISTENCE = 2.0  # [s] how long the noise schema keeps one heading
TURN_RATE = 3.0  # [rad/s] a unicycle robot's top turning rate


def load_spec(spec: str | Path | LTS) -> LTS:
    """An LTS as given, or the LTS of a spec file read by the one loader (fsmlang.loading)."""
    if isinstance(spec, LTS):
        return spec
    from .registry import read_spec

    return read_spec(spec)


@dataclass(frozen=True)
class SimOptions:
    """What every task can vary: kinematics, sensing (sensors.py), releaser policy, extra obstacles."""

    kinematics: str = "holonomic"  # or "unicycle": moves only along its heading, turns at TURN_RATE
    sensor_noise: float = 0.0  # [m] std dev of the error on every perceived object position
    noise_tau: float = 0.0  # [s] correlation time of that error (AR(1)); 0: fresh every step
    sensor_bias: float = 0.0  # [m] std dev of each robot's constant offset (calibration error)
    miss_prob: float = 0.0  # [probability] that a look misses an object it could see
    false_rate: float = 0.0  # [1/s] false detections per robot per second (when it sees nothing)
    sensor_range: float = math.inf  # [m] objects reported farther than this are not seen
    fov: float = 360.0  # [deg] objects outside +-fov/2 of the heading are not seen
    policy: str = "spec-order"  # or "fair": which releaser fires when several are true
    obstacles: int = 0  # random disc obstacles added to the task's own

    def __post_init__(self) -> None:
        if self.kinematics not in ("holonomic", "unicycle"):
            raise UsageError(f"kinematics must be 'holonomic' or 'unicycle', got {self.kinematics!r}")
        for name, unit in (("sensor_noise", "m"), ("noise_tau", "s"), ("sensor_bias", "m"),
                           ("false_rate", "1/s")):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and np.isfinite(value) and value >= 0):
                raise UsageError(f"{name} must be a finite number >= 0 [{unit}], got {value!r}")
        if not (isinstance(self.miss_prob, (int, float)) and 0 <= self.miss_prob < 1):
            raise UsageError(f"miss_prob must be a probability in [0, 1), got {self.miss_prob!r}")
        if not (isinstance(self.sensor_range, (int, float)) and self.sensor_range > 0):
            raise UsageError(f"sensor_range must be a number > 0 [m], got {self.sensor_range!r}")
        if not (np.isfinite(self.fov) and 0 < self.fov <= 360):
            raise UsageError(f"fov must be in (0, 360] degrees, got {self.fov!r}")
        if int(self.obstacles) != self.obstacles or self.obstacles < 0:
            raise UsageError(f"obstacles must be a whole number >= 0, got {self.obstacles!r}")


def split_options(params: dict) -> tuple[dict, SimOptions]:
    """(the task's own parameters, the common SimOptions) of a parameter dict."""
    names = SimOptions.__dataclass_fields__
    own = {k: v for k, v in params.items() if k not in names}
    return own, SimOptions(**{k: v for k, v in params.items() if k in names})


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
        from .registry import tasks_binding

        fits = tasks_binding(lts, task)
        which = f" ({lts.name} is a {' or '.join(fits)} spec: simulate {fits[0]})" if fits else ""
        raise UsageError(f"spec {lts.name} does not match the {task} task{which}: "
                         + "; ".join(problems)
                         + f". The {task} task binds states {', '.join(states)} and releasers "
                         + f"{', '.join(releasers)}")


def make_team_controller(lts: LTS, n: int):
    """The vectorised controller of fsmlang.controller.runtime for `n` robots running `lts`."""
    from ...controller.runtime import TeamController

    return TeamController(lts, n)


Releaser = Callable[[np.ndarray], np.ndarray]  # rows -> bool per row


@dataclass(frozen=True)
class Sensed:
    """What the first half of a step found, for its second half (TaskSim.sense -> TaskSim.act)."""

    pairs: object  # the neighbour pairs of this step's positions
    dense: DenseField | None  # the small-team field, when it computed the repulsion
    pc: Percepts
    releasers: dict[str, np.ndarray]  # releaser name -> bool (n,)


@dataclass
class Group:
    """Robots (`rows`) that run one spec, with its controller, behaviours and releasers."""

    lts: LTS
    rows: np.ndarray
    behaviours: Mapping[str, Behaviour]
    controller: object = None
    visits: dict[str, int] = field(default_factory=dict)
    policy: object = None  # a controller.binding.ReleaserPolicy; None is spec order
    covers_all: bool = field(default=False, init=False)  # rows are 0, 1, ..., len(rows) - 1
    plan: CommandPlan = field(default=None, init=False)  # the behaviours, one evaluation per class
    matrix: np.ndarray = field(default=None, init=False)  # (rows, releasers) buffer of each step

    def __post_init__(self) -> None:
        self.controller = make_team_controller(self.lts, len(self.rows))
        self.covers_all = bool(np.array_equal(self.rows, np.arange(len(self.rows))))
        self.plan = CommandPlan(self.controller.state_names, self.behaviours)
        self.matrix = np.empty((len(self.rows), len(self.controller.releasers)), dtype=bool)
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
    own_sensing_range = math.inf  # [m] the task's own limit on how far a robot perceives its objects

    def __init__(self, arena: Arena, robot: RobotSpec, gains: RepulsionGains, pos: np.ndarray,
                 rng: np.random.Generator, options: SimOptions | None = None) -> None:
        self.arena, self.robot, self.gains = arena, robot, gains
        self.rng = rng
        self.options = SimOptions() if options is None else options
        # sensing and the fair policy draw from their own stream, so they leave the world's unchanged
        self.sense_rng = np.random.default_rng(rng.bit_generator.seed_seq.spawn(1)[0])
        self.sensors = Sensors(self.options, self.sense_rng, self.dt)
        n = len(pos)
        self.pos = np.asarray(pos, float)
        self.vel = np.zeros((n, 2))
        # unit vectors: the way each robot faces (its velocity's, when holonomic); vectors, not
        # angles, so field-of-view tests and turns need no arctan2 (whose bits differ by CPU)
        self.facing = np.tile([1.0, 0.0], (n, 1))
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
        self._dense: DenseField | None = None  # small teams' all-pairs field, built at the first step
        self.situations = None  # a sim.situations.SituationLog to fill each step, when attached

    @property
    def n(self) -> int:
        """Number of robots."""
        return len(self.pos)

    def teams_of_robots(self) -> list[str]:
        """The team each robot plays for (one team, "team", unless the task has sides)."""
        return ["team"] * self.n

    def states_by_robot(self) -> list[str]:
        """The FSM state name of every robot, robot order."""
        out = [""] * self.n
        for g in self.groups:
            for r, s in zip(g.rows, g.state_names_of()):
                out[int(r)] = s
        return out

    def releaser_policy(self):
        """A new ReleaserPolicy for a group, as the options ask (fair ones seeded from the run)."""
        from ...controller.binding import ReleaserPolicy

        seed = int(self.sense_rng.integers(2**63)) if self.options.policy == "fair" else None
        return ReleaserPolicy(self.options.policy, seed=seed)

    @property
    def heading(self) -> np.ndarray:
        """[rad] the way each robot faces, for pictures and outputs (the step reads `facing`)."""
        return np.arctan2(self.facing[:, 1], self.facing[:, 0])

    @property
    def sensing_range(self) -> float | None:
        """[m] how far a robot perceives its task's objects: the nearer of the task's own limit and
        the `sensor_range` option; None when there is no limit."""
        limit = min(self.own_sensing_range, self.options.sensor_range)
        return None if math.isinf(limit) else float(limit)

    def in_view(self, points: np.ndarray) -> np.ndarray:
        """Whether each robot sees its row of `points` (n, 2) inside its field of view."""
        return self.sensors.in_view(self.pos, self.facing, points)

    def sensed(self, points: np.ndarray, channel: str = "objects") -> np.ndarray:
        """Each robot's reported position of its row of `points`: true point, bias and error."""
        return self.sensors.positions(channel, points)

    def look(self, channel: str, points: np.ndarray, candidates: np.ndarray | None = None,
             reach: float = math.inf) -> tuple[np.ndarray, np.ndarray]:
        """(reported positions, detected) of each robot's row of `points` (sensors.Sensors.look)."""
        return self.sensors.look(channel, self.pos, self.facing, points, candidates, reach)

    def random_obstacles(self, k: int, keep_clear: np.ndarray, radius: tuple[float, float],
                         clearance: float) -> np.ndarray:
        """`k` disc obstacles (x, y, r) inside the arena, each `clearance` away from `keep_clear` points."""
        a = self.arena
        # centres at least 2 r_min + clearance apart: discs of half that around them are disjoint,
        # inside the arena grown by that half, so their area bounds how many can be placed at all
        gap = 2 * radius[0] + clearance
        most = int((a.x_max - a.x_min + gap) * (a.y_max - a.y_min + gap) / (math.pi * (gap / 2) ** 2))
        if k > most:
            raise UsageError(f"obstacles={k:,}: at most {most:,} obstacles fit in the {self.name} "
                             f"arena (each keeps {clearance:.1f} m clear around it)")
        placed = np.zeros((k, 3))
        n = tries = 0
        pts = np.asarray(keep_clear, float).reshape(-1, 2)
        while n < k and tries < 1000 * max(1, k):
            tries += 1
            r = float(self.sense_rng.uniform(*radius))
            p = self.sense_rng.uniform([a.x_min + r + clearance, a.y_min + r + clearance],
                                       [a.x_max - r - clearance, a.y_max - r - clearance])
            if len(pts) and np.min(np.linalg.norm(pts - p, axis=1)) < r + clearance:
                continue
            near = placed[:n]
            if n and bool(np.any(np.hypot(near[:, 0] - p[0], near[:, 1] - p[1])
                                 < r + near[:, 2] + clearance)):
                continue
            placed[n] = (p[0], p[1], r)
            n += 1
        if n < k:
            raise UsageError(f"only {n} of {k} obstacles fit in the {self.name} arena")
        return placed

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
        """Advance the world by one fixed time step: sense, then act on what was sensed."""
        self.act(self.sense())

    def sense(self) -> Sensed:
        """The step's first half: repulsion, wander headings, perception and releasers."""
        step_taken()
        n = self.n
        dense = None
        if 2 <= n <= DENSE_MAX_ROBOTS and len(self.arena.obstacles) == 0:
            if self._dense is None or not self._dense.fits(n, self.arena):
                self._dense = DenseField(n, self.arena, self.robot, self.gains)
            dense = self._dense
            pairs, rep = dense(self.pos, self.vel)
        else:
            pairs = neighbour_pairs(self.pos, self.radius)
            rep = compiled_repulsion(self.pos, self.vel, pairs, self.arena, self.robot, self.gains)
            if rep is None:  # numpy's: before the compiled loops load, or obstacles
                rep = total_repulsion(self.pos, self.vel, pairs, self.arena, self.robot, self.gains)
        if np.count_nonzero(rep.unavoidable):  # mostly none: a count is cheaper than a sum
            self.unavoidable_events += int(np.add.reduce(rep.unavoidable))
        self.wander, self.wander_timer = wander_directions(
            self.wander, self.wander_timer, self.rng, self.dt, WANDER_PERSISTENCE)
        pc = Percepts(self.pos, self.vel, self.robot.v_max, self.robot.radius, rep.force,
                      self.wander, self.arena.obstacles, pairs)
        releasers = self._releasers_of(pc)
        self.last_percepts = pc  # what the behaviours saw this step (force maps read it)
        return Sensed(pairs, dense, pc, releasers)

    def act(self, sensed: Sensed, choose: Callable | None = None, steer: Callable | None = None
            ) -> None:
        """The step's second half: controllers, behaviours, physics, task events, records.

        The learning interfaces (sim/envs) take over here: `choose(group)` gives the group's rows
        a next state each (an index of its controller's states, -1: the spec's own choice) after
        the controller has stepped; `steer(acc)` rewrites the (n, 2) accelerations in place.
        """
        pairs, dense, pc, releasers = sensed.pairs, sensed.dense, sensed.pc, sensed.releasers
        acc = np.zeros((self.n, 2))
        for g in self.groups:
            ctl = g.controller
            matrix = g.matrix
            whole = g.covers_all and len(g.rows) == self.n  # rows 0..n-1 in order: no gathers
            for a, name in enumerate(ctl.releasers):
                matrix[:, a] = releasers[name] if whole else releasers[name][g.rows]
            if g.policy is not None and not g.policy.is_plain:
                matrix = g.policy.select(ctl.enabled_table.take(ctl.states, axis=0) & matrix,
                                         ctl.releasers)
            before = ctl.states.copy()
            ctl.step(matrix)
            if choose is not None:
                self._chosen(g, choose(g), before)
            after = ctl.states
            changed = before != after
            if np.count_nonzero(changed):  # most steps change no state
                self._record(g, changed.nonzero()[0], before, after)
            g.plan.write(pc, after, None if whole else g.rows, acc)
        if steer is not None:
            steer(acc)
        self._move(acc, pairs, dense)
        self.step_count += 1
        self.after_move()
        sample = self.sample()
        if sample:
            self.history.append({"step": self.step_count, **sample})

    def _chosen(self, g: Group, chosen: np.ndarray, before: np.ndarray) -> None:
        """Put `g`'s robots in the states `chosen` for them (-1: keep the controller's move), each
        move labelled with the first of its releasers that leads there (-1 for staying)."""
        ctl = g.controller
        for k in np.flatnonzero(chosen >= 0):
            target = int(chosen[k])
            leads = np.flatnonzero(ctl.next_table[before[k]] == target)
            ctl.states[k] = target
            ctl.last_actions[k] = int(leads[0]) if target != before[k] and len(leads) else -1

    def _move(self, acc: np.ndarray, pairs, dense) -> None:
        """Integrate the accelerations `acc` (non-finite rows zeroed and counted) and resolve contacts."""
        finite = np.isfinite(acc)
        bad = None if np.count_nonzero(finite) == finite.size else ~finite.all(axis=1)
        if bad is not None:
            self.nan_events += int(bad.sum())
            acc[bad] = 0.0
        if self.options.kinematics == "unicycle":
            pos, vel, self.facing = integrate_unicycle(self.pos, self.vel, self.facing, acc, self.dt,
                                                       self.robot, TURN_RATE)
            self.pos, self.vel = resolve_contacts(pos, vel, pairs, self.arena, self.robot)
        else:
            if dense is None:  # the compiled sweeps once loaded, without obstacles (same bits)
                moved = compiled_move(self.pos, self.vel, acc, self.dt, pairs, self.arena, self.robot)
            else:
                moved = dense.move(self.pos, self.vel, acc, self.dt, pairs)
            if moved is None:
                pos, vel = integrate(self.pos, self.vel, acc, self.dt, self.robot)
                moved = resolve_contacts(pos, vel, pairs, self.arena, self.robot)
            self.pos, self.vel = moved
        if self.options.kinematics == "holonomic" and self.options.fov < 360.0:
            self.facing = facing_of(self.vel, self.facing)

    def _releasers_of(self, pc: Percepts) -> dict[str, np.ndarray]:
        """perceive(pc), counted into the situation log (if one is attached) before anything moves."""
        releasers = self.perceive(pc)
        if self.situations is not None:
            self.situations.record(self.groups, releasers)
        return releasers

    def _record(self, g: Group, changed: np.ndarray, before: np.ndarray, after: np.ndarray) -> None:
        """Trace and count the state changes of `g`'s robots `changed`, then tell the task."""
        ctl = g.controller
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

    def reset_controllers(self) -> None:
        """Every group's controller back to its start state, each move written to the trace."""
        for g in self.groups:
            ctl = g.controller
            start = ctl.state_names[0]
            for k in np.flatnonzero(ctl.states != 0):
                self.trace.append({"step": self.step_count, "robot": int(g.rows[k]),
                                   "from": ctl.state_names[int(ctl.states[k])], "to": start,
                                   "action": "reset"})
                g.visits[start] += 1
            ctl.reset()

    def state_visits(self) -> dict[str, int]:
        """Entries into each state (the start counts), summed over robots and groups."""
        out: dict[str, int] = {}
        for g in self.groups:
            for s, k in g.visits.items():
                out[s] = out.get(s, 0) + k
        return out
