"""Unicycle foraging does not jam: the give-up releaser frees robots stalled round one attractor
(issue 32: seed 2, 4 robots, all four in ACQUIRE_RED from step 300 on). benchmarks/bench_realism.py
runs seeds 0-9 at full length."""

from fsmlang.sim import make_task


def _delivered(steps: int, **params) -> tuple[int, int]:
    sim = make_task("foraging", robots=4, seed=2, **params)
    for _ in range(steps):
        sim.step()
    return sum(sim.delivered.values()), sim.give_ups


def test_the_seed_2_jam_stalls_without_give_up_and_clears_with_it():
    holonomic, _ = _delivered(1500)
    jammed, _ = _delivered(1500, kinematics="unicycle", give_up=0.0)
    freed, give_ups = _delivered(1500, kinematics="unicycle")
    assert jammed < holonomic / 2  # the defect: stuck from step 300
    assert give_ups >= 1 and freed >= holonomic / 2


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
