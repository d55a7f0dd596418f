"""Homogeneous foraging (paper §3.1): robots wander, acquire red or blue attractors, deliver to bins.

Bindings of the HOM_FOR spec:
  states    OFF stop; WANDER noise + repulsion; ACQUIRE_x Ge & Cui attraction to the nearest visible
            x attractor + repulsion; DELIVER_x attraction to the x bin + repulsion.
  releasers on (true until switch_off), off (only after switch_off), x_visible (a free x attractor
            within SENSOR_RANGE), not_x_visible (none, and not carrying x), x_in_gripper (carrying x),
            close_to_x_bin (carrying x within BIN_RADIUS of the x bin).
An ACQUIRE_x robot touching its attractor grasps it; leaving DELIVER_x by close_to_x_bin drops it in
the bin, where it counts as delivered and stays.

A spec may bind a subset of these names (a specialist that collects one colour), and a team may mix
specs: `Foraging(None, n, rng, team=[(red_lts, 2), (blue_lts, 2)])` (heterogeneous teams).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ...diagnostics import UsageError
from ...model.lts import LTS
from ..kernels import compiled_kernels
from ..nearest import NearestFreeIndex
from ..schemas import Percepts, behaviours_from_table
from ..world import Arena, RepulsionGains, RobotSpec, row_norms
from .base import Group, SimOptions, TaskSim, check_binding, split_options

COLOURS = ("red", "blue")
AREA_PER_ROBOT = 25.0  # [m^2] arena area per robot (the arena grows with the team)
MIN_SIDE = 10.0  # [m] smallest arena side
ATTRACTORS_PER_COLOUR_PER_ROBOT = 10.0  # of each colour per robot: at 2-16 robots a 5-minute run
#                                        delivers at most ~55 % of them (no study arm saturates)
MIN_ATTRACTORS = 10  # of each colour
ATTRACTOR_RADIUS = 0.05  # [m]
SENSOR_RANGE = 3.0  # [m] an attractor within this (centre to centre) is visible
GRASP_MARGIN = 0.05  # [m] gap at which the gripper closes
BIN_RADIUS = 0.6  # [m] delivery area around a bin centre
ALPHA_P = 0.5  # [1/s^2] Ge & Cui position gain α_p (m = 2: force 2α_p·distance)
ALPHA_V = 0.7  # [1/s] Ge & Cui velocity gain α_v (n = 2: force 2α_v·relative speed)
WANDER_SPEED = 0.4  # [m/s]
GIVE_UP_PROGRESS = 0.1  # [m] an ACQUIRE_x robot that gets no closer than this in `give_up` s gives up
GIVE_UP = 30.0  # [s] default give-up time: longer than any approach of an unjammed robot (arena 10 m+)
GIVE_UP_CHECK = 10  # [steps] how often progress toward the attractor is sampled
ROBOT = RobotSpec()  # radius 0.15 m, 0.5 m/s, 1 m/s^2
GAINS = RepulsionGains()  # eta 0.02 m^2/s^2, rho_0 0.5 m
DENSE_QUERY_MAX = 20_000  # robots x attractors below which nearest attractors are found densely

HOM_FOR_SPEC = "hom_for.fsp"  # the paper's HOM_FOR (Table 1), shipped with the package
RELEASERS = ("on", "red_visible", "blue_visible", "off", "red_in_gripper", "not_red_visible",
             "close_to_red_bin", "blue_in_gripper", "not_blue_visible", "close_to_blue_bin")


def default_lts() -> LTS:
    """HOM_FOR as printed in the paper, read from its shipped spec file (one source: specs/hom_for.fsp)."""
    from .registry import shipped_spec

    return shipped_spec(HOM_FOR_SPEC)


def bound_names() -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(states, releasers) the foraging task binds."""
    return tuple(_behaviour_table()), RELEASERS


