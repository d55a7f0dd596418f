"""Motor schemas: the registry, Clay's zones, and behaviours as weighted sums."""

import numpy as np
import pytest

from fsmlang.sim.schemas import (
    STEER_TIME,
    Percepts,
    behaviour,
    clay_linear_attraction,
    make_schema,
    register_schema,
    schema_names,
)


def _percepts(pos, vel=None, **targets):
    n = len(pos)
    return Percepts(np.asarray(pos, float), np.zeros((n, 2)) if vel is None else np.asarray(vel, float),
                    1.0, 0.1, np.zeros((n, 2)), np.tile([1.0, 0.0], (n, 1)), np.zeros((0, 3)),
                    (np.zeros(0, np.intp), np.zeros(0, np.intp)),
                    {k: np.asarray(v, float) for k, v in targets.items()})


def test_registry_rejects_duplicates_and_names_unknowns():
    assert {"attract", "repel", "move_to", "avoid_obstacle", "avoid_robot", "noise", "swirl",
            "maintain_formation"} <= set(schema_names())
    with pytest.raises(ValueError, match="already registered"):
        register_schema("move_to", "velocity")(lambda: None)
    with pytest.raises(KeyError, match="known: "):
        make_schema("teleport")


def test_clay_linear_attraction_zones():
    d = np.array([0.1, 0.2, 0.35, 0.5, 2.0])
    assert clay_linear_attraction(d, 0.2, 0.5) == pytest.approx([0.0, 0.0, 0.5, 1.0, 1.0])


def test_move_to_and_behaviour_sum():
    pc = _percepts([[0.0, 0.0], [0.3, 0.0]], goal=[[2.0, 0.0], [0.4, 0.0]])
    move = make_schema("move_to", target="goal", speed=0.5, dead_zone=0.0, controlled_zone=0.2)
    assert move.fn(pc, np.arange(2)) == pytest.approx(np.array([[0.5, 0.0], [0.25, 0.0]]))
    b = behaviour("B", (1.0, move), (0.4, make_schema("noise", speed=0.5)))
    acc = b.command(pc, np.array([0]))
    # desired velocity 0.5 + 0.4*0.5 = 0.7 along x, clipped to v_max = 1; robot at rest
    assert acc == pytest.approx(np.array([[0.7 / STEER_TIME, 0.0]]))


def test_avoid_obstacle_zones():
    pc = _percepts([[0.0, 0.0], [1.0, 0.0], [3.0, 0.0]])
    pc.obstacles = np.array([[1.5, 0.0, 0.2]])
    avoid = make_schema("avoid_obstacle", sphere=1.0, safety=0.1, gain=1.0)
    out = avoid.fn(pc, np.arange(3))
    # robot 0: gap 1.5 - 0.1 - 0.2 = 1.2 > sphere: 0; robot 1: gap 0.2 -> (1-0.2)/(1-0.1) away (-x)
    assert out[0] == pytest.approx([0.0, 0.0])
    assert out[1] == pytest.approx([-(0.8 / 0.9), 0.0])
    assert out[2] == pytest.approx([0.0, 0.0])  # gap 1.2 > sphere on the other side too


def test_avoid_robot_is_huge_inside_the_safety_radius():
    pc = _percepts([[0.0, 0.0], [0.25, 0.0]])
    pc.neighbours = (np.array([0]), np.array([1]))
    out = make_schema("avoid_robot", sphere=0.5, safety=0.1, gain=1.0).fn(pc, np.arange(2))
    assert out[0, 0] < -100 and out[1, 0] > 100  # gap 0.05 < safety


def test_swirl_goes_round_on_the_goal_side():
    pc = _percepts([[0.0, 0.0]], goal=[[3.0, 1.0]])
    pc.obstacles = np.array([[0.5, 0.0, 0.2]])
    out = make_schema("swirl", target="goal", sphere=0.5, gain=1.0).fn(pc, np.arange(1))
    assert abs(out[0, 0]) < 1e-12 and out[0, 1] > 0  # tangent, toward the goal's side (+y)


def test_weights_must_be_finite():
    with pytest.raises(ValueError):
        behaviour("B", (float("nan"), make_schema("stop")))
