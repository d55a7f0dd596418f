"""Run every benchmark in turn and print their tables (the README's benchmark command).

    python benchmarks/run_all.py            # all, with each benchmark's default sizes
    python benchmarks/run_all.py --quick    # fewer repetitions, for a first look

Machines are shared and noisy: compare figures by the ratios each benchmark takes in one run.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

BENCHMARKS = [
    ("front end: parse throughput and cold start", "bench_frontend.py", [], ["--runs", "3"]),
    ("one large explicit process: check beside LTSA", "bench_single.py", [], ["--runs", "3"]),
    ("start-up: `fsmlang check` of a one-line spec beside `python -c pass`", "bench_startup.py", [],
     ["--runs", "5"]),
    ("explicit engine: dining philosophers", "bench_explicit.py", [], ["--repeats", "1"]),
    ("peers: SPIN on the same model, partial-order reduction", "bench_peers.py", [],
     ["--runs", "1"]),
    ("symbolic engine: dining philosophers", "bench_symbolic.py", ["--progress"],
     ["--runs", "1", "--progress"]),
    ("team controller", "bench_controller.py", [], []),
    ("simulator", "bench_sim.py", [], ["--repeats", "2"]),
    ("realism: unicycle foraging beside holonomic, seeds 0-9", "bench_realism.py", [],
     ["--seeds", "3"]),
    ("controller synthesis: N robots sharing a bin", "bench_synthesis.py", ["--runs", "1"],
     ["--runs", "1", "-n", "2", "4", "6"]),
    ("studio: diagnostics latency, with and without a big check", "bench_studio.py", [],
     ["--requests", "40"]),
    ("language server: diagnostics of a 1 MB spec", "bench_lsp.py", [], ["--runs", "1"]),
    ("memory budget: 10^12-state composition", "bench_memory.py", [], ["--quick"]),
]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}")
    failed = 0
    for title, script, full, quick in BENCHMARKS:
        print(f"\n### {title} ({script})", flush=True)
        code = subprocess.call([sys.executable, str(HERE / script), *(quick if args.quick else full)])
        failed += code != 0
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