def _behaviour_table() -> dict:
    repel = (1.0, "repel", {})
    table = {"OFF": [(1.0, "stop", {})],
             "WANDER": [(1.0, "noise", {"speed": WANDER_SPEED}), repel]}
    for c in COLOURS:
        up = c.upper()
        table[f"ACQUIRE_{up}"] = [(1.0, "attract", {"target": c, "alpha_p": ALPHA_P,
                                                    "alpha_v": ALPHA_V}), repel]
        table[f"DELIVER_{up}"] = [(1.0, "attract", {"target": f"{c}_bin", "alpha_p": ALPHA_P,
                                                    "alpha_v": ALPHA_V}), repel]
    return table


def _states_reading(group: Group, colour: str) -> np.ndarray:
    """Bool per state of `group`: a step begun there reads the nearest free `colour` attractor.

    It does when the state enables `colour_visible` or `not_colour_visible`, or when the state itself
    or one a transition away (entered this step, its behaviour uses this step's percepts) is
    ACQUIRE_COLOUR, whose attraction targets that attractor and whose gripper grasps it. A robot in
    any other state would compute a search nobody reads, so it is left out.
    """
    ctl = group.controller
    reads = {f"{colour}_visible", f"not_{colour}_visible"}
    columns = [a for a, r in enumerate(ctl.releasers) if r in reads]
    acquiring = np.array([name == f"ACQUIRE_{colour.upper()}" for name in ctl.state_names])
    nxt = ctl.next_table  # (states, releasers): next state, negative when not enabled
    leads_to = (acquiring[np.maximum(nxt, 0)] & (nxt >= 0)).any(axis=1)
    return ctl.enabled_table[:, columns].any(axis=1) | acquiring | leads_to


