"""Team-controller throughput: HOM_FOR steps per second for 10, 1,000 and 10,000 robots.

Prints medians of several runs; each step draws from pre-generated random releaser matrices (20% of
releasers true), so the figure is the controller's cost alone. Run: python benchmarks/bench_controller.py
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import numpy as np

from fsmlang.controller import Controller, TeamController
from fsmlang.model.lts import LTS, lts_from_labelled

REPO = Path(__file__).resolve().parents[1]
RUNS = 7  # timed repetitions per size; the median is printed
DENSITY = 0.2  # fraction of releasers true at each step

PAPER_MOVES = [  # the paper's HOM_FOR, used until the front end can compile specs/hom_for.fsp
    ("OFF", "on", "WANDER"), ("WANDER", "red_visible", "ACQUIRE_RED"),
    ("WANDER", "blue_visible", "ACQUIRE_BLUE"), ("WANDER", "off", "OFF"),
    ("ACQUIRE_RED", "red_in_gripper", "DELIVER_RED"), ("ACQUIRE_RED", "not_red_visible", "WANDER"),
    ("DELIVER_RED", "close_to_red_bin", "WANDER"),
    ("ACQUIRE_BLUE", "blue_in_gripper", "DELIVER_BLUE"),
    ("ACQUIRE_BLUE", "not_blue_visible", "WANDER"), ("DELIVER_BLUE", "close_to_blue_bin", "WANDER"),
]


def hom_for() -> tuple[LTS, str]:
    """HOM_FOR from specs/hom_for.fsp when the front end exists, else built from the paper's moves."""
    import fsmlang

    spec = REPO / "specs" / "hom_for.fsp"
    if hasattr(fsmlang, "compile_lts") and spec.exists():
        return fsmlang.compile_lts(spec, "HOM_FOR"), "specs/hom_for.fsp"
    names = ["OFF", "WANDER", "ACQUIRE_RED", "DELIVER_RED", "ACQUIRE_BLUE", "DELIVER_BLUE"]
    ix = {n: i for i, n in enumerate(names)}
    return lts_from_labelled("HOM_FOR", names, [(ix[s], a, ix[d]) for s, a, d in PAPER_MOVES]), \
        "built by hand"


def team_steps_per_second(lts: LTS, n: int, steps: int, rng: np.random.Generator) -> float:
    """Median team steps per second over RUNS runs of `steps` steps."""
    team = TeamController(lts, n)
    pool = rng.random((16, n, len(team.releasers))) < DENSITY
    rates = []
    for _ in range(RUNS):
        team.reset()
        t0 = time.perf_counter()
        for k in range(steps):
            team.step(pool[k % 16])
        rates.append(steps / (time.perf_counter() - t0))
    return statistics.median(rates)


def scalar_steps_per_second(lts: LTS, steps: int, rng: np.random.Generator) -> float:
    """Median Controller.step calls per second (one robot, dict releasers)."""
    c = Controller(lts)
    pool = [dict(zip(c.releasers, row.tolist()))
            for row in rng.random((64, len(c.releasers))) < DENSITY]
    rates = []
    for _ in range(RUNS):
        c.reset()
        t0 = time.perf_counter()
        for k in range(steps):
            c.step(pool[k % 64])
        rates.append(steps / (time.perf_counter() - t0))
    return statistics.median(rates)


def main() -> None:
    lts, source = hom_for()
    rng = np.random.default_rng(0)
    print(f"HOM_FOR ({source}): {lts.n_states} states, {len(lts.alphabet)} releasers; "
          f"median of {RUNS} runs")
    print(f"{'robots':>8} {'steps/s':>12} {'robot-steps/s':>15} {'us/step':>9}")
    for n, steps in ((10, 5000), (1_000, 2000), (10_000, 500)):
        rate = team_steps_per_second(lts, n, steps, rng)
        print(f"{n:>8,} {rate:>12,.0f} {rate * n:>15,.0f} {1e6 / rate:>9.1f}")
    rate = scalar_steps_per_second(lts, 20000, rng)
    print(f"scalar Controller.step: {rate:,.0f} steps/s ({1e6 / rate:.2f} us/step)")


if __name__ == "__main__":
    main()
