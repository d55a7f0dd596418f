"""Formation keeping (Balch & Arkin 1998): line, column, diamond, wedge, moving to a goal past obstacles.

Each robot's slot is an offset in the formation frame (x forward toward the goal, y to the left),
placed relative to a reference: the unit centre (mean of all robots), the leader (robot 0) or the
robot's neighbour (the nearest slot among lower-numbered robots). Bindings of the FORMATION spec:
  OFF stop; FORM_UP maintain-formation + avoid; MOVE_IN_FORMATION move-to the formation's goal slot +
  maintain-formation + avoid-obstacle + swirl + noise + Ge & Cui repulsion; AT_GOAL the same, settled.
  on always; in_formation: every robot within FORMED_TOL of its slot; out_of_formation: some robot
  beyond BROKEN_TOL; at_goal: the reference point within GOAL_RADIUS of the goal; off never.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ...diagnostics import UsageError
from ...model.lts import LTS
from ..schemas import Percepts, behaviours_from_table
from ..world import Arena, RepulsionGains, RobotSpec
from .base import Group, SimOptions, TaskSim, check_binding, split_options

SHAPES = ("line", "column", "diamond", "wedge")
REFERENCES = ("unit-centre", "leader", "neighbour")
SPACING = 1.0  # [m] distance between neighbouring slots
FORMED_TOL = 0.1  # [spacing] every robot this close to its slot: in formation
BROKEN_TOL = 0.5  # [spacing] some robot this far from its slot: out of formation
OUT_TOL = 0.25  # [spacing] a robot further than this is out of formation for the metric
GOAL_RADIUS = 0.5  # [m]
CRUISE_SPEED = 0.3  # [m/s] move-to-goal speed (below v_max so robots can catch up with their slots)
CREEP_SPEED = 0.05  # [m/s] move-to-goal while forming up
FORM_SPEED = 0.4  # [m/s] maintain-formation at full strength
FORM_DEAD_ZONE = 0.02  # [m] maintain-formation dead zone
FORM_CONTROLLED_ZONE = 0.5  # [m] beyond this maintain-formation is ballistic (full speed)
AVOID_SPHERE = 0.6  # [m] avoid-obstacle sphere of influence (surface gap)
AVOID_SAFETY = 0.05  # [m] avoid-obstacle safety margin
AVOID_GAIN = 0.5  # [m/s]
SWIRL_GAIN = 0.3  # [m/s]
NOISE_SPEED = 0.02  # [m/s]
ARENA = (0.0, 30.0, 0.0, 16.0)  # [m] x_min, x_max, y_min, y_max
START = np.array([3.0, 8.0])  # [m] centre of the start area
GOAL = np.array([27.0, 8.0])  # [m]
# (x, y, r) [m] on the way, so every shape must pass some: one on the line START -> GOAL (every shape
# of four has a robot within 0.5 m of that line), a gate whose posts a line of four brushes (its outer
# robots pass 0.45 m from their surfaces), and one on the line again
OBSTACLES = np.array([[10.0, 8.0, 0.5], [16.0, 10.6, 0.5], [16.0, 5.4, 0.5], [22.0, 8.0, 0.5]])

STATES = ("OFF", "FORM_UP", "MOVE_IN_FORMATION", "AT_GOAL")
RELEASERS = ("on", "in_formation", "off", "at_goal", "out_of_formation")
STATES = ("OFF", "FORM_UP", "MOVE_IN_FORMATION", "AT_GOAL")  # the behaviour table's states


def bound_names() -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(states, releasers) the formation task binds."""
    return STATES, RELEASERS


