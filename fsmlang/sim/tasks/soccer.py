"""Robot soccer (paper §3.2) on the SoccerBots field: two teams of five, sector-restricted players.

Each team has a goal keeper (GOALKEEPER spec) and four field players running the FORWARD spec: the
forward, outside left, outside right and centre half, each restricted to its sectors (see sectors.py):
its releasers only see the ball inside its sectors, and every target it steers to is clamped into
its sector rectangle.

Bindings. FORWARD: OFF stop; WANDER hover round the sector's home point; GO_TO_BALL Ge & Cui
attraction to the ball (tracking its velocity); BEHIND_BALL attraction to a point behind the ball on
the line from the opponent goal, then onto the ball. ball_visible: ball in the player's sectors;
close_to_ball: ball within CLOSE_TO_BALL of the player and near its sectors; hit_ball: the player
kicked last step. GOALKEEPER: DEFEND goes half way between ball and own goal centre; GO_TO_BALL as
above; ball_visible: the ball is in play; ball_close: ball in the keeper's sector or within
KEEPER_ALERT of its goal; hit_ball as above. on is always true, off never.
"""

from __future__ import annotations

import numpy as np

from ...model.lts import LTS, lts_from_labelled
from ..schemas import Percepts, behaviours_from_table
from ..world import Arena, RepulsionGains, RobotSpec
from .base import Group, TaskSim, check_binding
from .sectors import FIELD_LENGTH, FIELD_WIDTH, ROLES, in_sectors, team_frame, world_rectangles

GOAL_HALF_WIDTH = 0.25  # [m] a goal scores when |y| < this at |x| = FIELD_LENGTH/2
ROBOT = RobotSpec(radius=0.06, v_max=0.30, a_max=0.6)  # SoccerBots robot; a_max [m/s^2] chosen
GAINS = RepulsionGains(eta=0.0005, rho_0=0.1)  # [m^2/s^2], [m]
BALL_RADIUS = 0.02  # [m]
KICK_SPEED = 0.5  # [m/s]
BALL_DECEL = 0.1  # [m/s^2] rolling friction
BALL_RESTITUTION = 0.8  # wall bounce: speed kept across the wall normal
PUSH_RESTITUTION = 0.5  # robot-ball contact without a kick
KICK_REACH = 0.03  # [m] surface gap from which a robot can kick
KICK_ALIGN = 0.5  # cos of the widest angle between robot->ball and ball->goal for a forward's kick
CLOSE_TO_BALL = 0.25  # [m] forward's close_to_ball distance (centre to centre)
KEEPER_ALERT = 0.45  # [m] keeper's ball_close distance from its goal centre
BEHIND_OFFSET = 0.12  # [m] how far behind the ball BEHIND_BALL lines up
ALPHA_P = 1.0  # [1/s^2] Ge & Cui position gain
ALPHA_V = 1.0  # [1/s] Ge & Cui velocity gain
HOME_SPEED = 0.15  # [m/s] WANDER's pull toward the home point
NOISE_SPEED = 0.08  # [m/s]
STALL_TIME = 30.0  # [s] a ball at rest this long is dropped again at the centre
MATCH_TIME = 600.0  # [s] one full match
DT = 0.05  # [s]

FORWARD_STATES = ("OFF", "GO_TO_BALL", "BEHIND_BALL", "WANDER")
FORWARD_TRANSITIONS = ((0, "on", 3), (1, "close_to_ball", 2), (2, "hit_ball", 3),
                       (3, "ball_visible", 1), (3, "close_to_ball", 2), (3, "off", 0))
FORWARD_RELEASERS = ("ball_visible", "close_to_ball", "hit_ball", "off", "on")
KEEPER_STATES = ("OFF", "GO_TO_BALL", "DEFEND", "WANDER")
KEEPER_TRANSITIONS = ((0, "on", 3), (1, "hit_ball", 3), (2, "ball_close", 1),
                      (3, "ball_visible", 2), (3, "ball_close", 1), (3, "off", 0))
