"""Simulator speed: full foraging steps per second at 10 to 10,000 robots, and the overhead of the
full step over a bare vectorised numpy step of the same Ge & Cui fields with cKDTree neighbours.

    python benchmarks/bench_sim.py [--repeats 5]

Prints medians of several timed runs. Targets: full/bare <= 2 at 1,000 robots; >= 10 steps/s at 10,000.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from scipy.spatial import cKDTree

from fsmlang.sim.tasks.foraging import ALPHA_P, ALPHA_V, Foraging
from fsmlang.sim.world import search_radius

DT = 0.1  # [s]
STEPS = {10: 400, 100: 200, 1000: 40, 10_000: 6}  # timed steps per run
AREA_PER_ROBOT = 1.25  # [m^2] benchmark arena area per robot (see foraging_world)


def _median_rate(step, steps: int, repeats: int) -> float:
    """Median steps per second of `repeats` runs of `steps` calls."""
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(steps):
            step()
        rates.append(steps / (time.perf_counter() - t))
    return statistics.median(rates)


def foraging_world(n: int, seed: int = 0) -> Foraging:
    """A foraging world of n robots, a few steps in (robots moving, some states changed)."""
    sim = Foraging(None, n, np.random.default_rng(seed), area_per_robot=AREA_PER_ROBOT)
    for _ in range(3):
        sim.step()
    return sim


class BareStep:
    """Ge & Cui attraction (m = n = 2) to a fixed target per robot plus pairwise Ge & Cui repulsion
    over cKDTree pairs, clipped and integrated: the least a full step must do, in plain numpy."""

    def __init__(self, sim: Foraging) -> None:
        self.pos, self.vel = sim.pos.copy(), sim.vel.copy()
        self.target = sim.pos[::-1].copy()
        self.radius = search_radius(sim.robot, sim.gains)
        self.r, self.v_max, self.a_max = sim.robot.radius, sim.robot.v_max, sim.robot.a_max
        self.eta, self.rho_0 = sim.gains.eta, sim.gains.rho_0

    def __call__(self) -> None:
        p, v, n = self.pos, self.vel, len(self.pos)
        f = 2 * ALPHA_P * (self.target - p) - 2 * ALPHA_V * v
        ij = cKDTree(p).query_pairs(self.radius, output_type="ndarray")
        i, j = ij[:, 0], ij[:, 1]
        d = p[j] - p[i]
        dist = np.sqrt((d * d).sum(1))
        nro = d / dist[:, None]
        vrel = v[i] - v[j]
        vro = (vrel * nro).sum(1)
        rho_s = dist - 2 * self.r
        gap = rho_s - np.maximum(vro, 0) ** 2 / (2 * self.a_max)
        act = (vro > 0) & (gap > 0) & (gap < self.rho_0)
        g = np.where(act, gap, 1.0)
        k1 = np.where(act, -self.eta / g**2 * (1 + vro / self.a_max), 0.0)
        k2 = np.where(act, self.eta * vro / (np.where(act, rho_s, 1.0) * self.a_max * g**2), 0.0)
        fp = k1[:, None] * nro + k2[:, None] * (vrel - vro[:, None] * nro)
        f[:, 0] += np.bincount(i, fp[:, 0], n) - np.bincount(j, fp[:, 0], n)
        f[:, 1] += np.bincount(i, fp[:, 1], n) - np.bincount(j, fp[:, 1], n)
        a = np.linalg.norm(f, axis=1, keepdims=True)
        f *= np.minimum(1.0, self.a_max / np.maximum(a, 1e-12))
        v = v + f * DT
        s = np.linalg.norm(v, axis=1, keepdims=True)
        self.vel = v * np.minimum(1.0, self.v_max / np.maximum(s, 1e-12))
        self.pos = p + self.vel * DT


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    print(f"{'robots':>8} {'steps/s':>10} {'robot-steps/s':>14}   (full foraging step, median of "
          f"{args.repeats})")
    for n, steps in STEPS.items():
        sim = foraging_world(n)
        rate = _median_rate(sim.step, steps, args.repeats)
        print(f"{n:>8} {rate:>10.1f} {rate * n:>14.0f}")
    n = 1000
    sim = foraging_world(n)
    bare = BareStep(sim)
    full_rate, bare_rate = [], []
    for _ in range(args.repeats):  # interleaved, so both see the same machine load
        full_rate.append(_median_rate(sim.step, STEPS[n], 1))
        bare_rate.append(_median_rate(bare, STEPS[n], 1))
    f, b = statistics.median(full_rate), statistics.median(bare_rate)
    pairs = len(cKDTree(sim.pos).query_pairs(search_radius(sim.robot, sim.gains)))
    print(f"\n1,000 robots ({pairs / n:.1f} neighbour pairs per robot): full {f:.1f} steps/s, "
          f"bare numpy {b:.1f} steps/s, ratio full/bare = {b / f:.2f} (target <= 2)")


if __name__ == "__main__":
    main()