class Foraging(TaskSim):
    """Foraging world: robots, red/blue attractors, two colour-coded bins."""

    name = "foraging"
    own_sensing_range = SENSOR_RANGE

    def __init__(self, lts: LTS | None, n_robots: int, rng: np.random.Generator,
                 robot: RobotSpec = ROBOT, gains: RepulsionGains = GAINS,
                 area_per_robot: float = AREA_PER_ROBOT,
                 team: Sequence[tuple[LTS, int]] | None = None,
                 attractors_per_colour_per_robot: float = ATTRACTORS_PER_COLOUR_PER_ROBOT,
                 options: SimOptions | None = None, give_up: float = GIVE_UP) -> None:
        behaviours = behaviours_from_table(_behaviour_table())
        if team is None:
            team = [(default_lts() if lts is None else lts, n_robots)]
        elif lts is not None:
            raise UsageError("foraging takes either one spec or a team of (spec, count), not both")
        if any(int(k) < 0 for _, k in team) or sum(int(k) for _, k in team) != n_robots:
            raise UsageError(f"the team's counts {[int(k) for _, k in team]} must be >= 0 and add "
                             f"up to the {n_robots} robots")
        for member, _ in team:
            check_binding(self.name, member, tuple(behaviours), RELEASERS, subset=True)
        side = max(MIN_SIDE, float(np.sqrt(n_robots * area_per_robot)))
        arena = Arena(0.0, side, 0.0, side)
        # m of each colour: the metric `attractors` counts both colours, 2m
        m = max(MIN_ATTRACTORS, round(attractors_per_colour_per_robot * n_robots))
        margin = 1.0
        # Bins in opposite corners; robots start in a block round the centre.
        self.bins = {"red": np.array([margin, margin]), "blue": np.array([side - margin, side - margin])}
        pos = rng.uniform(side * 0.3, side * 0.7, (n_robots, 2))
        super().__init__(arena, robot, gains, pos, rng, options)
        self.attractors = {c: rng.uniform(margin, side - margin, (m, 2)) for c in COLOURS}
        if self.options.obstacles:  # clear of the bins and the start block; attractors moved out
            centre = np.array([[side / 2, side / 2]])
            obs = self.random_obstacles(self.options.obstacles,
                                        np.concatenate([centre, [self.bins[c] for c in COLOURS]]),
                                        (0.3, 0.8), max(BIN_RADIUS, 0.2 * side) + robot.radius)
            self.arena = Arena(0.0, side, 0.0, side, obstacles=obs)
            for c in COLOURS:
                self.attractors[c] = self._outside(self.attractors[c], obs)
        # 0 free, 1 carried, 2 delivered
        self.attractor_status = {c: np.zeros(m, dtype=np.int8) for c in COLOURS}
        self.carrying = np.full(n_robots, -1, dtype=np.intp)  # attractor index carried, -1 none
        self.carrying_colour = np.full(n_robots, -1, dtype=np.int8)  # index into COLOURS
        self.switched_on = np.ones(n_robots, dtype=bool)
        self.delivered = {c: 0 for c in COLOURS}
        self.delivered_by = np.zeros(n_robots, dtype=np.int64)  # attractors each robot delivered
        self._nearest: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        # attractor trees kept across steps; answers remembered per robot
        self._index = {c: NearestFreeIndex(n_robots) for c in COLOURS}
        # robots are dealt to the team's specs in order: rows [0, k0) run the first, and so on
        bounds = np.cumsum([0] + [int(k) for _, k in team])
        self.groups = [Group(member, np.arange(lo, hi), behaviours, policy=self.releaser_policy())
                       for (member, _), lo, hi in zip(team, bounds[:-1], bounds[1:]) if hi > lo]
        self._reading = [{c: _states_reading(g, c) for c in COLOURS} for g in self.groups]
        self._bin_targets = {c: np.broadcast_to(self.bins[c], (n_robots, 2)) for c in COLOURS}
        # per group and state: the colour index its robots acquire, or -1 (ACQUIRE_x of no colour)
        self._acquires = [np.array([COLOURS.index(name[8:].lower())
                                    if name in (f"ACQUIRE_{c.upper()}" for c in COLOURS) else -1
                                    for name in g.controller.state_names], dtype=np.int8)
                          for g in self.groups]
        self._whole = len(self.groups) == 1 and self.groups[0].covers_all  # one group, rows 0..n-1
        if self._whole:  # per colour and state: a step begun there does not read the search
            self._not_reading = ~np.array([self._reading[0][c] for c in COLOURS])
        self._colour_column = np.arange(len(COLOURS), dtype=np.int8)[:, None]
        self._bin_x = np.array([self.bins[c][0] for c in COLOURS])
        self._bin_y = np.array([self.bins[c][1] for c in COLOURS])
        self._releaser_names = [(f"{c}_visible", f"not_{c}_visible", f"{c}_in_gripper",
                                 f"close_to_{c}_bin", f"{c}_bin") for c in COLOURS]
        self._all_rows = np.arange(n_robots)
        self._sample_names = tuple(f"delivered_{c}" for c in COLOURS)  # sample()'s keys
        self._nearest_stack: np.ndarray | None = None  # (colours, n) nearest attractors, when stacked
        self._reach = self.robot.radius + ATTRACTOR_RADIUS + GRASP_MARGIN  # grasping distance
        if not (np.isfinite(give_up) and give_up >= 0):
            raise UsageError(f"give_up must be a finite number of seconds >= 0, got {give_up!r}")
        self.give_up_steps = int(round(give_up / self.dt))  # 0: never give up (the paper's HOM_FOR)
        self.give_ups = 0  # times an ACQUIRE_x robot gave up (an attribute: the metrics keep their keys)
        # per robot and colour: closest approach of this acquisition, the step it was made, and
        # the step until which the robot ignores the colour after giving up
        self._best = np.full((n_robots, len(COLOURS)), np.inf)
        self._since = np.zeros((n_robots, len(COLOURS)), dtype=np.int64)
        self._ignore_until = np.zeros((n_robots, len(COLOURS)), dtype=np.int64)
        self._ignoring_ends = 0  # the step after which no robot ignores any colour

    def _outside(self, pts: np.ndarray, obs: np.ndarray) -> np.ndarray:
        """`pts` with each point inside an obstacle (plus a robot radius) pushed out radially."""
        for x, y, r in obs:
            d = pts - (x, y)
            dist = np.linalg.norm(d, axis=1)
            inside = dist < r + self.robot.radius + ATTRACTOR_RADIUS
            away = d[inside] / np.maximum(dist[inside], 1e-9)[:, None]
            pts[inside] = np.array([x, y]) + away * (r + 2 * self.robot.radius + ATTRACTOR_RADIUS)
        return pts

    def switch_off(self, rows: np.ndarray | None = None) -> None:
        """Make `off` true (and `on` false) for the given robots, all by default."""
        self.switched_on[slice(None) if rows is None else rows] = False

    def _robots_reading(self, colour: str) -> np.ndarray | None:
        """Robots whose step reads the `colour` attractor search (None: all of them)."""
        if self._whole:
            mask = self._reading[0][colour].take(self.groups[0].controller.states)
            return None if mask.all() else mask.nonzero()[0]
        rows = [g.rows[reading[colour].take(g.controller.states)]
                for g, reading in zip(self.groups, self._reading)]
        rows = np.concatenate(rows) if rows else np.zeros(0, dtype=np.intp)
        return None if len(rows) == self.n else rows

    def _nearest_free(self, colour: str, rows: np.ndarray | None = None
                      ) -> tuple[np.ndarray, np.ndarray]:
        """Per robot: index of the nearest free attractor of `colour` (-1 if none) and its distance
        (inf when none lies within SENSOR_RANGE and the search was bounded). Only `rows` are searched
        (all by default); the others get (-1, inf)."""
        if rows is not None:
            idx, dist = np.full(self.n, -1, dtype=np.intp), np.full(self.n, np.inf)
            if len(rows):
                idx[rows], dist[rows] = self._search_free(colour, self.pos.take(rows, axis=0), rows)
            return idx, dist
        return self._search_free(colour, self.pos, self._all_rows)

    def _search_free(self, colour: str, pos: np.ndarray, robots: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray]:
        """Nearest free `colour` attractor of robots `robots` at `pos`: (index or -1, distance or inf)."""
        is_free = self.attractor_status[colour] == 0
        free = is_free.nonzero()[0]
        if len(free) == 0:
            return np.full(len(pos), -1), np.full(len(pos), np.inf)
        if len(free) * len(pos) <= DENSE_QUERY_MAX:
            pts = self.attractors[colour].take(free, axis=0)
            d = row_norms(pos[:, None, :] - pts[None])
            # the first nearest, and its distance (the minimum is the value argmin points at)
            return free.take(d.argmin(axis=1)), d.min(axis=1)
        # Only visibility matters: a bounded query is much cheaper; misses come back as (-1, inf).
        return self._index[colour].query(self.attractors[colour], is_free, pos,
                                         SENSOR_RANGE * 1.0001, robots)

    def _nearest_all_dense(self) -> tuple[np.ndarray, np.ndarray] | None:
        """What _nearest_free(c, _robots_reading(c)) gives for every colour c, as (index, distance)
        arrays of shape (colours, n), from one distance matrix of every robot to every free
        attractor; None unless one group drives all robots and every colour's search would be dense
        for all robots (small teams: fewer numpy calls).

        Rows are independent, so searching every robot and then blanking those that do not read a
        colour to (-1, inf) is what searching the readers alone gives."""
        if not self._whole:
            return None
        free = [(self.attractor_status[c] == 0).nonzero()[0] for c in COLOURS]
        sizes = [len(f) for f in free]
        if min(sizes) == 0 or max(sizes) * self.n > DENSE_QUERY_MAX:
            return None
        pts = np.concatenate([self.attractors[c].take(f, axis=0) for c, f in zip(COLOURS, free)])
        skip = self._not_reading.take(self.groups[0].controller.states, axis=1)
        # |robot - point| column by column: sqrt(dx² + dy²), the bits of np.linalg.norm
        dx = self.pos[:, 0, None] - pts[:, 0]
        dx *= dx
        dy = self.pos[:, 1, None] - pts[:, 1]
        dy *= dy
        dx += dy
        d = np.sqrt(dx, out=dx)
        idx = np.empty((len(COLOURS), self.n), dtype=np.intp)
        dist = np.empty((len(COLOURS), self.n))
        lo = 0
        for ci, f in enumerate(free):
            dc = d[:, lo:lo + len(f)]
            lo += len(f)
            f.take(dc.argmin(axis=1), out=idx[ci])
            np.minimum.reduce(dc, axis=1, out=dist[ci])  # the value argmin points at
        if np.count_nonzero(skip):
            idx[skip] = -1
            dist[skip] = np.inf
        return idx, dist

    def perceive(self, pc: Percepts) -> dict[str, np.ndarray]:
        """Releasers from what each robot sees (after any give-up); targets: attractors and bins."""
        rel = self._perceive(pc)
        return self._apply_give_up(rel) if self.give_up_steps else rel

    def _acquiring(self) -> np.ndarray:
        """Per robot: the colour index its current state acquires, or -1."""
        if self._whole:
            return self._acquires[0].take(self.groups[0].controller.states)
        acquiring = np.full(self.n, -1, dtype=np.int8)
        for g, acquires in zip(self.groups, self._acquires):
            acquiring[g.rows] = acquires.take(g.controller.states)
        return acquiring

    def _apply_give_up(self, rel: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """The give-up releaser: an ACQUIRE_x robot that came no GIVE_UP_PROGRESS closer to its x
        attractor in `give_up` seconds (jammed round it by teammates, orbiting it on a unicycle) sees
        no x attractor for the next `give_up` seconds, so not_x_visible sends it back to WANDER.
        Progress is sampled every GIVE_UP_CHECK steps (the check is cheap beside the step then)."""
        now = self.step_count
        if now % GIVE_UP_CHECK == 0:
            self._check_progress(now)
        if now < self._ignoring_ends:
            for ci, c in enumerate(COLOURS):
                ignoring = self._ignore_until[:, ci] > now
                if np.count_nonzero(ignoring):
                    visible = rel[f"{c}_visible"] & ~ignoring
                    rel[f"{c}_visible"] = visible
                    rel[f"not_{c}_visible"] = ~(visible | (self.carrying_colour == ci))
        return rel

    def _check_progress(self, now: int) -> None:
        """Record each acquiring robot's closest approach; start ignoring for those that made none."""
        acquiring = self._acquiring()
        for ci, c in enumerate(COLOURS):
            dist = self._nearest[c][1]
            mine = acquiring == ci
            best, since = self._best[:, ci], self._since[:, ci]
            better = ~mine | (dist < best - GIVE_UP_PROGRESS)
            best[better] = np.where(mine[better], dist[better], np.inf)
            since[better] = now
            stuck = mine & (now - since >= self.give_up_steps)
            if np.count_nonzero(stuck):
                self.give_ups += int(np.count_nonzero(stuck))
                self._ignore_until[stuck, ci] = now + self.give_up_steps
                self._ignoring_ends = now + self.give_up_steps
                best[stuck] = np.inf
                since[stuck] = now

    def _perceive(self, pc: Percepts) -> dict[str, np.ndarray]:
        """Releasers from what each robot sees; targets: nearest attractors and the bins."""
        if self.sensors.perfect:
            kernel = compiled_kernels()
            if kernel is not None:  # the dense search and its releasers in one compiled loop
                rel = self._perceive_compiled(kernel, pc)
                if rel is not None:
                    return rel
            else:
                found = self._nearest_all_dense()
                if found is not None:
                    return self._perceive_all(pc, *found)
        self._nearest_stack = None
        rel = {"on": self.switched_on, "off": ~self.switched_on}
        for ci, c in enumerate(COLOURS):
            idx, dist = self._nearest_free(c, self._robots_reading(c))
            self._nearest[c] = (idx, dist)
            visible = dist <= SENSOR_RANGE
            carrying = self.carrying_colour == ci
            seen = None
            if not self.sensors.perfect:
                seen, visible = self.look(c, self.attractors[c][np.maximum(idx, 0)], visible,
                                          SENSOR_RANGE)
            rel[f"{c}_visible"] = visible
            rel[f"not_{c}_visible"] = ~(visible | carrying)
            rel[f"{c}_in_gripper"] = carrying
            # only robots carrying x can be close_to_x_bin, so only they are measured
            held = carrying.nonzero()[0]
            close = np.zeros(self.n, dtype=bool)
            if len(held):  # sqrt(dx² + dy²) <= BIN_RADIUS, the bits of np.linalg.norm
                bx, by = self.bins[c]
                dx = self.pos[:, 0].take(held) - bx
                dy = self.pos[:, 1].take(held) - by
                dx *= dx
                dy *= dy
                dx += dy
                close[held] = np.sqrt(dx, out=dx) <= BIN_RADIUS
            rel[f"close_to_{c}_bin"] = close
            target = self.pos.copy()
            target[visible] = (self.attractors[c][idx[visible]] if seen is None else seen[visible])
            pc.targets[c] = target
            pc.targets[f"{c}_bin"] = self._bin_targets[c]
        return rel

    def _per_colour(self) -> tuple[tuple[np.ndarray, ...], tuple[np.ndarray, ...]]:
        """(attractor positions, attractor statuses) of every colour, as the compiled loops take them."""
        return (tuple(map(self.attractors.__getitem__, COLOURS)),
                tuple(map(self.attractor_status.__getitem__, COLOURS)))

    def _perceive_compiled(self, kernel, pc: Percepts) -> dict[str, np.ndarray] | None:
        """_nearest_all_dense then _perceive_all by the compiled loops' `kernel` (the same arrays),
        or None where _nearest_all_dense gives None (perceive then goes the general way)."""
        if not self._whole:
            return None
        ok, idx, dist, *found = kernel.forage_percepts(
            np.ascontiguousarray(self.pos), *self._per_colour(), self._not_reading,
            self.groups[0].controller.states, self.carrying_colour, self._bin_x, self._bin_y,
            SENSOR_RANGE, BIN_RADIUS, DENSE_QUERY_MAX)
        return self._releasers(pc, idx, dist, *found) if ok else None

    def _perceive_all(self, pc: Percepts, idx: np.ndarray, dist: np.ndarray
                      ) -> dict[str, np.ndarray]:
        """perceive() of perfect sensors from (colours, n) nearest-attractor arrays: every colour's
        releasers in one array each (its rows are the colours'), the same values."""
        visible = dist <= SENSOR_RANGE
        carrying = self.carrying_colour == self._colour_column  # (colours, n)
        not_visible = ~(visible | carrying)
        close = np.zeros(carrying.shape, dtype=bool)
        held = (self.carrying_colour >= 0).nonzero()[0]
        if len(held):  # |robot - its colour's bin| <= BIN_RADIUS, the bits of np.linalg.norm
            colour = self.carrying_colour.take(held)
            dx = self.pos[:, 0].take(held) - self._bin_x.take(colour)
            dy = self.pos[:, 1].take(held) - self._bin_y.take(colour)
            dx *= dx
            dy *= dy
            dx += dy
            close[colour, held] = np.sqrt(dx, out=dx) <= BIN_RADIUS
        targets = []
        for ci, c in enumerate(COLOURS):  # the nearest visible attractor, else the robot itself
            target = self.pos.copy()
            seen = visible[ci]
            target[seen] = self.attractors[c].take(idx[ci][seen], axis=0)
            targets.append(target)
        return self._releasers(pc, idx, dist, visible, not_visible, carrying, close, targets)

    def _releasers(self, pc, idx, dist, visible, not_visible, carrying, close, targets) -> dict:
        """The releaser arrays by name from the per-colour rows (both perceive paths make the same
        rows), with each colour's nearest attractor and targets recorded on the way."""
        rel = {"on": self.switched_on, "off": ~self.switched_on}
        self._nearest_stack = idx  # every colour's nearest attractor, one row each (after_move)
        for ci, c in enumerate(COLOURS):
            self._nearest[c] = (idx[ci], dist[ci])
            names = self._releaser_names[ci]
            rel[names[0]], rel[names[1]] = visible[ci], not_visible[ci]
            rel[names[2]], rel[names[3]] = carrying[ci], close[ci]
            pc.targets[c] = targets[ci]
            pc.targets[names[4]] = self._bin_targets[c]
        return rel

    def on_transition(self, group: Group, rows: np.ndarray, old: list[str], new: list[str]) -> None:
        """Leaving DELIVER_x drops the carried attractor in the bin."""
        for r, o in zip(rows, old):
            if o.startswith("DELIVER_") and self.carrying[r] >= 0:
                c = COLOURS[self.carrying_colour[r]]
                k = self.carrying[r]
                self.attractor_status[c][k] = 2
                self.attractors[c][k] = self.bins[c]
                self.delivered[c] += 1
                self.delivered_by[r] += 1
                self.carrying[r] = -1
                self.carrying_colour[r] = -1

    def after_move(self) -> None:
        """ACQUIRE_x robots grasp the x attractor they touch; carried attractors move with robots."""
        kernel = compiled_kernels() if self._whole and len(self._nearest) == len(COLOURS) else None
        if kernel is not None:  # the same rule in one compiled loop
            nearest = self._nearest_stack
            if nearest is None:
                nearest = np.array([self._nearest[c][0] for c in COLOURS])
            kernel.grasp(self._acquires[0], self.groups[0].controller.states, self.carrying,
                         self.carrying_colour, nearest, np.ascontiguousarray(self.pos),
                         *self._per_colour(), self._reach)
            return
        acquiring = self._acquiring()
        reach = self.robot.radius + ATTRACTOR_RADIUS + GRASP_MARGIN
        free_hand = self.carrying < 0
        for ci, c in enumerate(COLOURS):
            idx, _ = self._nearest.get(c, (None, None))
            if idx is None:
                continue
            cand = ((acquiring == ci) & free_hand & (idx >= 0)).nonzero()[0]
            if len(cand):
                d = row_norms(self.pos.take(cand, axis=0)
                              - self.attractors[c].take(idx.take(cand), axis=0))
                cand = cand[d <= reach]
                if len(cand) > 1:  # one attractor, one robot: the lowest robot index wins a tie
                    _, first = np.unique(idx[cand], return_index=True)
                    cand = cand[first]
                for r in cand:
                    k = idx[r]
                    if self.attractor_status[c][k] == 0:
                        self.attractor_status[c][k] = 1
                        self.carrying[r] = k
                        self.carrying_colour[r] = ci
                        free_hand[r] = False  # free_hand stays self.carrying < 0
            held = (self.carrying_colour == ci).nonzero()[0]
            if len(held):
                self.attractors[c][self.carrying[held]] = self.pos[held]

    def sample(self) -> dict:
        """Deliveries so far per colour."""
        return dict(zip(self._sample_names, map(self.delivered.__getitem__, COLOURS)))

    def metrics(self) -> dict:
        """delivered per colour, state visits, NaN and saturation counts."""
        total = sum(len(s) for s in self.attractor_status.values())
        return {"delivered": dict(self.delivered), "attractors": total,
                "delivered_fraction": round(sum(self.delivered.values()) / total, 4),
                "state_visits": self.state_visits(),
                "nan_events": self.nan_events, "unavoidable_events": self.unavoidable_events}


def build(team, robots: int, rng: np.random.Generator, **params) -> Foraging:
    """The registry's foraging world: robot and gain parameters, attractors per colour per robot."""
    own, options = split_options(params)
    robot = RobotSpec(**{k: own.pop(k, getattr(ROBOT, k)) for k in ("radius", "v_max", "a_max")})
    gains = RepulsionGains(**{k: own.pop(k, getattr(GAINS, k)) for k in ("eta", "rho_0")})
    per_robot = own.pop("attractors_per_colour_per_robot", ATTRACTORS_PER_COLOUR_PER_ROBOT)
    give_up = own.pop("give_up", GIVE_UP)
    if own:
        raise UsageError(f"foraging has no parameter {', '.join(own)}")
    team = None if team is None else [(default_lts() if lts is None else lts, k) for lts, k in team]
    return Foraging(None, robots, rng, robot=robot, gains=gains, team=team,
                    attractors_per_colour_per_robot=per_robot, options=options, give_up=give_up)