def slot_offsets(shape: str, n: int, spacing: float = SPACING) -> np.ndarray:
    """Slot offsets (n, 2) in the formation frame, robot 0 (the leader) at the origin."""
    if shape not in SHAPES:
        raise UsageError(f"unknown formation shape {shape!r}; choose one of {', '.join(SHAPES)}")
    k = np.arange(n)
    a = spacing / np.sqrt(2.0)
    if shape == "column":
        return np.stack([-k * spacing, np.zeros(n)], 1)
    if shape == "line":
        side = np.where(k % 2 == 1, -1.0, 1.0) * ((k + 1) // 2)  # 0, -1, +1, -2, +2, ...
        return np.stack([np.zeros(n), side * spacing], 1)
    if shape == "wedge":
        rank = (k + 1) // 2
        side = np.where(k % 2 == 1, -1.0, 1.0)  # odd robots to the right, even to the left
        return np.stack([-rank * a, side * rank * a], 1)
    base = np.array([[0.0, 0.0], [-a, -a], [-a, a], [-2 * a, 0.0]])[: min(n, 4)]
    tail = np.stack([-2 * a - np.arange(1, n - 3) * spacing, np.zeros(max(0, n - 4))], 1)
    return np.concatenate([base, tail.reshape(-1, 2)])


def neighbour_parents(offsets: np.ndarray) -> np.ndarray:
    """For each slot the lower-numbered slot nearest to it (robot 0 is its own parent)."""
    parents = np.zeros(len(offsets), dtype=np.intp)
    for i in range(1, len(offsets)):
        parents[i] = int(np.argmin(np.linalg.norm(offsets[:i] - offsets[i], axis=1)))
    return parents


class Formation(TaskSim):
    """A unit of robots that forms up, then travels to GOAL in formation."""

    name = "formation"

    def __init__(self, lts: LTS | None, n_robots: int, rng: np.random.Generator,
                 shape: str = "wedge", reference: str = "unit-centre",
                 spacing: float = SPACING, team: Sequence[tuple[LTS, int]] | None = None,
                 options: SimOptions | None = None) -> None:
        if team is not None and lts is not None:
            raise UsageError("formation takes either one spec or a team of (spec, count), not both")
        if team is None:
            from .registry import shipped_spec  # the default assemblage is the shipped spec file

            team = [(shipped_spec("formation.fsp") if lts is None else lts, n_robots)]
        if sum(int(k) for _, k in team) != n_robots or any(int(k) < 0 for _, k in team):
            raise UsageError(f"the team's counts {[int(k) for _, k in team]} must be >= 0 and add "
                             f"up to the {n_robots} robots")
        if reference not in REFERENCES:
            raise UsageError(f"unknown formation reference {reference!r}; choose one of "
                             f"{', '.join(REFERENCES)}")
        table = {
            "OFF": [(1.0, "stop", {})],
            # FORM_UP creeps on toward the goal, so a slot that falls inside an obstacle moves out.
            "FORM_UP": [self._go(CREEP_SPEED), self._form(), self._avoid(), self._swirl("slot"),
                        (1.0, "repel", {})],
            "MOVE_IN_FORMATION": self._travel(),
            "AT_GOAL": self._travel(),
        }
        assert tuple(table) == STATES, "bound_names() must say what the table binds"
        behaviours = behaviours_from_table(table)
        for member, _ in team:
            check_binding(self.name, member, tuple(behaviours), RELEASERS, subset=True)
        self.shape, self.reference, self.spacing = shape, reference, float(spacing)
        self.offsets = slot_offsets(shape, n_robots, self.spacing)
        self.parents = neighbour_parents(self.offsets)
        pos = START + rng.uniform(-1.5, 1.5, (n_robots, 2))
        super().__init__(Arena(*ARENA, obstacles=OBSTACLES), RobotSpec(), RepulsionGains(), pos, rng,
                         options)
        if self.options.obstacles:
            extra = self.random_obstacles(self.options.obstacles, np.stack([START, GOAL]),
                                          (0.3, 0.6), 3.0)
            self.arena = Arena(*ARENA, obstacles=np.concatenate([OBSTACLES, extra]))
        self.direction = np.array([1.0, 0.0])
        self.errors = np.zeros(n_robots)
        self.formed_at: int | None = None
        self.goal_at: int | None = None
        self.error_sum = 0.0
        self.error_count = 0
        self.out_steps = 0
        self.travel_steps = 0
        self.closest_obstacle = np.inf  # [m] smallest robot-obstacle surface gap while travelling
        bounds = np.cumsum([0] + [int(k) for _, k in team])
        self.groups = [Group(member, np.arange(lo, hi), behaviours, policy=self.releaser_policy())
                       for (member, _), lo, hi in zip(team, bounds[:-1], bounds[1:]) if hi > lo]

    @staticmethod
    def _form() -> tuple:
        return (1.0, "maintain_formation", {"slot": "slot", "speed": FORM_SPEED,
                                            "dead_zone": FORM_DEAD_ZONE,
                                            "controlled_zone": FORM_CONTROLLED_ZONE})

    @staticmethod
    def _avoid() -> tuple:
        return (1.0, "avoid_obstacle", {"sphere": AVOID_SPHERE, "safety": AVOID_SAFETY,
                                        "gain": AVOID_GAIN})

    @staticmethod
    def _go(speed: float) -> tuple:
        return (1.0, "move_to", {"target": "goal_slot", "speed": speed, "dead_zone": 0.0,
                                 "controlled_zone": 1.0})

    @staticmethod
    def _swirl(target: str) -> tuple:
        return (1.0, "swirl", {"target": target, "sphere": AVOID_SPHERE, "gain": SWIRL_GAIN})

    def _travel(self) -> list:
        return [self._go(CRUISE_SPEED), self._form(), self._avoid(),
                self._swirl("goal_slot"),
                (1.0, "noise", {"speed": NOISE_SPEED}), (1.0, "repel", {})]

    def reference_point(self) -> np.ndarray:
        """The point the formation is placed from: unit centre, or the leader's position."""
        return self.pos.mean(axis=0) if self.reference == "unit-centre" else self.pos[0]

    def slots(self) -> np.ndarray:
        """World position (n, 2) of every robot's slot now."""
        h = self.direction
        rot = np.array([[h[0], -h[1]], [h[1], h[0]]])  # formation frame -> world
        if self.reference == "unit-centre":
            rel = self.offsets - self.offsets.mean(axis=0)
            return self.pos.mean(axis=0) + rel @ rot.T
        if self.reference == "leader":
            return self.pos[0] + (self.offsets - self.offsets[0]) @ rot.T
        par = self.parents
        out = self.pos[par] + (self.offsets - self.offsets[par]) @ rot.T
        out[0] = self.pos[0]
        return out

    def perceive(self, pc: Percepts) -> dict[str, np.ndarray]:
        """Team-level releasers from the slot errors; slot and goal-slot targets."""
        ref = self.reference_point()
        to_goal = GOAL - ref
        dist = float(np.linalg.norm(to_goal))
        if dist > 1.0:  # near the goal the heading is held, so the formation does not spin
            self.direction = to_goal / dist
        slots = self.slots()
        self.errors = np.linalg.norm(self.pos - slots, axis=1)
        worst = float(self.errors.max())
        ones = np.ones(self.n, bool)
        rel = {"on": ones, "off": ~ones,
               "in_formation": ones & (worst <= FORMED_TOL * self.spacing),
               "out_of_formation": ones & (worst > BROKEN_TOL * self.spacing),
               "at_goal": ones & (dist <= GOAL_RADIUS)}
        if self.formed_at is None and worst <= FORMED_TOL * self.spacing:
            self.formed_at = self.step_count
        if self.goal_at is None and dist <= GOAL_RADIUS:
            self.goal_at = self.step_count
        if self.formed_at is not None and self.goal_at is None:  # travelling: formed, not arrived
            self.travel_steps += 1
            obs = self.arena.obstacles
            if len(obs):
                gaps = np.linalg.norm(self.pos[:, None] - obs[None, :, :2], axis=2) - obs[:, 2]
                self.closest_obstacle = min(self.closest_obstacle,
                                            float(gaps.min()) - self.robot.radius)
            counted = self.errors[1:] if self.reference != "unit-centre" else self.errors
            self.error_sum += float(counted.sum())
            self.error_count += len(counted)
            self.out_steps += int(worst > OUT_TOL * self.spacing)
        pc.targets["slot"] = slots
        pc.targets["goal_slot"] = GOAL + (slots - ref)
        return rel

    def sample(self) -> dict:
        """Mean slot error now [m]."""
        return {"mean_error": float(self.errors.mean())}

    def metrics(self) -> dict:
        """Mean slot error and percent of time out of formation while travelling (first formed up to
        the goal), the closest pass by an obstacle then, time to goal."""
        counted = max(1, self.travel_steps)
        return {"shape": self.shape, "reference": self.reference, "spacing": self.spacing,
                "mean_position_error": (round(self.error_sum / self.error_count, 6)
                                        if self.error_count else None),
                "percent_out_of_formation": (round(100.0 * self.out_steps / counted, 3)
                                             if self.formed_at is not None else 100.0),
                "formed_after_s": None if self.formed_at is None else round(self.formed_at * self.dt, 3),
                "time_to_goal_s": None if self.goal_at is None else round(self.goal_at * self.dt, 3),
                "travel_s": round(self.travel_steps * self.dt, 3),
                "closest_obstacle_m": (round(self.closest_obstacle, 4)
                                       if np.isfinite(self.closest_obstacle) else None),
                "state_visits": self.state_visits(), "nan_events": self.nan_events,
                "unavoidable_events": self.unavoidable_events}


def build(team, robots: int, rng: np.random.Generator, **params) -> Formation:
    """The registry's formation world: shape, reference, spacing, and a team of specs if mixed."""
    own, options = split_options(params)
    return Formation(None, robots, rng, team=team, options=options, **own)
