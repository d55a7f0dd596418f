"""Explicit-state search speed on the dining philosophers: N, states, transitions, seconds, states/s, memory.

    python benchmarks/bench_explicit.py            # N = 5..8, median of 3 runs
    python benchmarks/bench_explicit.py --n9       # also N = 9 (10,077,696 states)
    python benchmarks/bench_explicit.py --profile 7  # cProfile of one search, top functions
    python benchmarks/bench_explicit.py --progress --only 7  # the search, then LTSA's progress check

The model is the corpus' DINERS: PHIL = (sitdown->right.get->left.get->eat->left.put->right.put->
arise->PHIL), FORK = (get->put->FORK), ||DINERS(N) = forall[i] (phil[i]:PHIL ||
{phil[i].left, phil[(i-1+N)%N].right}::FORK). Peak memory is the process's maximum resident size.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import resource
import statistics
import time

from fsmlang.analysis.search import search
from fsmlang.model import ops
from fsmlang.model.compose import Product
from fsmlang.model.lts import lts_from_labelled

PHIL = lts_from_labelled("PHIL", [f"P{i}" for i in range(7)], [
    (0, "sitdown", 1), (1, "right.get", 2), (2, "left.get", 3), (3, "eat", 4),
    (4, "left.put", 5), (5, "right.put", 6), (6, "arise", 0)])
FORK = lts_from_labelled("FORK", ["F0", "F1"], [(0, "get", 1), (1, "put", 0)])


def diners(n: int) -> Product:
    """The corpus' DINERS(N) as a lazy product."""
    comps = []
    for i in range(n):
        comps.append(ops.prefix(PHIL, f"phil.{i}"))
        comps.append(ops.share(FORK, [f"phil.{i}.left", f"phil.{(i - 1 + n) % n}.right"]))
    return Product(tuple(comps), f"DINERS({n})")


def run(n: int, repeats: int, record_edges: bool, progress: bool = False) -> None:
    """Print one table row for N = n: the median of `repeats` searches (each followed by LTSA's
    default progress check, its seconds in a column of their own, when `progress`)."""
    from fsmlang.analysis.progress import progress_findings

    times, checks = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        r = search(diners(n), record_edges=record_edges or progress)
        times.append(time.perf_counter() - t0)
        if progress:
            t0 = time.perf_counter()
            progress_findings(r.graph)
            checks.append(time.perf_counter() - t0)
    sec = statistics.median(times)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB -> MiB on Linux
    extra = f"  progress {statistics.median(checks):.2f} s" if progress else ""
    print(f"{n:>2} {r.states:>11,} {r.transitions:>12,} {sec:>8.2f} {r.states / sec:>12,.0f} "
          f"{peak:>9,.0f}  {r.verdict}{extra}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n9", action="store_true", help="include N=9 (about a minute)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--edges", action="store_true", help="also record every edge (for progress/export)")
    ap.add_argument("--profile", type=int, metavar="N", help="profile one search of DINERS(N)")
    ap.add_argument("--progress", action="store_true", help="time LTSA's default progress check too")
    ap.add_argument("--only", type=int, metavar="N", help="just DINERS(N)")
    args = ap.parse_args()
    if args.profile:
        prof = cProfile.Profile()
        prof.runcall(search, diners(args.profile), record_edges=args.edges)
        pstats.Stats(prof).sort_stats("cumulative").print_stats(18)
        return
    print(" N      states  transitions  seconds     states/s  peak MiB  verdict")
    for n in [args.only] if args.only else [5, 6, 7, 8] + ([9] if args.n9 else []):
        run(n, 1 if n >= 9 else args.repeats, args.edges, args.progress)


if __name__ == "__main__":
    main()
