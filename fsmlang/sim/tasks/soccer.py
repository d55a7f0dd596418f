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

PASS_RANGE = 1.2  # [m] farthest teammate a player passes to
SHOT_RANGE = 0.9  # [m] beyond this from the opponent goal a player looks for a pass first
LANE_CLEARANCE = 0.1  # [m] an opponent this close to a kick's lane blocks it
HOLD_REACH = 0.05  # [m] surface gap within which a player has the ball (mate_open, possession)
LOST_REACH = 0.2  # [m] surface gap beyond which a passer has lost the ball (ball_lost)
WALL_BAND = 0.03  # [m] ball surface this close to a wall counts as "at the wall"

# The soccer binding: every state and releaser a soccer spec may use (a spec binds a subset).
STATES = ("OFF", "WANDER", "GO_TO_BALL", "BEHIND_BALL", "DEFEND", "PASS", "RECEIVE")
RELEASERS = ("on", "off", "ball_visible", "close_to_ball", "ball_close", "hit_ball", "mate_open",
             "pass_coming", "ball_lost")
FORWARD_SPEC, KEEPER_SPEC, PASSER_SPEC = ("soccer_forward.fsp", "soccer_goalkeeper.fsp",
                                          "soccer_passer.fsp")
# Home points in the team frame (the west team's view), one per role in ROLES order.
HOME = np.array([[-1.2, 0.0], [0.85, 0.0], [-0.45, 0.5], [-0.45, -0.5], [-0.2, 0.0]])
TEAM_NAMES = ("west", "east")


def paper_team() -> list[LTS]:
    """The paper's team in ROLES order: GOALKEEPER, then FORWARD for the four field players, both
    read from the shipped spec files (one source: specs/soccer_*.fsp)."""
    from .registry import shipped_spec

    keeper, forward = shipped_spec(KEEPER_SPEC), shipped_spec(FORWARD_SPEC)
    return [keeper if r == "goalkeeper" else forward for r in ROLES]


def _attract(target: str) -> tuple:
    return (1.0, "attract", {"target": target, "alpha_p": ALPHA_P, "alpha_v": ALPHA_V})


_REPEL = (1.0, "repel", {})
_WANDER = [(1.0, "move_to", {"target": "home", "speed": HOME_SPEED, "dead_zone": 0.05,
                             "controlled_zone": 0.3}),
           (1.0, "noise", {"speed": NOISE_SPEED}), _REPEL]
BEHAVIOURS = {"OFF": [(1.0, "stop", {})], "WANDER": _WANDER,
              "GO_TO_BALL": [_attract("ball"), _REPEL],
              "BEHIND_BALL": [_attract("behind_ball"), _REPEL],
              "DEFEND": [_attract("defend"), _REPEL],
              "PASS": [_attract("pass_spot"), _REPEL],
              "RECEIVE": [_attract("intercept"), _REPEL]}
# kick kinds: 0 none, 1 shot (ball->goal within KICK_ALIGN), 2 clearance (loose), 3 pass to a mate
NO_KICK, SHOT, CLEAR, PASS_KICK = 0, 1, 2, 3


