"""Simulator speed: full foraging steps per second at 10 to 10,000 robots, and the overhead of the
full step over a bare vectorised numpy step of the same Ge & Cui fields.

    python benchmarks/bench_sim.py [--repeats 5] [--area-per-robot 1.25] [--profile 1000]

Prints medians of several timed runs (CPU time of this process), each on a freshly built world
(same seed), so the crowd has no time to thin out. Targets (issue 17, goal 6): full/bare <= 2 at
10 and at 1,000 robots; a step at 10,000 robots faster than real time (under dt = 0.1 s). The
ratios are timed after the table, with the allocator in its steady state: until a large array has
been freed, glibc hands out every temporary above 128 kB as fresh mmap'ed pages, which slows the
bare step (its temporaries are that size) much more than the full one (once measured: bare 377
against 673 steps/s, full 231 against 314) and would flatter the ratio.

The bare step is the least a full step must do, in plain numpy: attraction to a target, pairwise
repulsion, clipping, integration. Its neighbour search is timed both ways a numpy author would
write it, and the faster one is the reference: a cKDTree, and (up to DENSE_BARE_MAX robots) every
pair i < j from np.triu_indices built once, kept when within the radius.

Density. The speed reference of shared/potential-fields.md §6 (a numpy prototype) has about 12
neighbour pairs per robot within the pair-search radius 2R + ρ_0 + (2 v_max)²/(2 a_max) = 1.3 m. The
foraging task's own arena (25 m² per robot, robots starting in its central 16%) gives under 1 pair
per robot, which makes the bare step (almost no pair work) artificially cheap and the ratio
pessimistic. So the benchmark arena has AREA_PER_ROBOT = 1.25 m² per robot: the starting block then
holds 5 robots per m² (robots cover about a third of its floor) and the search finds about 12 pairs
per robot; the figure measured during the timed steps is printed with each row. (Ten robots still
start in a 4 m × 4 m block, the arena's 10 m minimum side: under 1 pair per robot.)
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import statistics
import time

import numpy as np
from scipy.spatial import cKDTree

from fsmlang.sim import kernels as small_team
from fsmlang.sim.tasks.foraging import ALPHA_P, ALPHA_V, Foraging
from fsmlang.sim.world import search_radius

DT = 0.1  # [s]
STEPS = {10: 400, 100: 200, 1000: 80, 10_000: 8}  # timed steps per run
AREA_PER_ROBOT = 1.25  # [m^2] benchmark arena area per robot (about 12 pairs per robot; see above)
TARGET_REACH = 0.5  # [m] bare-step target distance: its crowd keeps the full step's pair density
ATTRACTORS = 2.5  # of each colour per robot (the task's default grew to 10 for the studies)
WARM_UP = 3  # steps run before timing (initial overlaps resolved, states changed)
RATIO_SIZES = (10, 100, 1000)  # robots at which full/bare is timed
DENSE_BARE_MAX = 100  # robots up to which the bare step is also timed with the all-pairs search
BLOCKS = 8  # turns in which the full and bare steps of a ratio run are timed, alternating
PROFILED = ("perceive", "neighbour_pairs", "total_repulsion", "command", "step",
            "resolve_contacts", "after_move", "integrate")  # functions the profile table lists


def foraging_world(n: int, seed: int = 0, area_per_robot: float = AREA_PER_ROBOT) -> Foraging:
    """A foraging world of n robots, a few steps in (robots moving, some states changed)."""
    # 2.5 attractors of each colour per robot: the workload every earlier figure was measured on
    sim = Foraging(None, n, np.random.default_rng(seed), area_per_robot=area_per_robot,
                   attractors_per_colour_per_robot=ATTRACTORS)
    for _ in range(WARM_UP):
        sim.step()
    return sim


def pairs_per_robot(pos: np.ndarray, radius: float) -> float:
    """Neighbour pairs within `radius` per robot."""
    return len(cKDTree(pos).query_pairs(radius)) / len(pos)


class BareStep:
    """Ge & Cui attraction (m = n = 2) to a fixed target per robot plus pairwise Ge & Cui repulsion
    over cKDTree pairs, clipped and integrated: the least a full step must do, in plain numpy.

    Row gathers use take(), the fastest plain numpy has (fancy indexing p[j] of (n, 2) rows is
    several times slower and would flatter the ratio). Each target lies TARGET_REACH away in a
    random direction, so the crowd spreads about as the foraging one does and keeps its pair density
    (both are printed; targets through the crowd would pack it, far ones would thin it and make the
    reference cheaper)."""

    def __init__(self, sim: Foraging, seed: int = 0, fancy: bool = False,
                 dense: bool = False) -> None:
        self.fancy = fancy  # gather rows by p[j], as the reference was first written (slower)
        self.pos, self.vel = sim.pos.copy(), sim.vel.copy()
        angle = np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi, len(sim.pos))
        self.target = sim.pos + TARGET_REACH * np.stack([np.cos(angle), np.sin(angle)], 1)
        self.radius = search_radius(sim.robot, sim.gains)
        self.r, self.v_max, self.a_max = sim.robot.radius, sim.robot.v_max, sim.robot.a_max
        self.eta, self.rho_0 = sim.gains.eta, sim.gains.rho_0
        # dense: every pair i < j, built once, kept each step when within the radius
        self.all_pairs = np.triu_indices(len(sim.pos), 1) if dense else None

    def pairs(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pairs (i, j) within the search radius: all pairs filtered, or a cKDTree query."""
        if self.all_pairs is not None:
            i, j = self.all_pairs
            d = p.take(j, axis=0) - p.take(i, axis=0)
            keep = np.flatnonzero((d * d).sum(1) <= self.radius * self.radius)
            return i.take(keep), j.take(keep)
        ij = cKDTree(p).query_pairs(self.radius, output_type="ndarray")
        i, j = np.ascontiguousarray(ij.T)
        return i, j

    def __call__(self) -> None:
        p, v, n = self.pos, self.vel, len(self.pos)
        f = 2 * ALPHA_P * (self.target - p) - 2 * ALPHA_V * v
        i, j = self.pairs(p)
        rows = (lambda a, k: a[k]) if self.fancy else (lambda a, k: a.take(k, axis=0))
        d = rows(p, j) - rows(p, i)  # take(): several times faster than p[j]
        dist = np.sqrt((d * d).sum(1))
        nro = d / dist[:, None]
        vrel = rows(v, i) - rows(v, j)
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


