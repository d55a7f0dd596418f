"""Soccer players' tactics: where to line up behind the ball, which way to pass, and the paper's
passing condition (mate_open), as a mixin of the Soccer world."""

from __future__ import annotations

import numpy as np

from ..world import in_view
from .soccer_rules import (
    BALL_RADIUS,
    BEHIND_OFFSET,
    HOLD_REACH,
    KICK_ALIGN,
    PASS_RANGE,
    SHOT_RANGE,
    lane_blocked,
    unit_rows,
)


class Tactics:
    """Kick targets and the passing choice, read from and written to the Soccer world's arrays."""

    def _behind(self, ball: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Where a robot lines up to kick the ball along `u`: behind it, round it when ahead of it."""
        to_ball = ball - self.pos
        aligned = np.einsum("ij,ij->i", unit_rows(to_ball), u) > KICK_ALIGN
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
        to_mate = unit_rows(self.pos[np.maximum(self.pass_target, 0)] - ball)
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
            if goal_d <= SHOT_RANGE and not lane_blocked(b, self.opp_goal[r][None], opponents)[0]:
                continue  # a shot is on
            mates = np.flatnonzero((self.team == t) & ~self.keeper & (np.arange(self.n) != r))
            if not len(mates):
                continue
            mate_goal = np.linalg.norm(self.opp_goal[mates] - self.pos[mates], axis=1)
            reach = np.linalg.norm(self.pos[mates] - ball[r], axis=1)
            ok = (mate_goal < goal_d - 0.1) & (reach <= PASS_RANGE) & (reach > 0.2)
            ok &= ~lane_blocked(np.repeat(b, len(mates), 0), self.pos[mates], opponents)
            if self.options.fov < 360.0:  # the passer must see its receiver
                ok &= in_view(self.facing[r], self.pos[mates] - self.pos[r], self.options.fov)
            if ok.any():
                self.pass_target[r] = mates[ok][np.argmin(mate_goal[ok])]
                out[r] = True
        return out

    # ---- ball and events -----------------------------------------------------------------------