KEEPER_RELEASERS = ("on", "ball_visible", "ball_close", "off", "hit_ball")

# Home points in the team frame (the west team's view), one per role in ROLES order.
HOME = np.array([[-1.2, 0.0], [0.85, 0.0], [-0.45, 0.5], [-0.45, -0.5], [-0.2, 0.0]])
TEAM_NAMES = ("west", "east")


def default_forward() -> LTS:
    """FORWARD as in the paper's Table 1."""
    return lts_from_labelled("FORWARD", FORWARD_STATES, FORWARD_TRANSITIONS, FORWARD_RELEASERS)


def default_goalkeeper() -> LTS:
    """GOALKEEPER as in the paper's Table 1."""
    return lts_from_labelled("GOALKEEPER", KEEPER_STATES, KEEPER_TRANSITIONS, KEEPER_RELEASERS)


def _attract(target: str) -> tuple:
    return (1.0, "attract", {"target": target, "alpha_p": ALPHA_P, "alpha_v": ALPHA_V})


_REPEL = (1.0, "repel", {})
_WANDER = [(1.0, "move_to", {"target": "home", "speed": HOME_SPEED, "dead_zone": 0.05,
                             "controlled_zone": 0.3}),
           (1.0, "noise", {"speed": NOISE_SPEED}), _REPEL]
FORWARD_BEHAVIOURS = {"OFF": [(1.0, "stop", {})], "WANDER": _WANDER,
                      "GO_TO_BALL": [_attract("ball"), _REPEL],
                      "BEHIND_BALL": [_attract("behind_ball"), _REPEL]}
KEEPER_BEHAVIOURS = {"OFF": [(1.0, "stop", {})], "WANDER": _WANDER,
                     "GO_TO_BALL": [_attract("ball"), _REPEL],
                     "DEFEND": [_attract("defend"), _REPEL]}


