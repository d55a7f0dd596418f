"""Releaser policy, unicycle kinematics, sensing, obstacles, mixed teams and the task registry."""

import numpy as np
import pytest

from fsmlang.controller.binding import ReleaserPolicy
from fsmlang.diagnostics import UsageError
from fsmlang.sim import make_task, run_simulation
from fsmlang.sim.tasks.registry import TASKS
from fsmlang.sim.world import RobotSpec, integrate_unicycle

NAMES = ("red_visible", "blue_visible", "off")


def test_spec_order_is_the_controllers_own_choice_and_a_ranking_reorders_it():
    live = np.array([[True, True, False], [False, True, True], [False, False, False]])
    assert ReleaserPolicy().select(live, NAMES) is live  # nothing to do: step() picks the first
    ranked = ReleaserPolicy(order=("blue_visible",)).select(live, NAMES)
    assert ranked.tolist() == [[False, True, False], [False, True, False], [False, False, False]]
    assert ReleaserPolicy(order=("blue_visible",)).describe(NAMES) == \
        "blue_visible > red_visible > off"


def test_fair_policy_picks_each_true_releaser_about_equally_and_is_seeded():
    live = np.ones((4000, 2), bool)
    a = ReleaserPolicy("fair", seed=1).select(live, NAMES[:2])
    assert a.sum(axis=1).tolist() == [1] * 4000
    assert 0.45 < a[:, 0].mean() < 0.55
    assert np.array_equal(a, ReleaserPolicy("fair", seed=1).select(live, NAMES[:2]))


def test_fair_policy_changes_a_run_reproducibly():
    runs = [run_simulation("foraging", robots=6, steps=400, seed=2, params={"policy": p})
            for p in ("spec-order", "fair", "fair")]
    assert runs[1] == runs[2] and runs[0]["state_visits"] != runs[1]["state_visits"]


def cross(a: np.ndarray, b: np.ndarray) -> float:
    """The z component of a x b for 2-D vectors a, b."""
    return float(a[0] * b[1] - a[1] * b[0])


def test_unicycle_moves_only_along_its_heading_and_turns_at_a_bounded_rate():
    robot = RobotSpec(0.15, 0.5, 1.0)
    pos, vel, facing = np.zeros((1, 2)), np.zeros((1, 2)), np.array([[1.0, 0.0]])
    acc = np.array([[0.0, 1.0]])  # wants to go +y while facing +x
    for _ in range(5):
        new, vel, f2 = integrate_unicycle(pos, vel, facing, acc, 0.1, robot, 3.0)
        turned = np.arctan2(cross(facing[0], f2[0]), np.dot(facing[0], f2[0]))
        assert 0.0 < turned <= 0.3 + 1e-12 and abs(np.linalg.norm(f2[0]) - 1.0) < 1e-15
        step = new - pos
        assert abs(cross(step[0], f2[0])) < 1e-12  # no sideways motion
        pos, facing = new, f2
    assert np.arctan2(facing[0, 1], facing[0, 0]) > 1.0  # it has turned toward +y


def test_unicycle_reaches_a_near_direction_at_once_and_reverses_toward_one_behind():
    robot = RobotSpec(0.15, 0.5, 1.0)
    facing = np.array([[1.0, 0.0], [1.0, 0.0]])
    vel = np.array([[0.2, 0.02], [-0.2, 0.0]])  # 0.1 rad off ahead; straight behind
    _, v2, f2 = integrate_unicycle(np.zeros((2, 2)), vel, facing, np.zeros((2, 2)), 0.1, robot, 3.0)
    assert np.allclose(f2[0], vel[0] / np.linalg.norm(vel[0]), atol=1e-15)  # within one turn
    assert np.array_equal(f2[1], [1.0, 0.0]) and v2[1, 0] == -0.2  # backs up, facing kept


@pytest.mark.parametrize("task", list(TASKS))
def test_every_task_runs_unicycle_noisy_narrow_sighted_with_obstacles(task):
    sim = make_task(task, seed=1, kinematics="unicycle", sensor_noise=0.02, fov=120.0,
                    obstacles=2)
    before = len(sim.arena.obstacles)
    for _ in range(60):
        sim.step()
    assert before >= 2 and sim.nan_events == 0 and np.isfinite(sim.pos).all()


def test_an_attractor_behind_a_narrow_sighted_robot_is_not_visible():
    sim = make_task("foraging", robots=1, seed=0, fov=90.0)
    sim.step()
    sim.facing[:] = (1.0, 0.0)  # facing +x
    free = sim.attractor_status["red"] == 0
    p = sim.pos[0]
    sim.attractors["red"][free] = p + (50.0, 50.0)  # all far away ...
    k = int(np.flatnonzero(free)[0])
    for offset, seen in (((1.0, 0.2), True), ((-1.0, 0.2), False)):  # ... but one: ahead, behind
        sim.attractors["red"][k] = p + offset
        assert sim.perceive(sim.last_percepts)["red_visible"][0] == seen


def test_formation_takes_a_mixed_team():
    from fsmlang.model.lts import lts_from_labelled

    lazy = lts_from_labelled("LAZY", ["OFF", "FORM_UP"], [(0, "on", 1), (1, "off", 0)])
    sim = make_task("formation", robots=4, seed=0,
                    team=[(lazy, 1), (make_task("formation").groups[0].lts, 3)])
    assert [g.lts.name for g in sim.groups] == ["LAZY", "FORMATION"]


def test_registry_defaults_are_the_worlds_defaults():
    from fsmlang.sim.tasks import foraging, formation

    d = TASKS["foraging"].defaults()
    assert (d["radius"], d["v_max"], d["a_max"]) == (foraging.ROBOT.radius, foraging.ROBOT.v_max,
                                                     foraging.ROBOT.a_max)
    assert (d["eta"], d["rho_0"]) == (foraging.GAINS.eta, foraging.GAINS.rho_0)
    assert d["attractors_per_colour_per_robot"] == foraging.ATTRACTORS_PER_COLOUR_PER_ROBOT
    assert TASKS["formation"].defaults()["spacing"] == formation.SPACING


@pytest.mark.parametrize("kwargs, message", [
    ({"obstacles": 400}, "obstacles fit"),
    ({"sensor_noise": -1.0}, "sensor_noise must be"),
])
def test_bad_options_are_usage_errors(kwargs, message):
    with pytest.raises(UsageError, match=message):
        make_task("soccer", **kwargs)


def test_a_bindings_priority_decides_between_simultaneous_releasers():
    from fsmlang.controller import ReleaserPolicy, TeamController, bind
    from fsmlang.model.lts import lts_from_labelled

    lts = lts_from_labelled("P", ["W", "A", "B"], [(0, "a", 1), (0, "b", 2)])
    both = {"a": lambda p: True, "b": lambda p: True}
    behaviours = {"W": {"noise": 1.0}, "A": {"stop": 1.0}, "B": {"stop": 1.0}}
    assert bind(lts, behaviours, both).step(None) == "A"  # spec order: a first
    assert bind(lts, behaviours, both, ReleaserPolicy(order=("b",))).step(None) == "B"
    team = bind(TeamController(lts, 3), behaviours, both, ReleaserPolicy(order=("b",)))
    assert team.step(None).tolist() == [2, 2, 2]
    with pytest.raises(UsageError, match="names c, not releasers of P"):
        bind(lts, behaviours, both, ReleaserPolicy(order=("c",)))
