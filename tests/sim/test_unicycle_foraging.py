"""Unicycle foraging does not jam: the give-up releaser frees robots stalled round one attractor
(issue 32: seed 2, 4 robots, all four in ACQUIRE_RED from step 300 on, 6 delivered against 53).
benchmarks/bench_realism.py runs seeds 0-9 at full length."""

import numpy as np

from fsmlang.sim import make_task


def _delivered(steps: int, **params) -> tuple[int, int]:
    sim = make_task("foraging", robots=4, seed=2, **params)
    for _ in range(steps):
        sim.step()
    return sum(sim.delivered.values()), sim.give_ups


def _ring(steps: int, **params):
    """Four unicycle robots in ACQUIRE_RED on a 0.37 m ring round the one red attractor in range,
    facing along the ring (the jam of issue 32, built on purpose); the world after `steps`."""
    sim = make_task("foraging", robots=4, seed=0, kinematics="unicycle", **params)
    centre = np.array([5.0, 5.0])
    sim.attractors["red"][:] = (9.5, 0.5)  # every other attractor far away, beyond the 3 m range
    sim.attractors["blue"][:] = (0.5, 9.5)
    sim.attractors["red"][0] = centre
    angle = np.arange(4) * np.pi / 2
    sim.pos[:] = centre + 0.37 * np.stack([np.cos(angle), np.sin(angle)], 1)
    sim.heading[:] = angle + np.pi / 2
    ctl = sim.groups[0].controller
    ctl.states[:] = ctl.state_names.index("ACQUIRE_RED")
    grasped = False
    for _ in range(steps):
        sim.step()
        grasped |= sim.attractor_status["red"][0] != 0
    return sim, grasped


def test_a_ring_of_unicycles_jams_without_give_up_and_clears_with_it():
    jammed, grasped = _ring(600, give_up=0.0)
    assert set(jammed.states_by_robot()) == {"ACQUIRE_RED"} and not grasped
    freed, grasped = _ring(1200)
    assert freed.give_ups >= 1 and grasped  # the ring broke up and someone took the attractor


def test_the_seed_2_run_delivers_at_least_half_the_holonomic_count():
    holonomic, _ = _delivered(1500)
    unicycle, _ = _delivered(1500, kinematics="unicycle")
    assert unicycle >= holonomic / 2  # before the give-up: 6 against 34 at 1500 steps


def test_the_default_holonomic_run_never_gives_up_here():
    assert _delivered(1500) == (_delivered(1500, give_up=0.0)[0], 0)


def test_unicycle_robots_with_realistic_sensors_still_forage():
    """A 180-degree view, a 0.1 m error correlated over 2 s and one look in ten missed, on a unicycle:
    at least half the holonomic deliveries over seeds 0-2 (3,000 steps, seeds 0-9: 0.7-1.1 of them)."""
    realistic = {"kinematics": "unicycle", "fov": 180.0, "sensor_noise": 0.1, "noise_tau": 2.0,
                 "miss_prob": 0.1}
    totals = []
    for params in ({}, realistic):
        total = 0
        for seed in range(3):
            sim = make_task("foraging", robots=4, seed=seed, **params)
            for _ in range(1000):
                sim.step()
            total += sum(sim.delivered.values())
        totals.append(total)
    assert totals[1] >= totals[0] / 2 > 0
