"""Peak memory of `fsmlang check` on a 10^12-state composition against its --max-memory budget.

    python benchmarks/bench_memory.py                   # the default budget (a quarter of RAM, <= 4 GiB)
    python benchmarks/bench_memory.py --budget 1G       # a given budget

Twelve independent ten-state counters compose to 10^12 states: no budget holds them, so the run must
end with the positioned state-explosion message (exit 2) and a peak resident memory within the
budget. Each run is a fresh `fsmlang` process; its peak is the child's ru_maxrss.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SPEC = """// 12 independent counters of 10 states: 10^12 states in all
C = C[0],
C[i:0..9] = (tick[i] -> C[(i + 1) % 10]).
||BIG = (forall [k:1..12] c[k]:C).
"""


def fsmlang() -> str:
    """The fsmlang script beside this interpreter."""
    exe = Path(sys.executable).with_name("fsmlang")
    return str(exe) if exe.exists() else "fsmlang"


def run(budget: str | None) -> dict:
    """One check of the big spec: exit code, seconds, peak resident bytes, last message line."""
    with tempfile.TemporaryDirectory() as d:
        spec = Path(d) / "big.fsp"
        spec.write_text(SPEC, encoding="utf-8")
        cmd = [fsmlang(), "check", str(spec)] + (["--max-memory", budget] if budget else [])
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True)
        secs = time.perf_counter() - t0
        peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024
    message = next((ln for ln in proc.stdout.splitlines() + proc.stderr.splitlines()
                    if "memory budget" in ln or "error" in ln), "")
    return {"rc": proc.returncode, "seconds": secs, "peak": peak, "message": message.strip()}


def main() -> int:
    """Run and print one table row; exit 1 when the peak passes the budget or the run did not stop."""
    from fsmlang.fileio import parse_size, size_text
    from fsmlang.model.budget import default_max_memory

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budget", default=None, help="--max-memory for the run (default: fsmlang's)")
    ap.add_argument("--quick", action="store_true", help="a 512M budget instead of the default")
    args = ap.parse_args()
    budget = "512M" if args.quick and not args.budget else args.budget
    limit = parse_size(budget) if budget else default_max_memory()
    r = run(budget)
    ok = r["rc"] == 2 and "memory budget" in r["message"] and r["peak"] <= limit
    print(f"{'budget':>10} {'peak RSS':>10} {'peak/budget':>11} {'seconds':>8} {'exit':>4}")
    print(f"{size_text(limit):>10} {size_text(r['peak']):>10} {r['peak'] / limit:>11.2f} "
          f"{r['seconds']:>8.1f} {r['rc']:>4}")
    print(f"  {r['message']}")
    print(f"  {'OK: stopped within the budget' if ok else 'FAIL: the budget was not kept'} "
          f"(cpus {os.cpu_count()})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
