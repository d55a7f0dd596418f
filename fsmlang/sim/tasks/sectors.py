"""The soccer field's 3 x 3 grid of sectors and which sectors each player role may act in.

Rows and columns are read from the team's own view, facing the opponent goal:
  row 1 is the third next to the opponent goal, row 2 the middle third, row 3 the third next to the
  team's own goal (rows cut the field's length, x);
  column 1 is the team's right, column 2 the middle, column 3 the team's left (columns cut the
  width, y).
The west team attacks +x, so its left is +y; the east team attacks -x and sees the field turned by
180 degrees (its team frame is (-x, -y)).
"""

from __future__ import annotations

import numpy as np

FIELD_LENGTH = 2.74  # [m] along x, goals at x = ±FIELD_LENGTH/2
FIELD_WIDTH = 1.525  # [m] along y

# The paper's sector lists (row, column) per role.
ROLE_SECTORS: dict[str, tuple[tuple[int, int], ...]] = {
    "goalkeeper": ((3, 2),),
    "forward": ((1, 1), (1, 2), (1, 3)),
    "outside_left": ((2, 3), (3, 3)),
    "outside_right": ((2, 1), (3, 1)),
    "centre_half": ((2, 2),),
}
ROLES = tuple(ROLE_SECTORS)

# row r spans [X[r], X[r-1]], column c spans [Y[c-1], Y[c]]
_X_EDGES = np.array([FIELD_LENGTH / 2, FIELD_LENGTH / 6, -FIELD_LENGTH / 6, -FIELD_LENGTH / 2])
_Y_EDGES = np.array([-FIELD_WIDTH / 2, -FIELD_WIDTH / 6, FIELD_WIDTH / 6, FIELD_WIDTH / 2])


def team_frame(points: np.ndarray, team: np.ndarray | int) -> np.ndarray:
    """World points seen from `team` (0 west, 1 east): the east team's frame is turned by 180°."""
    sign = np.where(np.asarray(team) == 1, -1.0, 1.0)
    return np.asarray(points, float) * np.asarray(sign)[..., None]


def sector_of(points_team: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(row, column), each 1..3, of points given in a team frame."""
    p = np.atleast_2d(points_team)
    row = np.where(p[:, 0] > FIELD_LENGTH / 6, 1, np.where(p[:, 0] >= -FIELD_LENGTH / 6, 2, 3))
    col = np.where(p[:, 1] < -FIELD_WIDTH / 6, 1, np.where(p[:, 1] <= FIELD_WIDTH / 6, 2, 3))
    return row, col


def role_rectangle(role: str) -> tuple[np.ndarray, np.ndarray]:
    """(low corner, high corner) in the team frame of the union of the role's sectors.

    Each role's sectors form one rectangle (checked), so "inside my sectors" is a box test.
    """
    cells = ROLE_SECTORS[role]
    rows = sorted({r for r, _ in cells})
    cols = sorted({c for _, c in cells})
    if len(cells) != len(rows) * len(cols) or rows != list(range(rows[0], rows[-1] + 1)) \
            or cols != list(range(cols[0], cols[-1] + 1)):
        raise ValueError(f"sectors of {role} do not form a rectangle")
    lo = np.array([_X_EDGES[rows[-1]], _Y_EDGES[cols[0] - 1]])
    hi = np.array([_X_EDGES[rows[0] - 1], _Y_EDGES[cols[-1]]])
    return lo, hi


def world_rectangles(team: np.ndarray, role_index: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per robot, the world-frame (low, high) corners of its sector rectangle."""
    los, his = zip(*(role_rectangle(r) for r in ROLES))
    lo_t, hi_t = np.array(los)[role_index], np.array(his)[role_index]
    a, b = team_frame(lo_t, team), team_frame(hi_t, team)
    return np.minimum(a, b), np.maximum(a, b)


def in_sectors(points: np.ndarray, lo: np.ndarray, hi: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """Whether each world point lies in its robot's rectangle grown by `margin` [m]."""
    return np.all((points >= lo - margin) & (points <= hi + margin), axis=-1)