def _unit(x: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(x, axis=-1, keepdims=True)
    return np.where(n > 1e-12, x / np.maximum(n, 1e-12), 0.0)


class Soccer(TaskSim):
    """A match: ten robots, one ball, goals at both ends; scores, kicks, possession, sector time."""

    name = "soccer"
    dt = DT

    def __init__(self, forward: LTS | None, goalkeeper: LTS | None, rng: np.random.Generator
                 ) -> None:
        forward = default_forward() if forward is None else forward
        goalkeeper = default_goalkeeper() if goalkeeper is None else goalkeeper
        fwd_b = behaviours_from_table(FORWARD_BEHAVIOURS)
        kpr_b = behaviours_from_table(KEEPER_BEHAVIOURS)
        check_binding("soccer forward", forward, tuple(fwd_b), FORWARD_RELEASERS)
        check_binding("soccer goal keeper", goalkeeper, tuple(kpr_b), KEEPER_RELEASERS)
        arena = Arena(-FIELD_LENGTH / 2, FIELD_LENGTH / 2, -FIELD_WIDTH / 2, FIELD_WIDTH / 2)
        self.team = np.repeat([0, 1], len(ROLES))
        self.role = np.tile(np.arange(len(ROLES)), 2)
        self.home = team_frame(HOME[self.role], self.team)
        super().__init__(arena, ROBOT, GAINS, self._kickoff_positions(rng), rng)
        self.lo, self.hi = world_rectangles(self.team, self.role)
        self.own_goal = np.stack([np.where(self.team == 0, -FIELD_LENGTH / 2, FIELD_LENGTH / 2),
                                  np.zeros(self.n)], 1)
        self.opp_goal = -self.own_goal
        self.ball = np.zeros(2)
        self.ball_vel = np.zeros(2)
        self.kicked = np.zeros(self.n, dtype=bool)
        self.goals = [0, 0]
        self.kicks = [0, 0]
        self.possession_steps = [0, 0]
        self.outside_time = np.zeros(self.n)
        self.restarts = 0
        self.stalled = 0.0
        keeper = self.role == ROLES.index("goalkeeper")
        self.groups = [Group(forward, np.nonzero(~keeper)[0], fwd_b),
                       Group(goalkeeper, np.nonzero(keeper)[0], kpr_b)]
        self._kicking_state = {id(self.groups[0]): "BEHIND_BALL", id(self.groups[1]): "GO_TO_BALL"}

    def _kickoff_positions(self, rng: np.random.Generator) -> np.ndarray:
        return self.home + rng.normal(0.0, 0.02, self.home.shape)

    # ---- perception ----------------------------------------------------------------------------
    def perceive(self, pc: Percepts) -> dict[str, np.ndarray]:
        """Releasers per robot (their meaning depends on the role) and the steering targets."""
        ball = np.broadcast_to(self.ball, self.pos.shape)
        dist = np.linalg.norm(self.pos - self.ball, axis=1)
        ball_in_sector = in_sectors(ball, self.lo, self.hi)
        keeper = self.role == ROLES.index("goalkeeper")
        near_goal = np.linalg.norm(self.ball - self.own_goal, axis=1) <= KEEPER_ALERT
        rel = {
            "on": np.ones(self.n, bool), "off": np.zeros(self.n, bool),
            "ball_visible": np.where(keeper, True, ball_in_sector),
            "close_to_ball": (dist <= CLOSE_TO_BALL) & in_sectors(ball, self.lo, self.hi,
                                                                  CLOSE_TO_BALL),
            "ball_close": keeper & (ball_in_sector | near_goal),
            "hit_ball": self.kicked.copy(),
        }
        self.kicked[:] = False
        # Targets stay a robot radius inside the sectors, so a robot holding one stays inside too.
        def clamp(p: np.ndarray) -> np.ndarray:
            return np.clip(p, self.lo + ROBOT.radius, self.hi - ROBOT.radius)

        pc.targets["ball"] = clamp(ball)
        pc.target_vel["ball"] = np.where(ball_in_sector[:, None], self.ball_vel, 0.0)
        u = _unit(self.opp_goal - self.ball)
        to_ball = self.ball - self.pos
        aligned = np.einsum("ij,ij->i", _unit(to_ball), u) > KICK_ALIGN
        behind = self.ball - BEHIND_OFFSET * u
        # A robot ahead of the ball goes round it, on its own side of the ball-goal line.
        ahead = np.einsum("ij,ij->i", self.pos - self.ball, u) > -BALL_RADIUS
        perp = np.stack([-u[:, 1], u[:, 0]], 1)
        side = np.sign(np.einsum("ij,ij->i", self.pos - self.ball, perp) + 1e-9)
        behind = np.where(ahead[:, None], behind + side[:, None] * 1.5 * BEHIND_OFFSET * perp,
                          behind)
        onto = self.ball + 0.5 * BALL_RADIUS * u
        wanted = np.where(aligned[:, None], onto, behind)
        pc.targets["behind_ball"] = clamp(wanted)
        inside = in_sectors(wanted, self.lo, self.hi)  # a clamped target stands still
        pc.target_vel["behind_ball"] = np.where(inside[:, None], self.ball_vel, 0.0)
        pc.targets["defend"] = clamp(0.5 * (ball + self.own_goal))
        pc.targets["home"] = self.home
        return rel

    # ---- ball and events -----------------------------------------------------------------------
    def after_move(self) -> None:
        """Kicks, robot-ball contacts, rolling, bounces, goals, possession and sector time."""
        self._kick()
        self._contacts()
        self._roll()
        self.outside_time += self.dt * ~in_sectors(self.pos, self.lo, self.hi)
        d = np.linalg.norm(self.pos - self.ball, axis=1)
        k = int(np.argmin(d))
        if d[k] <= ROBOT.radius + BALL_RADIUS + 0.05:
            self.possession_steps[int(self.team[k])] += 1

    def _kick(self) -> None:
        gap = np.linalg.norm(self.ball - self.pos, axis=1) - ROBOT.radius - BALL_RADIUS
        for g in self.groups:
            state = g.controller.state_names.index(self._kicking_state[id(g)])
            rows = g.rows[(g.controller.states == state) & (gap[g.rows] <= KICK_REACH)]
            if not len(rows):
                continue
            to_ball = _unit(self.ball - self.pos[rows])
            to_goal = _unit(self.opp_goal[rows] - self.ball)
            align = np.einsum("ij,ij->i", to_ball, to_goal)
            keeper = g is self.groups[1]
            ok = align > (-0.2 if keeper else KICK_ALIGN)
            if not ok.any():
                continue
            r = rows[np.argmax(np.where(ok, align, -np.inf))]  # the best placed robot kicks
            i = int(np.nonzero(rows == r)[0][0])
            self.ball_vel = KICK_SPEED * _unit(to_ball[i] + to_goal[i])
            self.kicked[r] = True
            self.kicks[int(self.team[r])] += 1

    def _contacts(self) -> None:
        d = self.ball - self.pos
        dist = np.linalg.norm(d, axis=1)
        touching = np.nonzero(dist < ROBOT.radius + BALL_RADIUS)[0]
        for r in touching:
            n = d[r] / max(dist[r], 1e-9)
            self.ball = self.pos[r] + n * (ROBOT.radius + BALL_RADIUS)
            closing = float(np.dot(self.ball_vel - self.vel[r], n))
            if closing < 0:
                self.ball_vel = self.ball_vel - (1 + PUSH_RESTITUTION) * closing * n

    def _roll(self) -> None:
        speed = float(np.linalg.norm(self.ball_vel))
        if speed > 0:
            self.ball_vel *= max(0.0, speed - BALL_DECEL * self.dt) / speed
        self.ball = self.ball + self.ball_vel * self.dt
        x_lim, y_lim = FIELD_LENGTH / 2 - BALL_RADIUS, FIELD_WIDTH / 2 - BALL_RADIUS
        if abs(self.ball[1]) > y_lim:
            self.ball[1] = np.sign(self.ball[1]) * y_lim
            self.ball_vel[1] *= -BALL_RESTITUTION
        if abs(self.ball[0]) > x_lim:
            if abs(self.ball[1]) < GOAL_HALF_WIDTH:
                self.goals[0 if self.ball[0] > 0 else 1] += 1
                self._restart()
                return
            self.ball[0] = np.sign(self.ball[0]) * x_lim
            self.ball_vel[0] *= -BALL_RESTITUTION
        self.stalled = self.stalled + self.dt if np.linalg.norm(self.ball_vel) < 1e-3 else 0.0
        if self.stalled >= STALL_TIME:
            self._restart()

    def _restart(self) -> None:
        """Ball to the centre, robots to their kick-off points, controllers to their start."""
        self.restarts += 1
        self.stalled = 0.0
        self.ball = np.zeros(2)
        self.ball_vel = np.zeros(2)
        self.pos = self._kickoff_positions(self.rng)
        self.vel = np.zeros_like(self.vel)
        self.kicked[:] = False
        self.reset_controllers()

    def sample(self) -> dict:
        """Goals of each team so far."""
        return {"goals_west": self.goals[0], "goals_east": self.goals[1]}

    def metrics(self) -> dict:
        """goals and kicks per team, possession fractions, seconds each player spent off its sectors."""
        total = max(1, self.step_count)
        outside = {TEAM_NAMES[t]: {ROLES[int(self.role[i])]: round(float(self.outside_time[i]), 3)
                                   for i in np.nonzero(self.team == t)[0]} for t in (0, 1)}
        return {"goals": dict(zip(TEAM_NAMES, self.goals)), "kicks": dict(zip(TEAM_NAMES, self.kicks)),
                "possession": {TEAM_NAMES[t]: round(self.possession_steps[t] / total, 4)
                               for t in (0, 1)},
                "seconds_outside_sectors": outside, "restarts": self.restarts,
                "state_visits": self.state_visits(), "nan_events": self.nan_events,
                "unavoidable_events": self.unavoidable_events}