def _unit(x: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(x, axis=-1, keepdims=True)
    return np.where(n > 1e-12, x / np.maximum(n, 1e-12), 0.0)


def _lane_blocked(start: np.ndarray, end: np.ndarray, others: np.ndarray) -> np.ndarray:
    """Per row: whether any of `others` (k, 2) lies within LANE_CLEARANCE of segment start->end."""
    if not len(others):
        return np.zeros(len(start), bool)
    d = end - start
    length2 = np.maximum(np.einsum("ij,ij->i", d, d), 1e-12)
    t = np.clip(np.einsum("ikj,ij->ik", others[None] - start[:, None], d) / length2[:, None], 0, 1)
    nearest = start[:, None] + t[..., None] * d[:, None]
    return (np.linalg.norm(others[None] - nearest, axis=2) < LANE_CLEARANCE + ROBOT.radius).any(1)


def _kick_kinds(lts_states: tuple[str, ...], enabled_hit: np.ndarray) -> np.ndarray:
    """Per state of a spec, the kick its robots make when they reach the ball."""
    kinds = np.zeros(len(lts_states), np.int8)
    for k, name in enumerate(lts_states):
        if name == "BEHIND_BALL":
            kinds[k] = SHOT
        elif name == "PASS":
            kinds[k] = PASS_KICK
        elif name == "GO_TO_BALL":  # a goal keeper's GO_TO_BALL ends in hit_ball: it clears
            kinds[k] = CLEAR if enabled_hit[k] else SHOT
    return kinds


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


class Soccer(TaskSim):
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
        self.heading = np.where(self.team == 0, 0.0, np.pi)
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
            self._kinds.append(_kick_kinds(ctl.state_names, hit))

    def _kickoff_positions(self, rng: np.random.Generator) -> np.ndarray:
        return self.home + rng.normal(0.0, 0.02, self.home.shape)

    # ---- perception ----------------------------------------------------------------------------
    def perceive(self, pc: Percepts) -> dict[str, np.ndarray]:
        """Releasers per robot (their meaning depends on the role) and the steering targets."""
        seen = self.sensed(np.broadcast_to(self.ball, self.pos.shape))  # each robot's view of the ball
        in_view = self.in_view(seen)
        dist = np.linalg.norm(self.pos - seen, axis=1)
        gap = dist - ROBOT.radius - BALL_RADIUS
        ball_in_sector = in_sectors(seen, self.lo, self.hi) & in_view
        near_goal = np.linalg.norm(seen - self.own_goal, axis=1) <= KEEPER_ALERT
        u = _unit(self.opp_goal - seen)  # ball -> opponent goal, per robot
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
        v = _unit(self.ball_vel[None])[0]
        along = np.maximum(0.0, (self.pos - seen) @ v)
        pc.targets["intercept"] = clamp(seen + along[:, None] * v)
        pc.targets["defend"] = clamp(0.5 * (seen + self.own_goal))
        pc.targets["home"] = self.home
        return rel

    def _behind(self, ball: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Where a robot lines up to kick the ball along `u`: behind it, round it when ahead of it."""
        to_ball = ball - self.pos
        aligned = np.einsum("ij,ij->i", _unit(to_ball), u) > KICK_ALIGN
        behind = ball - BEHIND_OFFSET * u
        ahead = np.einsum("ij,ij->i", self.pos - ball, u) > -BALL_RADIUS
        perp = np.stack([-u[:, 1], u[:, 0]], 1)
        side = np.sign(np.einsum("ij,ij->i", self.pos - ball, perp) + 1e-9)
        behind = np.where(ahead[:, None], behind + side[:, None] * 1.5 * BEHIND_OFFSET * perp, behind)
        onto = ball + 0.5 * BALL_RADIUS * u
        return np.where(aligned[:, None], onto, behind)

    def _pass_direction(self, ball: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Per robot: ball -> its chosen receiver, or ball -> goal when it has none."""
        has = self.pass_target >= 0
        to_mate = _unit(self.pos[np.maximum(self.pass_target, 0)] - ball)
        return np.where(has[:, None], to_mate, u)

    def _mate_open(self, gap: np.ndarray, ball: np.ndarray) -> np.ndarray:
        """The paper's passing condition: a player has the ball, has no shot, and sees a teammate in a
        better position (nearer the goal, within PASS_RANGE, a clear lane); sets pass_target."""
        holders = np.flatnonzero(gap <= HOLD_REACH)
        out = np.zeros(self.n, bool)
        for r in holders:
            if self.pass_target[r] >= 0 and self.pending_pass is None:
                out[r] = True  # a chosen receiver is kept while the passer lines up
                continue
            t = self.team[r]
            opponents = self.pos[self.team != t]
            b = ball[r][None]
            goal_d = np.linalg.norm(self.opp_goal[r] - ball[r])
            if goal_d <= SHOT_RANGE and not _lane_blocked(b, self.opp_goal[r][None], opponents)[0]:
                continue  # a shot is on
            mates = np.flatnonzero((self.team == t) & ~self.keeper & (np.arange(self.n) != r))
            if not len(mates):
                continue
            mate_goal = np.linalg.norm(self.opp_goal[mates] - self.pos[mates], axis=1)
            reach = np.linalg.norm(self.pos[mates] - ball[r], axis=1)
            ok = (mate_goal < goal_d - 0.1) & (reach <= PASS_RANGE) & (reach > 0.2)
            ok &= ~_lane_blocked(np.repeat(b, len(mates), 0), self.pos[mates], opponents)
            if self.options.fov < 360.0:  # the passer must see its receiver
                d = self.pos[mates] - self.pos[r]
                off = (np.arctan2(d[:, 1], d[:, 0]) - self.heading[r] + np.pi) % (2 * np.pi) - np.pi
                ok &= np.abs(off) <= np.radians(self.options.fov) / 2
            if ok.any():
                self.pass_target[r] = mates[ok][np.argmin(mate_goal[ok])]
                out[r] = True
        return out

    # ---- ball and events -----------------------------------------------------------------------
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

    def _resolve_pass(self, toucher: int) -> None:
        """The first robot other than the passer to reach the ball ends a pending pass."""
        if self.pending_pass is None or toucher == self.pending_pass[0]:
            return
        passer = self.pending_pass[0]
        if self.team[toucher] == self.team[passer]:
            self.passes_completed[int(self.team[passer])] += 1
        self.pending_pass = None

    def _kick(self) -> None:
        gap = np.linalg.norm(self.ball - self.pos, axis=1) - ROBOT.radius - BALL_RADIUS
        best = None  # (alignment, robot, direction, kind): the best placed robot kicks
        for g, kinds in zip(self.groups, self._kinds):
            kind = kinds[g.controller.states]
            local = np.flatnonzero((kind != NO_KICK) & (gap[g.rows] <= KICK_REACH))
            for i in local:
                r = int(g.rows[i])
                to_ball = _unit(self.ball - self.pos[r])
                aim = self.opp_goal[r]
                if kind[i] == PASS_KICK and self.pass_target[r] >= 0:
                    aim = self.pos[self.pass_target[r]]
                to_aim = _unit(aim - self.ball)
                align = float(to_ball @ to_aim)
                if align > (-0.2 if kind[i] == CLEAR else KICK_ALIGN) and (best is None
                                                                          or align > best[0]):
                    best = (align, r, _unit(to_ball + to_aim), int(kind[i]))
        if best is None:
            return
        _, r, direction, kind = best
        self.ball_vel = KICK_SPEED * direction
        self.kicked[r] = True
        t = int(self.team[r])
        self.kicks[t] += 1
        if kind == PASS_KICK and self.pass_target[r] >= 0:
            self.passes[t] += 1
            self.pending_pass = (r, int(self.pass_target[r]))
        else:
            self.pending_pass = None
            if self._on_target(direction, r):
                self.shots[t] += 1
        self.pass_target[r] = -1

    def _on_target(self, direction: np.ndarray, r: int) -> bool:
        """Whether a ball kicked along `direction` crosses robot r's opponent goal line in the mouth."""
        gx = self.opp_goal[r][0]
        if direction[0] * (gx - self.ball[0]) <= 0:
            return False
        y = self.ball[1] + direction[1] * (gx - self.ball[0]) / direction[0]
        return abs(y) < GOAL_HALF_WIDTH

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
        for x, y, r in self.arena.obstacles:  # the ball bounces off obstacles
            off = self.ball - (x, y)
            dist = float(np.hypot(*off))
            if dist < r + BALL_RADIUS:
                n = off / max(dist, 1e-9)
                self.ball = np.array([x, y]) + n * (r + BALL_RADIUS)
                into = float(self.ball_vel @ n)
                if into < 0:
                    self.ball_vel = self.ball_vel - (1 + BALL_RESTITUTION) * into * n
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
        if self.pending_pass is not None and np.linalg.norm(self.ball_vel) < 0.02:
            self.pending_pass = None  # the pass died on the way
        self.stalled = self.stalled + self.dt if np.linalg.norm(self.ball_vel) < 1e-3 else 0.0
        if self.stalled >= STALL_TIME:
            self._restart()

    def _restart(self) -> None:
        """Ball to the centre, robots to their kick-off points, controllers to their start (traced)."""
        self.restarts += 1
        self.stalled = 0.0
        self.ball = np.zeros(2)
        self.ball_vel = np.zeros(2)
        self.pos = self._kickoff_positions(self.rng)
        self.vel = np.zeros_like(self.vel)
        self.heading = np.where(self.team == 0, 0.0, np.pi)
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
