"""fsmlang beside its peers in one run: SPIN on the same dining philosophers (start-up: bench_startup.py).

    python benchmarks/bench_peers.py                 # N = 8, medians of 3 runs
    python benchmarks/bench_peers.py -n 7 8 --runs 5
    python benchmarks/bench_peers.py --n10           # also N = 10 (60 million states), peak memory

Rows (each a median of --runs fresh processes, wall seconds):
- explicit: `fsmlang check --ignore progress --reduction none` on DINERS(N) (compose, deadlock and
  safety over the full state space) against SPIN 6 on the same model (`spin -a`, pan compiled with
  -DBFS -DSAFETY -DNOREDUCE, run with -E: full breadth-first search, as `-E` does not stop at the
  deadlock); SPIN's seconds are pan's own run, its compile time printed beside. Both report the
  same 1,679,616 states at N = 8.
- por: `fsmlang check --ignore progress` (partial-order reduction, the default) on DINERS(16).
- ltl (wall seconds, the child's CPU seconds beside): `fsmlang check --select ltl --reduction none`
  of one `assert` on a deadlock-free DINERS(7) (phil[0] takes its left fork first; 253,275
  states), PUT = [](phil[0].eat -> <> phil[0].left.put), which holds under LTSA's fair choice,
  against SPIN's nested depth-first search (`pan -a -f`, weak fairness, under which the same
  claim holds) on the same model; LTSA's published 1.8 s beside.
SPIN is Debian's `spin` package; this benchmark installs it with apt-get when it is absent.
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

FSMLANG = [sys.executable, "-m", "fsmlang.cli"]
DINERS_FSP = """PHIL = (sitdown->right.get->left.get->eat->left.put->right.put->arise->PHIL).
FORK = (get->put->FORK).
||DINERS(N={n}) = forall [i:0..N-1] (phil[i]:PHIL || {{phil[i].left, phil[((i-1)+N)%N].right}}::FORK).
"""
# The same model in Promela: one statement per FSP action; fork[i] is phil[i]'s left fork and
# phil[(i+1)%N]'s right one, as {phil[i].left, phil[i-1].right}::FORK shares them.
DINERS_PML = """#define N {n}
bit fork[N];
active [N] proctype phil() {{
  byte i = _pid;
  do
  :: skip;                                                       /* sitdown */
     atomic {{ fork[(i + 1) % N] == 0 -> fork[(i + 1) % N] = 1 }}; /* right.get */
     atomic {{ fork[i] == 0 -> fork[i] = 1 }};                     /* left.get */
     skip;                                                       /* eat */
     fork[i] = 0;                                                /* left.put */
     fork[(i + 1) % N] = 0;                                      /* right.put */
     skip                                                        /* arise */
  od
}}
"""


# The deadlock-free variant for the LTL row: phil[0] takes its left fork first and puts its right
# fork down first (LEFTY), and one assertion that holds under fair choice.
LTL_FSP = """PHIL = (sitdown->right.get->left.get->eat->left.put->right.put->arise->PHIL).
LEFTY = (sitdown->left.get->right.get->eat->right.put->left.put->arise->LEFTY).
FORK = (get->put->FORK).
||DINERS(N={n}) = (phil[0]:LEFTY || forall [i:1..N-1] phil[i]:PHIL
                 || forall [i:0..N-1] {{phil[i].left, phil[((i-1)+N)%N].right}}::FORK).
assert PUT = [](phil[0].eat -> <> phil[0].left.put)
"""
LTL_PML = """#define N {n}
bit fork[N];
active [N] proctype phil() {{
  byte i = _pid;
  do
  :: i == 0 ->                                                   /* LEFTY */
     skip;
     atomic {{ fork[i] == 0 -> fork[i] = 1 }};
     atomic {{ fork[(i + 1) % N] == 0 -> fork[(i + 1) % N] = 1 }};
eat: skip;
     fork[(i + 1) % N] = 0;
put: fork[i] = 0;
     skip
  :: i != 0 ->                                                   /* PHIL */
     skip;
     atomic {{ fork[(i + 1) % N] == 0 -> fork[(i + 1) % N] = 1 }};
     atomic {{ fork[i] == 0 -> fork[i] = 1 }};
     skip;
     fork[i] = 0;
     fork[(i + 1) % N] = 0;
     skip
  od
}}
ltl put {{ [] (phil[0]@eat -> <> phil[0]@put) }}
"""
LTSA_LTL_SECONDS = 1.8  # LTSA's published time for this check on DINERS(7)


def ensure_spin() -> bool:
    """SPIN and a C compiler on PATH, installing Debian's package when missing (root only)."""
    if shutil.which("spin") and shutil.which("gcc"):
        return True
    if os.geteuid() != 0 or not shutil.which("apt-get"):
        return False
    subprocess.run(["apt-get", "update", "-qq"], capture_output=True)
    subprocess.run(["apt-get", "install", "-y", "-qq", "spin", "gcc"], capture_output=True)
    return bool(shutil.which("spin") and shutil.which("gcc"))


