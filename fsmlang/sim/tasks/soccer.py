"""Robot soccer (paper §3.2) on the SoccerBots field: two teams of five, sector-restricted players.

The paper's team (specs/soccer_goalkeeper.fsp, specs/soccer_forward.fsp, read from the files): a goal
keeper and four field players running FORWARD (forward, outside left, outside right, centre half),
each restricted to its sectors (sectors.py): its releasers see the ball only inside its sectors and
every target it steers to is clamped into its sector rectangle. Any spec binding a subset of STATES
and RELEASERS plays any role (specs/soccer_passer.fsp adds passing).

States. OFF stop; WANDER hover round the sector's home point; GO_TO_BALL Ge & Cui attraction to the
ball (tracking its velocity); BEHIND_BALL attraction to a point behind the ball on the line from the
opponent goal, then onto it; DEFEND half way between ball and own goal centre; PASS lines up behind
the ball on the line from the chosen receiver; RECEIVE goes to the point of the ball's path nearest it.
Kicks: a robot within KICK_REACH kicks in BEHIND_BALL and GO_TO_BALL at the goal when lined up (a
GO_TO_BALL that ends in hit_ball, the keeper's, clears at a loose angle), in PASS to its receiver.
Releasers. ball_visible: ball in the player's sectors (the keeper: ball in play); close_to_ball: ball
within CLOSE_TO_BALL and the player between the ball and the opponent goal (the paper's condition);
ball_close: ball in the sectors, or within KEEPER_ALERT of the keeper's goal; hit_ball: kicked last
step; mate_open: has the ball, no shot (far or lane blocked) and a teammate nearer the goal with a
clear lane (the paper's passing rule); pass_coming: a pass to this robot is rolling; ball_lost: not
holding the ball and not awaited by a pass. on is always true, off never. Every perceived ball
position carries the sensor noise and needs the field of view.
"""

from __future__ import annotations

import numpy as np

from ...diagnostics import UsageError
from ...model.lts import LTS
from ..schemas import Percepts, behaviours_from_table
from ..world import Arena
from .base import Group, TaskSim, check_binding
from .sectors import FIELD_LENGTH, FIELD_WIDTH, ROLES, in_sectors, team_frame, world_rectangles
from .soccer_ball import BallPhysics
from .soccer_rules import (
    ALPHA_P,
    ALPHA_V,
    BALL_DECEL,
    BALL_RADIUS,
    BALL_RESTITUTION,
    BEHAVIOURS,
    BEHIND_OFFSET,
    CLEAR,
    CLOSE_TO_BALL,
    DT,
    FORWARD_SPEC,
    GAINS,
    GOAL_HALF_WIDTH,
    HOLD_REACH,
    HOME,
    HOME_SPEED,
    KEEPER_ALERT,
    KEEPER_SPEC,
    KICK_ALIGN,
    KICK_REACH,
    KICK_SPEED,
    LANE_CLEARANCE,
    LOST_REACH,
    MATCH_TIME,
    NO_KICK,
    NOISE_SPEED,
    PASS_KICK,
    PASS_RANGE,
    PASSER_SPEC,
    PUSH_RESTITUTION,
    RELEASERS,
    ROBOT,
    SHOT,
    SHOT_RANGE,
    STALL_TIME,
    STATES,
    TEAM_NAMES,
    WALL_BAND,
    kick_kinds,
    lane_blocked,
    paper_team,
    unit_rows,
)
from .soccer_tactics import Tactics

__all__ = [
    "Soccer",
    "build",
    "ALPHA_P",
    "ALPHA_V",
    "BALL_DECEL",
    "BALL_RADIUS",
    "BALL_RESTITUTION",
    "BEHAVIOURS",
    "BEHIND_OFFSET",
    "CLEAR",
    "CLOSE_TO_BALL",
    "DT",
    "FORWARD_SPEC",
    "GAINS",
    "GOAL_HALF_WIDTH",
    "HOLD_REACH",
    "HOME",
    "HOME_SPEED",
    "KEEPER_ALERT",
    "KEEPER_SPEC",
    "KICK_ALIGN",
    "KICK_REACH",
    "KICK_SPEED",
    "LANE_CLEARANCE",
    "LOST_REACH",
    "MATCH_TIME",
    "NOISE_SPEED",
    "NO_KICK",
    "PASSER_SPEC",
    "PASS_KICK",
    "PASS_RANGE",
    "PUSH_RESTITUTION",
    "RELEASERS",
    "ROBOT",
    "SHOT",
    "SHOT_RANGE",
    "STALL_TIME",
    "STATES",
    "TEAM_NAMES",
    "WALL_BAND",
    "kick_kinds",
    "lane_blocked",
    "paper_team",
    "unit_rows",
]


