"""The pair pre-filters of the physics leave every result bit for bit as the unfiltered code has it."""

import numpy as np
import pytest

from fsmlang.sim import world
from fsmlang.sim.fields import repulsive_force
from fsmlang.sim.world import (
    Arena,
    RepulsionGains,
    RobotSpec,
    integrate,
    neighbour_pairs,
    pairs_in_field,
    resolve_contacts,
    search_radius,
    total_repulsion,
)

ROBOT, GAINS = RobotSpec(), RepulsionGains()


def _crowd(seed: int, n: int = 400, side: float = 9.0):
    """A crowd of fast robots (about a third of the floor covered), many overlapping."""
    rng = np.random.default_rng(seed)
    pos = rng.uniform(0.2, side - 0.2, (n, 2))
    angle = rng.uniform(0, 2 * np.pi, n)
    vel = ROBOT.v_max * rng.uniform(0.3, 1.0, n)[:, None] * np.stack([np.cos(angle), np.sin(angle)], 1)
    return Arena(0.0, side, 0.0, side), pos, vel


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_filtered_physics_equals_unfiltered_bit_for_bit(monkeypatch, seed):
    arena, pos, vel = _crowd(seed)

    def run(min_pairs):
        monkeypatch.setattr(world, "FILTER_MIN_PAIRS", min_pairs)
        p, v, out = pos, vel, []
        for _ in range(15):
            pairs = neighbour_pairs(p, search_radius(ROBOT, GAINS))
            rep = total_repulsion(p, v, pairs, arena, ROBOT, GAINS)
            p, v = integrate(p, v, rep.force - 0.3 * v, 0.1, ROBOT)
            p, v = resolve_contacts(p, v, pairs, arena, ROBOT)
            out.append((rep.force, rep.unavoidable, p, v))
        return out

    filtered, plain = run(0), run(10**9)
    for a, b in zip(filtered, plain):
        for x, y in zip(a, b):
            assert np.array_equal(x, y)
    assert filtered[0][1].sum() > 0  # the crowd does reach the saturated case


def test_pairs_left_out_feel_no_force():
    _, pos, vel = _crowd(3)
    pairs = neighbour_pairs(pos, search_radius(ROBOT, GAINS))
    kept = set(zip(*pairs_in_field(pos, vel, pairs, ROBOT, GAINS)))
    assert 0 < len(kept) < len(pairs.i)
    out = np.array([(a, b) not in kept for a, b in zip(*pairs)])
    i, j = pairs.i[out], pairs.j[out]
    d = pos[j] - pos[i]
    gap = np.linalg.norm(d, axis=1) - 2 * ROBOT.radius
    rep = repulsive_force(pos[i], vel[i], pos[j], vel[j], gap, GAINS.eta, GAINS.rho_0, ROBOT.a_max)
    assert not rep.force.any() and not rep.unavoidable.any()