def timed(cmd: list[str], cwd: str | None = None) -> tuple[float, str, int, float]:
    """(wall seconds, stdout+stderr, peak RSS of the child in MiB, its CPU seconds) of one command."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    sec = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime + after.ru_stime - usage.ru_utime - usage.ru_stime
    return sec, out.stdout + out.stderr, max(after.ru_maxrss, usage.ru_maxrss) // 1024, cpu


def spin_run(n: int, runs: int, work: Path) -> dict | None:
    """Median pan seconds (and compile seconds, stored states) of SPIN on DINERS(n)."""
    d = work / f"spin{n}"
    d.mkdir(exist_ok=True)
    (d / "diners.pml").write_text(DINERS_PML.format(n=n))
    start = time.perf_counter()
    subprocess.run(["spin", "-a", "diners.pml"], cwd=d, check=True, capture_output=True)
    subprocess.run(["gcc", "-O2", "-DBFS", "-DSAFETY", "-DNOREDUCE", "-o", "pan", "pan.c"], cwd=d,
                   check=True, capture_output=True)
    compile_sec = time.perf_counter() - start
    times, text = [], ""
    for _ in range(runs):
        # pan's default hash table (-w24) below 10 philosophers; 2^27 slots for 60 million states
        sec, text, _peak, _cpu = timed(["./pan", "-E", *(["-w27"] if n >= 10 else [])], cwd=str(d))
        times.append(sec)
    m = re.search(r"(\d+) states, stored", text)
    return {"seconds": statistics.median(times), "compile": compile_sec,
            "states": int(m.group(1)) if m else -1}


def spin_ltl_run(n: int, runs: int, work: Path) -> dict:
    """Median pan seconds of SPIN's nested depth-first search for the LTL row's claim on DINERS(n)."""
    d = work / f"spinltl{n}"
    d.mkdir(exist_ok=True)
    (d / "diners.pml").write_text(LTL_PML.format(n=n))
    start = time.perf_counter()
    subprocess.run(["spin", "-a", "diners.pml"], cwd=d, check=True, capture_output=True)
    subprocess.run(["gcc", "-O2", "-DNOREDUCE", f"-DNFAIR={(n + 1) // 2}", "-o", "pan", "pan.c"], cwd=d,
                   check=True, capture_output=True)
    compile_sec = time.perf_counter() - start
    times, cpus, text = [], [], ""
    for _ in range(runs):
        sec, text, _peak, cpu = timed(["./pan", "-a", "-f", "-m10000000"], cwd=str(d))
        times.append(sec)
        cpus.append(cpu)
    m = re.search(r"(\d+) states, stored", text)
    e = re.search(r"errors: (\d+)", text)
    return {"seconds": statistics.median(times), "cpu": statistics.median(cpus), "compile": compile_sec,
            "states": int(m.group(1)) if m else -1, "holds": bool(e and e.group(1) == "0")}


def ltl_row(n: int, runs: int, work: Path, have_spin: bool) -> None:
    """The LTL row: fsmlang's check of one assert beside SPIN's nested DFS and LTSA's figure."""
    spec = work / f"dinersltl{n}.lts"
    spec.write_text(LTL_FSP.format(n=n))
    subprocess.run([*FSMLANG, "check", str(spec)], capture_output=True)  # compiled code cached
    ours = fsmlang_run(spec, runs, "--select", "ltl", "--reduction", "none")
    holds = "holds" if "LTL property PUT holds" in ours["text"] else "VIOLATED?"
    if not have_spin:
        print(f"| ltl DINERS({n}) PUT | {ours['seconds']:.2f} | SPIN (absent) | - | - | "
              f"{ours['states']:,}; {holds}; LTSA {LTSA_LTL_SECONDS} s |")
        return
    peer = spin_ltl_run(n, runs, work)
    print(f"| ltl DINERS({n}) PUT (peak {ours['peak']:,} MiB) | {ours['seconds']:.2f} (CPU "
          f"{ours['cpu']:.2f}) | SPIN -a -f nested DFS (+{peer['compile']:.1f} s to compile) | "
          f"{peer['seconds']:.2f} (CPU {peer['cpu']:.2f}) | "
          f"{ours['seconds'] / peer['seconds']:.2f} | {ours['states']:,} / {peer['states']:,}; "
          f"{holds} / {'holds' if peer['holds'] else 'VIOLATED?'}; LTSA published "
          f"{LTSA_LTL_SECONDS} s |", flush=True)