def build(team, robots: int, rng: np.random.Generator, opponent: str = "same", **params):
    """A match. `team`: [(LTS, count)] dealt over one side's five roles in ROLES order (goal keeper
    first), or over all ten robots (west's five, then east's); None is the paper's team. With five,
    `opponent` "same" gives the east that team too, "paper" the paper's team."""
    from .base import split_options

    own, options = split_options(params)
    if own:
        raise UsageError(f"soccer has no parameter {', '.join(own)}")
    if robots != 2 * len(ROLES):
        raise UsageError(f"soccer is played by two teams of five: robots must be {2 * len(ROLES)}, "
                         f"got {robots}")
    dealt = paper_team() if team is None else [lts for lts, k in team for _ in range(int(k))]
    if len(dealt) == len(ROLES):
        if opponent not in ("same", "paper"):
            raise UsageError(f"soccer opponent must be 'same' or 'paper', got {opponent!r}")
        dealt = dealt + (dealt if opponent == "same" else paper_team())
    if len(dealt) != 2 * len(ROLES):
        raise UsageError(f"a soccer team deals its specs over the {len(ROLES)} roles ({', '.join(ROLES)})"
                         f" or over all ten players, not {len(dealt)}")
    return Soccer(dealt, rng, options)


class Soccer(Tactics, BallPhysics, TaskSim):
    """A match: ten robots, one ball, goals at both ends; goals, shots, passes, possession, stalls."""

    name = "soccer"
    dt = DT

    def __init__(self, specs: list[LTS] | None, rng: np.random.Generator, options=None) -> None:
        specs = paper_team() * 2 if specs is None else list(specs)
        behaviours = behaviours_from_table(BEHAVIOURS)
        for lts in {id(x): x for x in specs}.values():
            check_binding(self.name, lts, STATES, RELEASERS, subset=True)
        arena = Arena(-FIELD_LENGTH / 2, FIELD_LENGTH / 2, -FIELD_WIDTH / 2, FIELD_WIDTH / 2)
        self.team = np.repeat([0, 1], len(ROLES))
        self.role = np.tile(np.arange(len(ROLES)), 2)
        self.home = team_frame(HOME[self.role], self.team)
        super().__init__(arena, ROBOT, GAINS, self._kickoff_positions(rng), rng, options)
        self.facing = np.where(self.team[:, None] == 0, [1.0, 0.0], [-1.0, 0.0])  # toward +-x
        if self.options.obstacles:
            obs = self.random_obstacles(self.options.obstacles,
                                        np.concatenate([self.home, [[0.0, 0.0]]]), (0.04, 0.08), 0.15)
            self.arena = Arena(arena.x_min, arena.x_max, arena.y_min, arena.y_max, obstacles=obs)
        self.lo, self.hi = world_rectangles(self.team, self.role)
        self.own_goal = np.stack([np.where(self.team == 0, -FIELD_LENGTH / 2, FIELD_LENGTH / 2),
                                  np.zeros(self.n)], 1)
        self.opp_goal = -self.own_goal
        self.keeper = self.role == ROLES.index("goalkeeper")
        self.ball = np.zeros(2)
        self.ball_vel = np.zeros(2)
        self.kicked = np.zeros(self.n, dtype=bool)
        self.pass_target = np.full(self.n, -1, dtype=np.intp)
        self.goals = [0, 0]
        self.kicks = [0, 0]
        self.shots = [0, 0]
        self.passes = [0, 0]
        self.passes_completed = [0, 0]
        self.pending_pass: tuple[int, int] | None = None  # (passer, receiver) while the ball travels
        self.possession_steps = [0, 0]
        self.outside_time = np.zeros(self.n)
        self.wall_steps = 0
        self.restarts = 0
        self.stalled = 0.0
        # robots are grouped by spec (one controller per distinct spec), in robot order
        by_spec: dict[int, list[int]] = {}
        for r, lts in enumerate(specs):
            by_spec.setdefault(id(lts), []).append(r)
        self.groups = [Group(specs[rows[0]], np.array(rows), behaviours, policy=self.releaser_policy())
                       for rows in by_spec.values()]
        self._kinds = []
        self._state_time = [np.zeros((len(g.rows), len(g.controller.state_names))) for g in self.groups]
        for g in self.groups:
            ctl = g.controller
            hit = ctl.enabled_table[:, ctl.releasers.index("hit_ball")] if "hit_ball" in \
                ctl.releasers else np.zeros(len(ctl.state_names), bool)
            self._kinds.append(kick_kinds(ctl.state_names, hit))

    def teams_of_robots(self) -> list[str]:
        """West's five, then east's (TEAM_NAMES)."""
        return [TEAM_NAMES[int(t)] for t in self.team]

    def _kickoff_positions(self, rng: np.random.Generator) -> np.ndarray:
        return self.home + rng.normal(0.0, 0.02, self.home.shape)

    # ---- perception ----------------------------------------------------------------------------
    def perceive(self, pc: Percepts) -> dict[str, np.ndarray]:
        """Releasers per robot (their meaning depends on the role) and the steering targets."""
        # each robot's view of the ball: where it reports it, and whether it detects it at all
        seen, in_view = self.look("ball", np.broadcast_to(self.ball, self.pos.shape),
                                  reach=float(np.hypot(FIELD_LENGTH, FIELD_WIDTH)))
        dist = np.linalg.norm(self.pos - seen, axis=1)
        gap = dist - ROBOT.radius - BALL_RADIUS
        ball_in_sector = in_sectors(seen, self.lo, self.hi) & in_view
        near_goal = np.linalg.norm(seen - self.own_goal, axis=1) <= KEEPER_ALERT
        u = unit_rows(self.opp_goal - seen)  # ball -> opponent goal, per robot
        # the paper's BEHIND_BALL condition: close to the ball, between it and the opponent goal
        between = np.einsum("ij,ij->i", self.pos - seen, u) > 0
        awaiting = np.zeros(self.n, bool)
        if self.pending_pass is not None:
            awaiting[self.pending_pass[1]] = True
        self.pass_target[gap > LOST_REACH] = -1  # a receiver is kept only while the ball is near
        mate_open = self._mate_open(gap, seen)
        rel = {
            "on": np.ones(self.n, bool), "off": np.zeros(self.n, bool),
            "ball_visible": np.where(self.keeper, in_view, ball_in_sector),
            "close_to_ball": (dist <= CLOSE_TO_BALL) & between & in_view
            & in_sectors(seen, self.lo, self.hi, CLOSE_TO_BALL),
            "ball_close": ball_in_sector | (self.keeper & near_goal & in_view),
            "hit_ball": self.kicked.copy(),
            "mate_open": mate_open,
            "pass_coming": awaiting & (np.linalg.norm(self.ball_vel) > 0.05),
            "ball_lost": (gap > LOST_REACH) & ~awaiting,
        }
        self.kicked[:] = False

        # Targets stay a robot radius inside the sectors, so a robot holding one stays inside too.
        def clamp(p: np.ndarray) -> np.ndarray:
            return np.clip(p, self.lo + ROBOT.radius, self.hi - ROBOT.radius)

        pc.targets["ball"] = clamp(seen)
        pc.target_vel["ball"] = np.where(ball_in_sector[:, None], self.ball_vel, 0.0)
        for name, aim in (("behind_ball", u), ("pass_spot", self._pass_direction(seen, u))):
            wanted = self._behind(seen, aim)
            pc.targets[name] = clamp(wanted)
            inside = in_sectors(wanted, self.lo, self.hi)  # a clamped target stands still
            pc.target_vel[name] = np.where(inside[:, None], self.ball_vel, 0.0)
        v = unit_rows(self.ball_vel[None])[0]
        along = np.maximum(0.0, (self.pos - seen) @ v)
        pc.targets["intercept"] = clamp(seen + along[:, None] * v)
        pc.targets["defend"] = clamp(0.5 * (seen + self.own_goal))
        pc.targets["home"] = self.home
        return rel

    def after_move(self) -> None:
        """Kicks, robot-ball contacts, rolling, bounces, goals, passes, possession and sector time."""
        self._kick()
        self._contacts()
        self._roll()
        self.outside_time += self.dt * ~in_sectors(self.pos, self.lo, self.hi)
        for g, t in zip(self.groups, self._state_time):
            t[np.arange(len(g.rows)), g.controller.states] += self.dt
        d = np.linalg.norm(self.pos - self.ball, axis=1)
        k = int(np.argmin(d))
        if d[k] <= ROBOT.radius + BALL_RADIUS + HOLD_REACH:
            self.possession_steps[int(self.team[k])] += 1
            self._resolve_pass(k)
        y_gap = FIELD_WIDTH / 2 - abs(self.ball[1]) - BALL_RADIUS
        x_gap = FIELD_LENGTH / 2 - abs(self.ball[0]) - BALL_RADIUS
        if min(y_gap, x_gap) <= WALL_BAND:
            self.wall_steps += 1

    def _restart(self) -> None:
        """Ball to the centre, robots to their kick-off points, controllers to their start (traced)."""
        self.restarts += 1
        self.stalled = 0.0
        self.ball = np.zeros(2)
        self.ball_vel = np.zeros(2)
        self.pos = self._kickoff_positions(self.rng)
        self.vel = np.zeros_like(self.vel)
        self.facing = np.where(self.team[:, None] == 0, [1.0, 0.0], [-1.0, 0.0])  # toward +-x
        self.kicked[:] = False
        self.pass_target[:] = -1
        self.pending_pass = None
        self.reset_controllers()

    def sample(self) -> dict:
        """Goals of each team so far."""
        return {"goals_west": self.goals[0], "goals_east": self.goals[1]}

    def _state_fractions(self, state: str) -> dict[str, float]:
        """Per team, the share of its field players' time spent in `state`."""
        spent, total = [0.0, 0.0], [0.0, 0.0]
        for g, t in zip(self.groups, self._state_time):
            col = g.controller.state_names.index(state) if state in g.controller.state_names else None
            for i, r in enumerate(g.rows):
                if self.keeper[r]:
                    continue
                total[self.team[r]] += t[i].sum()
                spent[self.team[r]] += t[i, col] if col is not None else 0.0
        return {TEAM_NAMES[k]: round(spent[k] / total[k], 4) if total[k] else 0.0 for k in (0, 1)}

    def metrics(self) -> dict:
        """Goals, shots, kicks, passes, possession, stall measures and sector time per team."""
        total = max(1, self.step_count)
        outside = {TEAM_NAMES[t]: {ROLES[int(self.role[i])]: round(float(self.outside_time[i]), 3)
                                   for i in np.nonzero(self.team == t)[0]} for t in (0, 1)}
        def by_team(xs: list[int]) -> dict[str, int]:
            return dict(zip(TEAM_NAMES, (int(x) for x in xs)))

        return {"goals": by_team(self.goals), "goal_difference": self.goals[0] - self.goals[1],
                "kicks": by_team(self.kicks), "shots": by_team(self.shots),
                "passes_attempted": by_team(self.passes),
                "passes_completed": by_team(self.passes_completed),
                "possession": {TEAM_NAMES[t]: round(self.possession_steps[t] / total, 4)
                               for t in (0, 1)},
                "behind_ball_fraction": self._state_fractions("BEHIND_BALL"),
                "ball_at_wall_fraction": round(self.wall_steps / total, 4),
                "seconds_outside_sectors": outside, "restarts": self.restarts,
                "state_visits": self.state_visits(), "nan_events": self.nan_events,
                "unavoidable_events": self.unavoidable_events}
