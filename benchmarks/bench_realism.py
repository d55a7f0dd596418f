"""Task performance under realism options (issue 32): unicycle foraging beside holonomic, seeds 0-9.

Four robots, the default 3,000 steps (5 simulated minutes). The claim checked: on every seed the
unicycle team delivers at least half of what the holonomic team delivers (before the give-up
releaser, seed 2 jammed: 6 against 53). `--give-up 0` shows the jam again. The last column adds
what real sensors do to the unicycle team (REALISTIC: a 180-degree field of view, a 0.1 m error
correlated over 2 s, one look in ten missed); it is printed, not part of the claim.

    python benchmarks/bench_realism.py [--seeds 10] [--steps 3000] [--give-up 30]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


REALISTIC = {"kinematics": "unicycle", "fov": 180.0, "sensor_noise": 0.1, "noise_tau": 2.0,
             "miss_prob": 0.1}


def delivered(seed: int, steps: int, **params) -> int:
    """Attractors a 4-robot foraging team delivers in `steps` steps."""
    from fsmlang.sim import make_task

    sim = make_task("foraging", robots=4, seed=seed, **params)
    for _ in range(steps):
        sim.step()
    return sum(sim.delivered.values())


def main(argv: list[str] | None = None) -> int:
    """Print one line per seed and exit 1 if any seed's unicycle count is under half the holonomic."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--give-up", type=float, default=30.0, help="[s] the foraging give_up parameter")
    args = ap.parse_args(argv)
    worst = float("inf")
    print("seed  holonomic  unicycle  ratio  realistic")
    for seed in range(args.seeds):
        h = delivered(seed, args.steps, give_up=args.give_up)
        u = delivered(seed, args.steps, kinematics="unicycle", give_up=args.give_up)
        r = delivered(seed, args.steps, give_up=args.give_up, **REALISTIC)
        ratio = u / h if h else float("inf")
        worst = min(worst, ratio)
        print(f"{seed:4d}  {h:9d}  {u:8d}  {ratio:5.2f}  {r:9d}")
    print(f"worst ratio {worst:.2f} (claim: >= 0.5)")
    return 0 if worst >= 0.5 else 1


if __name__ == "__main__":
    sys.exit(main())
