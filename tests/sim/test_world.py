"""Physics: neighbour search, contacts that never let robots pass through, and a no-NaN stress run."""

import numpy as np
import pytest

from fsmlang.sim.fields import attractive_force
from fsmlang.sim.world import (
    Arena,
    RepulsionGains,
    RobotSpec,
    integrate,
    neighbour_pairs,
    resolve_contacts,
    search_radius,
    total_repulsion,
)

ROBOT = RobotSpec(radius=0.15, v_max=0.5, a_max=1.0)
GAINS = RepulsionGains()


def _pair_set(p):
    return set(zip(p.i.tolist(), p.j.tolist()))


def test_dense_and_kdtree_searches_agree():
    rng = np.random.default_rng(1)
    pos = rng.uniform(0, 20, (400, 2))
    kd = neighbour_pairs(pos, 1.3)
    i, j = np.triu_indices(400, 1)
    close = np.linalg.norm(pos[i] - pos[j], axis=1) <= 1.3
    assert _pair_set(kd) == set(zip(i[close].tolist(), j[close].tolist()))
    small = pos[:30]
    dense = neighbour_pairs(small, 1.3)
    assert _pair_set(dense) == {(a, b) for a, b in _pair_set(kd) if a < 30 and b < 30}


def test_search_radius_is_what_the_dynamic_repulsion_needs():
    # 2R + rho_0 + (2 v_max)^2 / (2 a_max) = 0.3 + 0.5 + 0.5
    assert search_radius(ROBOT, GAINS) == pytest.approx(1.3)


def test_pair_forces_are_antisymmetric():
    pos = np.array([[1.0, 1.0], [1.6, 1.1]])
    vel = np.array([[0.4, 0.0], [-0.3, 0.1]])
    arena = Arena(-50, 50, -50, 50)
    rep = total_repulsion(pos, vel, neighbour_pairs(pos, 2.0), arena, ROBOT, GAINS)
    assert rep.force[0] == pytest.approx(-rep.force[1])
    assert rep.force[0, 0] < 0  # robot 0 is pushed back from robot 1


def test_head_on_robots_never_pass_through_each_other():
    arena = Arena(0, 10, 0, 2)
    pos = np.array([[4.0, 1.0], [6.0, 1.0]])
    vel = np.array([[0.5, 0.0], [-0.5, 0.0]])
    r = search_radius(ROBOT, GAINS)
    for _ in range(200):  # both drive at each other at full speed, no repulsion
        pairs = neighbour_pairs(pos, r)
        pos, vel = integrate(pos, vel, np.array([[1.0, 0.0], [-1.0, 0.0]]), 0.1, ROBOT)
        pos, vel = resolve_contacts(pos, vel, pairs, arena, ROBOT)
        assert pos[0, 0] < pos[1, 0]
        assert np.linalg.norm(pos[1] - pos[0]) >= 2 * ROBOT.radius - 1e-6


def test_walls_and_obstacles_hold():
    arena = Arena(0, 4, 0, 4, obstacles=np.array([[2.0, 2.0, 0.5]]))
    pos = np.array([[0.5, 2.0], [3.9, 3.9]])
    vel = np.array([[0.5, 0.0], [0.5, 0.5]])
    for _ in range(100):
        pairs = neighbour_pairs(pos, search_radius(ROBOT, GAINS))
        pos, vel = integrate(pos, vel, np.array([[1.0, 0.0], [1.0, 1.0]]), 0.1, ROBOT)
        pos, vel = resolve_contacts(pos, vel, pairs, arena, ROBOT)
    assert np.linalg.norm(pos[0] - [2.0, 2.0]) >= 0.65 - 1e-6
    assert np.all(pos >= 0.15 - 1e-9) and np.all(pos <= 3.85 + 1e-9)


def test_no_nan_in_a_crowded_stress_run():
    """100,000 cluster-steps: 25 crowded clusters of 5 robots, 4,000 steps, stepped as one array.

    Clusters sit 12 m apart (beyond the 1.3 m search radius), so each is an independent crowded
    world; every robot is pulled hard toward its cluster's point and kicked at random.
    """
    rng = np.random.default_rng(11)
    k, m, steps = 25, 5, 4000
    centres = np.stack(np.meshgrid(np.arange(5) * 12.0 + 6, np.arange(5) * 12.0 + 6), -1)
    centres = centres.reshape(-1, 2)
    centres[0] = [0.6, 0.6]  # one cluster crushed into a corner of the walls
    target = np.repeat(centres, m, axis=0)
    arena = Arena(0, 60, 0, 60)
    pos = target + rng.uniform(-0.6, 0.6, (k * m, 2))
    pos = np.clip(pos, 0.2, 59.8)
    vel = np.zeros_like(pos)
    r = search_radius(ROBOT, GAINS)
    unavoidable = 0
    worst_overlap = 0.0
    for step in range(steps):
        pairs = neighbour_pairs(pos, r)
        rep = total_repulsion(pos, vel, pairs, arena, ROBOT, GAINS)
        unavoidable += int(rep.unavoidable.sum())
        acc = rep.force + attractive_force(pos, vel, target, np.zeros_like(pos), 2.0, 0.2)
        acc += rng.normal(0.0, 2.0, acc.shape)
        assert np.all(np.isfinite(acc))
        pos, vel = integrate(pos, vel, acc, 0.1, ROBOT)
        pos, vel = resolve_contacts(pos, vel, pairs, arena, ROBOT)
        if step % 50 == 0:
            p = neighbour_pairs(pos, 2 * ROBOT.radius)
            if len(p.i):
                gap = np.linalg.norm(pos[p.i] - pos[p.j], axis=1)
                worst_overlap = max(worst_overlap, float((2 * ROBOT.radius - gap).max()))
    assert np.all(np.isfinite(pos)) and np.all(np.isfinite(vel))
    assert unavoidable > 0  # the saturated case was exercised
    assert worst_overlap < 0.1 * ROBOT.radius
    assert np.all(pos >= ROBOT.radius - 1e-9) and np.all(pos <= 60 - ROBOT.radius + 1e-9)