def fsmlang_run(spec: Path, runs: int, *extra: str) -> dict:
    """Median wall seconds of `fsmlang check spec extra...`, its state count and peak memory."""
    times, cpus, text, peak = [], [], "", 0
    for _ in range(runs):
        sec, text, p, cpu = timed([*FSMLANG, "check", str(spec), *extra])
        times.append(sec)
        cpus.append(cpu)
        peak = max(peak, p)
    m = re.search(r"\(composite\): ([\d,]+) states", text)
    verdict = "DEADLOCK" if "Trace to DEADLOCK" in text else "OK" if "No deadlocks" in text else "?"
    return {"seconds": statistics.median(times), "states": int(m.group(1).replace(",", "")) if m else -1,
            "verdict": verdict, "peak": peak, "text": text, "cpu": statistics.median(cpus)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-n", type=int, nargs="+", default=[8], help="philosophers for the explicit rows")
    ap.add_argument("--runs", type=int, default=3, help="runs per row (median)")
    ap.add_argument("--n10", action="store_true", help="also N = 10 (about 60 million states), once")
    ap.add_argument("--ltl-only", action="store_true", help="only the LTL row (DINERS(7), one assert)")
    args = ap.parse_args()
    work = Path(tempfile.mkdtemp(prefix="fsmlang-peers-"))
    have_spin = ensure_spin()
    print("| row | fsmlang s | peer | peer s | ratio fsmlang/peer | states (fsmlang / peer) |")
    print("|---|---|---|---|---|---|")
    subprocess.run([*FSMLANG, "check", str(_spec(work, 6))], capture_output=True)  # warm caches
    ltl_row(7, args.runs, work, have_spin)
    if args.ltl_only:
        return 0
    for n in args.n + ([10] if args.n10 else []):
        runs = 1 if n >= 10 else args.runs
        extra = ["--ignore", "progress", "--reduction", "none"] + (["--max-states", "100000000"]
                                                                  if n >= 10 else [])
        ours = fsmlang_run(_spec(work, n), runs, *extra)
        peer = spin_run(n, runs, work) if have_spin else None
        if peer is None:
            print(f"| explicit N={n} | {ours['seconds']:.2f} | SPIN (absent) | - | - | {ours['states']:,} |")
            continue
        print(f"| explicit N={n} (peak {ours['peak']:,} MiB) | {ours['seconds']:.2f} | SPIN -E BFS "
              f"(+{peer['compile']:.1f} s to compile) | {peer['seconds']:.2f} | "
              f"{ours['seconds'] / peer['seconds']:.2f} | {ours['states']:,} / {peer['states']:,} |",
              flush=True)
    por = fsmlang_run(_spec(work, 16), args.runs, "--ignore", "progress")
    full16 = "7^16 x 2^16 bound, not searchable"
    print(f"| por DINERS(16) deadlock | {por['seconds']:.2f} | full search | - | - | "
          f"{por['states']:,} ({full16}); {por['verdict']} |")
    return 0


def _spec(work: Path, n: int) -> Path:
    path = work / f"diners{n}.lts"
    if not path.exists():
        path.write_text(DINERS_FSP.format(n=n))
    return path


if __name__ == "__main__":
    sys.exit(main())
