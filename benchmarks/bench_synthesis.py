"""Benchmark of controller synthesis: N robots sharing one bin, GR(1), explicit against symbolic engine.

    python benchmarks/bench_synthesis.py              # N = 2, 3, ... until a run passes --limit s
    python benchmarks/bench_synthesis.py -n 2 4 6 --runs 3

The family: robot i requests the bin, is let in (`r.i.enter`, the only controllable actions), works
there as long as it likes and leaves; MUTEX allows one robot inside; every robot that waits must be
served again and again, assuming the bin is free infinitely often. Each N and engine runs in a fresh
subprocess (its peak memory its own) and is abandoned past --limit seconds; seconds are medians of
--runs runs of `synthesise` alone, the controller's construction included.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def bin_family(n: int):
    """The environment (one LTS per robot) and the goal for N robots sharing a bin."""
    sys.path.insert(0, str(REPO))
    from fsmlang.analysis.ltl import And, Atom, Fluent, Not
    from fsmlang.analysis.synthesis import Goal, Proposition
    from fsmlang.model.lts import ERROR, lts_from_labelled

    robots = [lts_from_labelled(f"R{i}", ["IDLE", "WAIT", "IN"],
                                [(0, f"r.{i}.request", 1), (1, f"r.{i}.enter", 2), (2, f"r.{i}.work", 2),
                                 (2, f"r.{i}.leave", 0)]) for i in range(1, n + 1)]
    rows = []
    for i in range(1, n + 1):
        rows.append((0, f"r.{i}.enter", i))
        rows.append((0, f"r.{i}.leave", ERROR))
        rows.append((i, f"r.{i}.leave", 0))
        for j in range(1, n + 1):
            rows.append((i, f"r.{j}.enter", ERROR))
            if j != i:
                rows.append((i, f"r.{j}.leave", ERROR))
    mutex = lts_from_labelled("MUTEX", ["FREE", *[f"IN{i}" for i in range(1, n + 1)]], rows)
    fluents = {}
    free = None
    for i in range(1, n + 1):
        fluents[f"Waiting{i}"] = Fluent(f"Waiting{i}", frozenset({f"r.{i}.request"}),
                                        frozenset({f"r.{i}.enter"}))
        fluents[f"Inside{i}"] = Fluent(f"Inside{i}", frozenset({f"r.{i}.enter"}),
                                       frozenset({f"r.{i}.leave"}))
        out = Not(Atom(f"Inside{i}"))
        free = out if free is None else And(free, out)
    goal = Goal("SHARE", controllable=frozenset(f"r.{i}.enter" for i in range(1, n + 1)),
                safety=(mutex,), fluents=fluents,
                assumptions=(Proposition("BIN_FREED", free),),
                liveness=tuple(Proposition(f"SERVED{i}", Not(Atom(f"Waiting{i}")))
                               for i in range(1, n + 1)))
    return robots, goal


def one_run(n: int, engine: str) -> dict:
    """Synthesise the controller for N robots once in this process and return its figures."""
    import resource
    import time

    from fsmlang.analysis.synthesis import synthesise

    robots, goal = bin_family(n)
    start = time.perf_counter()
    result = synthesise(robots, goal, name="C", engine=engine)
    seconds = time.perf_counter() - start
    return {"n": n, "engine": engine, "seconds": seconds, "realisable": result.realisable,
            "game_states": result.game_states, "winning": result.winning_states,
            "controller_states": result.controller.n_states if result.controller else 0,
            "peak_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


def measure(n: int, engine: str, runs: int, limit: float) -> dict | None:
    """Median figures of `runs` fresh-process runs, or None when one run passes `limit` seconds."""
    got = []
    for _ in range(runs):
        try:
            out = subprocess.run([sys.executable, __file__, "--one", str(n), engine], capture_output=True,
                                 text=True, timeout=limit, check=True)
        except subprocess.TimeoutExpired:
            return None
        got.append(json.loads(out.stdout))
    best = dict(got[0])
    best["seconds"] = statistics.median(g["seconds"] for g in got)
    best["peak_mib"] = max(g["peak_mib"] for g in got)
    return best


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-n", type=int, nargs="*", help="robot counts (default: 2, 3, ... until the limit)")
    ap.add_argument("--runs", type=int, default=3, help="runs per size (median)")
    ap.add_argument("--limit", type=float, default=60.0, help="seconds a run may take")
    ap.add_argument("--one", nargs=2, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one:
        print(json.dumps(one_run(int(args.one[0]), args.one[1])))
        return 0
    sizes = args.n or list(range(2, 40))
    print(f"{'N':>3} {'engine':>9} {'game states':>12} {'controller':>11} {'seconds':>9} "
          f"{'peak MiB':>9} {'sym/exp':>8}")
    largest = {}
    for engine_pair_n in sizes:
        row = {}
        for engine in ("explicit", "symbolic"):
            if engine in largest and largest[engine] < engine_pair_n:
                continue
            got = measure(engine_pair_n, engine, args.runs, args.limit)
            if got is None:
                largest[engine] = engine_pair_n - 1
                print(f"{engine_pair_n:>3} {engine:>9}   over {args.limit:.0f} s")
                continue
            row[engine] = got
        if not row:
            break
        for engine, got in row.items():
            ratio = ""
            if engine == "symbolic" and "explicit" in row:
                ratio = f"{got['seconds'] / row['explicit']['seconds']:.2f}"
                assert (got["realisable"], got["winning"], got["controller_states"]) == (
                    row["explicit"]["realisable"], row["explicit"]["winning"],
                    row["explicit"]["controller_states"]), "the engines disagree"
            print(f"{got['n']:>3} {engine:>9} {got['game_states']:>12,} {got['controller_states']:>11,} "
                  f"{got['seconds']:>9.3f} {got['peak_mib']:>9.0f} {ratio:>8}", flush=True)
    for engine in ("explicit", "symbolic"):
        if engine in largest:
            print(f"largest N within {args.limit:.0f} s, {engine}: {largest[engine]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