def _rate(step, steps: int) -> float:
    """Steps per CPU second of `steps` calls of `step`: this process's CPU time (numpy and the
    cKDTree run on one thread), so the load other processes put on a shared machine does not count
    (on an idle machine it is the wall time)."""
    t = time.process_time()
    for _ in range(steps):
        step()
    return steps / (time.process_time() - t)


def _interleaved_rates(steps: dict, total: int, blocks: int = BLOCKS) -> dict[str, float]:
    """Steps per CPU second of each of `steps` over `total` calls, timed in `blocks` turns of
    total/blocks calls each, taken in turn, so a change of the machine's load hits all alike."""
    spent = dict.fromkeys(steps, 0.0)
    per = max(1, total // blocks)
    for _ in range(blocks):
        for name, step in steps.items():
            t = time.process_time()
            for _ in range(per):
                step()
            spent[name] += time.process_time() - t
    return {name: per * blocks / t for name, t in spent.items()}


def speed_row(n: int, repeats: int, area: float) -> tuple[float, float]:
    """(median full steps/s, mean pairs per robot over the timed steps) for n robots."""
    rates, density = [], []
    for _ in range(repeats):
        sim = foraging_world(n, area_per_robot=area)
        density.append(pairs_per_robot(sim.pos, sim.radius))
        rates.append(_rate(sim.step, STEPS[n]))
        density.append(pairs_per_robot(sim.pos, sim.radius))
    return statistics.median(rates), float(np.mean(density))


def ratio_row(n: int, repeats: int, area: float) -> dict:
    """Medians of full and bare steps/s at n robots, timed on fresh worlds in alternating blocks
    (all see the same machine load): 'full', 'kdtree' (bare, cKDTree pairs), 'dense' (bare, all pairs; up to
    DENSE_BARE_MAX robots), 'fancy' (bare with p[j] gathers; at 1,000 robots), 'bare' (the faster
    bare search), and the mean pairs per robot of the full and the bare runs."""
    rates: dict[str, list[float]] = {}
    full_pairs, bare_pairs = [], []
    for _ in range(repeats):
        sim = foraging_world(n, area_per_robot=area)
        steps = {"full": sim.step, "kdtree": BareStep(sim)}
        if n <= DENSE_BARE_MAX:
            steps["dense"] = BareStep(sim, dense=True)
        if n == 1000:
            steps["fancy"] = BareStep(sim, fancy=True)
        for name, rate in _interleaved_rates(steps, STEPS[n]).items():
            rates.setdefault(name, []).append(rate)
        full_pairs.append(pairs_per_robot(sim.pos, sim.radius))
        bare_pairs.append(pairs_per_robot(steps["kdtree"].pos, steps["kdtree"].radius))
    out = {name: statistics.median(r) for name, r in rates.items()}
    out["bare"] = max(out["kdtree"], out.get("dense", 0.0))
    out["full_pairs"], out["bare_pairs"] = float(np.mean(full_pairs)), float(np.mean(bare_pairs))
    return out


def profile_table(n: int, area: float) -> None:
    """cProfile of the full step at n robots: cumulative time of its stages, share of the step."""
    sim = foraging_world(n, area_per_robot=area)
    prof = cProfile.Profile()
    prof.enable()
    for _ in range(STEPS[n]):
        sim.step()
    prof.disable()
    stats = pstats.Stats(prof).stats
    total = max(v[3] for (path, _, name), v in stats.items() if name == "step" and "base.py" in path)
    print(f"\nprofile of {STEPS[n]} full steps at {n} robots ({1e3 * total / STEPS[n]:.1f} ms a "
          "step under cProfile):")
    rows = {}
    for (path, _, name), v in stats.items():
        if name in PROFILED and "fsmlang/sim" in path:
            key = f"{path.split('fsmlang/sim/')[-1]}:{name}"
            rows[key] = rows.get(key, 0.0) + v[3]
    for key, t in sorted(rows.items(), key=lambda kv: -kv[1]):
        print(f"  {key:<34} {1e3 * t / STEPS[n]:8.2f} ms  {100 * t / total:5.1f} %")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--area-per-robot", type=float, default=AREA_PER_ROBOT,
                    help="benchmark arena area per robot [m^2] (the foraging task's own: 25)")
    ap.add_argument("--profile", type=int, choices=sorted(STEPS), default=None,
                    help="also print a stage profile of the full step at this many robots")
    args = ap.parse_args()
    area = args.area_per_robot
    # a long run's steady state: the compiled small-team loops (fsmlang.sim.densejit), which a
    # process loads after its first 1,000 steps, are loaded before anything is timed
    small_team.set_compiled(True)
    print(f"arena {area:g} m^2 per robot; full foraging step, median of {args.repeats} runs")
    print(f"{'robots':>8} {'pairs/robot':>12} {'steps/s':>10} {'robot-steps/s':>14}")
    table = {}
    for n in STEPS:
        rate, density = speed_row(n, args.repeats, area)
        table[n] = rate
        print(f"{n:>8} {density:>12.1f} {rate:>10.1f} {rate * n:>14.0f}")
    print("\nfull step / bare numpy step (same robots, fields and integration; bare = the faster of "
          "its cKDTree and all-pairs searches):")
    for n in RATIO_SIZES:
        r = ratio_row(n, args.repeats, area)
        dense = f", all-pairs {r['dense']:.0f}" if "dense" in r else ""
        print(f"  {n:>5} robots: full {r['full']:.1f} steps/s ({r['full_pairs']:.1f} pairs per "
              f"robot), bare {r['bare']:.1f} steps/s (cKDTree {r['kdtree']:.0f}{dense}; "
              f"{r['bare_pairs']:.1f} pairs per robot): ratio full/bare = "
              f"{r['bare'] / r['full']:.2f} (target <= 2)")
        if "fancy" in r:
            print(f"         (bare with fancy-index gathers, as first written: {r['fancy']:.1f} "
                  f"steps/s, ratio {r['fancy'] / r['full']:.2f})")
    small_team.set_compiled(False)
    r = ratio_row(10, args.repeats, area)
    small_team.set_compiled(True)
    print(f"     10 robots, numpy alone (a run's first {small_team.COMPILE_AFTER:,} steps, before the "
          f"compiled loops load): full {r['full']:.1f} steps/s, ratio {r['bare'] / r['full']:.2f}")
    big = max(STEPS)
    step_time = 1.0 / table[big]
    dt = Foraging.dt  # the simulated time a full step advances
    print(f"  {big:,} robots: {step_time:.3f} s a step against dt = {dt} s: "
          f"{dt / step_time:.1f}x real time (target > 1)")
    if args.profile:
        profile_table(args.profile, area)


if __name__ == "__main__":
    main()
