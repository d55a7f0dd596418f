"""The vectorised TeamController: its interface, and agreement with one Controller per robot."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from fsmlang.controller import Controller, TeamController, TransitionError
from fsmlang.model.lts import make_lts

from ._support import hom_for_by_hand


def test_interface_names_and_shapes(hom_for):
    team = TeamController(hom_for, 4)
    assert team.state_names == hom_for.state_names and team.releasers == hom_for.alphabet
    assert team.states.shape == (4,) and team.states.dtype.kind == "i"
    assert team.next_table.shape == (6, 10)


def test_step_resolves_by_spec_order_per_robot(hom_for):
    team = TeamController(hom_for, 3)
    team.fire_all("on")
    r = np.zeros((3, 10), dtype=bool)
    col = {a: i for i, a in enumerate(team.releasers)}
    r[0, [col["red_visible"], col["blue_visible"]]] = True
    r[1, [col["blue_visible"], col["off"]]] = True
    r[2, col["red_in_gripper"]] = True  # not enabled in WANDER: stays
    out = team.step(r)
    assert [team.state_names[s] for s in out] == ["ACQUIRE_RED", "ACQUIRE_BLUE", "WANDER"]
    assert team.last_actions.tolist() == [col["red_visible"], col["blue_visible"], -1]
    assert team.counts()["WANDER"] == 1 and team.state_of(0) == "ACQUIRE_RED"
    assert team.robot_trace(0) == ("on", "red_visible") and team.robot_trace(2) == ("on",)


def test_fire_all_is_atomic_and_names_a_stuck_robot(hom_for):
    team = TeamController(hom_for, 3)
    team.fire_all("on", where=np.array([True, False, True]))
    with pytest.raises(TransitionError, match=r"for 1 robot\(s\), e.g. robot 1 in state OFF; "
                                              r"enabled there: on"):
        team.fire_all("off")
    assert [team.state_of(i) for i in range(3)] == ["WANDER", "OFF", "WANDER"]
    with pytest.raises(TransitionError, match="not an action of this spec"):
        team.fire_all("of")


def test_bad_releaser_shape_is_a_clear_error(hom_for):
    with pytest.raises(ValueError, match=r"shape \(n_robots, n_releasers\) = \(2, 10\), got \(2, 9\)"):
        TeamController(hom_for, 2).step(np.zeros((2, 9), bool))


def test_reset_and_state_array_kept_in_place(hom_for):
    team = TeamController(hom_for, 2)
    held = team.states
    team.fire_all("on")
    assert held.tolist() == [1, 1]
    team.reset()
    assert held.tolist() == [0, 0] and not team.history


@settings(max_examples=40, deadline=None)
@given(st.data())
def test_team_equals_scalar_controllers(data):
    hom_for = hom_for_by_hand()
    n = data.draw(st.integers(1, 5))
    team = TeamController(hom_for, n)
    singles = [Controller(hom_for) for _ in range(n)]
    for _ in range(data.draw(st.integers(1, 25))):
        r = data.draw(arrays(bool, (n, len(team.releasers))))
        out = team.step(r)
        expect = [c.step(dict(zip(team.releasers, row.tolist()))) for c, row in zip(singles, r)]
        assert [team.state_names[s] for s in out] == expect


@pytest.mark.parametrize("n_actions", [1, 16, 17, 24])  # both sides of the bit-coded fast path
def test_team_equals_scalar_on_wide_alphabets(n_actions):
    rng = np.random.default_rng(n_actions)
    n_states = 5
    moves = [(s, a, int(rng.integers(n_states))) for s in range(n_states) for a in range(n_actions)
             if rng.random() < 0.5]
    lts = make_lts("W", [f"S{i}" for i in range(n_states)], [f"a{j}" for j in range(n_actions)],
                   moves)
    team, singles = TeamController(lts, 8), [Controller(lts) for _ in range(8)]
    for _ in range(30):
        r = rng.random((8, n_actions)) < 0.15
        before = [len(c.history) for c in singles]
        out = team.step(r)
        expect = [c.step(dict(zip(team.releasers, row.tolist()))) for c, row in zip(singles, r)]
        assert [team.state_names[s] for s in out] == expect
        fired = [c.history[-1] if len(c.history) > b else None for c, b in zip(singles, before)]
        assert [team.releasers[a] if a >= 0 else None for a in team.last_actions] == fired
