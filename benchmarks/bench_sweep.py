"""Sweep wall time: the same grid in this process and on LocalClusters of 1 and 2 processes.

    python benchmarks/bench_sweep.py [--repeats 3] [--steps 1500]

Prints one table row per executor: median wall time of the whole sweep (cluster start-up included)
and the speed-up over running in this process. Every repetition writes into a fresh folder.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from fsmlang.experiments import run_sweep
from fsmlang.experiments.cluster import dask_executor, in_process

SPEC = str(Path(__file__).resolve().parents[1] / "specs" / "hom_for.fsp")


def time_sweep(executor, steps: int, robots: str, seeds: int) -> float:
    """Seconds for one sweep of the grid into a new folder."""
    with tempfile.TemporaryDirectory() as out:
        started = time.perf_counter()
        run_sweep("foraging", out, specs=[SPEC], robots=robots, seeds=seeds, steps=steps,
                  executor=executor, progress=False)
        return time.perf_counter() - started


def main() -> None:
    """Time each executor and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--steps", type=int, default=1500)
    parser.add_argument("--robots", default="4,8")
    parser.add_argument("--seeds", type=int, default=4)
    args = parser.parse_args()
    runs = len(args.robots.split(",")) * args.seeds
    print(f"foraging sweep: {runs} runs of {args.steps} steps (robots {args.robots}), "
          f"median of {args.repeats}")
    print(f"{'executor':<22}{'wall [s]':>10}{'speed-up':>10}")
    base = None
    for name, executor in (("in this process", in_process),
                           ("LocalCluster, 1 proc", dask_executor(workers=1)),
                           ("LocalCluster, 2 procs", dask_executor(workers=2))):
        wall = statistics.median(time_sweep(executor, args.steps, args.robots, args.seeds)
                                 for _ in range(args.repeats))
        base = wall if base is None else base
        print(f"{name:<22}{wall:>10.2f}{base / wall:>10.2f}")


if __name__ == "__main__":
    main()
