"""Soccer's rules and sizes: field, robot and ball constants, the binding (states, releasers and
behaviours), kick kinds, and the geometry helpers the play and the ball share."""

from __future__ import annotations

import numpy as np

from ...model.lts import LTS
from ..world import RepulsionGains, RobotSpec
from .sectors import ROLES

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


def bound_names() -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(states, releasers) the soccer task binds."""
    return STATES, RELEASERS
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


def unit_rows(x: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(x, axis=-1, keepdims=True)
    return np.where(n > 1e-12, x / np.maximum(n, 1e-12), 0.0)


def lane_blocked(start: np.ndarray, end: np.ndarray, others: np.ndarray) -> np.ndarray:
    """Per row: whether any of `others` (k, 2) lies within LANE_CLEARANCE of segment start->end."""
    if not len(others):
        return np.zeros(len(start), bool)
    d = end - start
    length2 = np.maximum(np.einsum("ij,ij->i", d, d), 1e-12)
    t = np.clip(np.einsum("ikj,ij->ik", others[None] - start[:, None], d) / length2[:, None], 0, 1)
    nearest = start[:, None] + t[..., None] * d[:, None]
    return (np.linalg.norm(others[None] - nearest, axis=2) < LANE_CLEARANCE + ROBOT.radius).any(1)


def kick_kinds(lts_states: tuple[str, ...], enabled_hit: np.ndarray) -> np.ndarray:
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
