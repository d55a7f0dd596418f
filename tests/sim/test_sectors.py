"""The soccer sector rules: the paper's grid, its orientation per team, and players kept in place."""

import numpy as np
import pytest

from fsmlang.sim.tasks.sectors import FIELD_LENGTH as L
from fsmlang.sim.tasks.sectors import FIELD_WIDTH as W
from fsmlang.sim.tasks.sectors import (
    ROLE_SECTORS,
    ROLES,
    in_sectors,
    role_rectangle,
    sector_of,
    team_frame,
    world_rectangles,
)


@pytest.mark.parametrize("role, lo, hi", [
    ("forward", (L / 6, -W / 2), (L / 2, W / 2)),
    ("outside_left", (-L / 2, W / 6), (L / 6, W / 2)),
    ("outside_right", (-L / 2, -W / 2), (L / 6, -W / 6)),
    ("centre_half", (-L / 6, -W / 6), (L / 6, W / 6)),
    ("goalkeeper", (-L / 2, -W / 6), (-L / 6, W / 6)),
])
def test_role_rectangles_in_the_team_frame(role, lo, hi):
    got_lo, got_hi = role_rectangle(role)
    assert got_lo == pytest.approx(lo) and got_hi == pytest.approx(hi)


def test_the_paper_lists_each_sector_once():
    cells = [c for role in ROLES for c in ROLE_SECTORS[role]]
    assert sorted(cells) == [(r, c) for r in (1, 2, 3) for c in (1, 2, 3)]


def test_rows_from_the_opponent_goal_columns_from_the_right():
    west = np.array([[1.0, 0.6], [-1.0, -0.6], [0.0, 0.0]])
    row, col = sector_of(team_frame(west, 0))
    assert row.tolist() == [1, 3, 2] and col.tolist() == [3, 1, 2]
    row, col = sector_of(team_frame(west, 1))  # the east team sees the field turned round
    assert row.tolist() == [3, 1, 2] and col.tolist() == [1, 3, 2]


def test_world_rectangles_mirror_for_the_east_team():
    team = np.array([0, 1])
    fwd = ROLES.index("forward")
    lo, hi = world_rectangles(team, np.array([fwd, fwd]))
    assert lo[0] == pytest.approx([L / 6, -W / 2]) and hi[1] == pytest.approx([-L / 6, W / 2])
    assert in_sectors(np.array([[1.0, 0.0], [-1.0, 0.0]]), lo, hi).tolist() == [True, True]
    assert in_sectors(np.array([[-1.0, 0.0], [1.0, 0.0]]), lo, hi).tolist() == [False, False]


def test_players_see_the_ball_only_in_their_sectors_and_steer_inside_them():
    from fsmlang.sim.tasks.soccer import Soccer

    game = Soccer(None, np.random.default_rng(0))
    game.ball = np.array([1.0, 0.0])  # the west forward's sector (row 1)
    game.step()
    pc = game.last_percepts
    west_fwd = int(np.nonzero((game.team == 0) & (game.role == ROLES.index("forward")))[0][0])
    west_ch = int(np.nonzero((game.team == 0) & (game.role == ROLES.index("centre_half")))[0][0])
    rel = game.perceive(pc)
    assert rel["ball_visible"][west_fwd] and not rel["ball_visible"][west_ch]
    for key in ("ball", "behind_ball", "defend"):
        assert in_sectors(pc.targets[key], game.lo, game.hi).all()
