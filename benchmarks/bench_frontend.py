"""Front-end speed: parse throughput on a generated 1 MB spec (the fast path beside lark's), full
compile of it, `fsmlang check` of a 2 MB one-process spec beside LTSA's published time, and the cold
start of `fsmlang check specs/` (a fresh interpreter each time). Medians of several runs.

    python benchmarks/bench_frontend.py [--runs 5] [--size-mb 1]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LTSA_SINGLE_PROCESS_S = 1.5  # LTSA checking a 1.7-2.4 MB one-process public spec (issue 17)


def generated_spec(target_bytes: int) -> str:
    """Many indexed, guarded, parameterised processes: every construct the parser meets daily."""
    parts = ["const N = 4\nrange R = 0..N\nset Colours = {red, blue, green}\n"]
    k = 0
    while sum(map(len, parts)) < target_bytes:
        parts.append(
            f"// robot assemblage {k}\n"
            f"ROBOT{k}(M=N) = OFF,\n"
            f"OFF = (on -> WANDER[0]),\n"
            f"WANDER[i:R] = (when (i < M) tick -> WANDER[i+1]\n"
            f"              |when (i == M) timeout -> OFF\n"
            f"              |see[c:Colours] -> ACQUIRE[c]),\n"
            f"ACQUIRE[c:Colours] = (grip[c] -> DELIVER[c] | lost[c] -> WANDER[0]),\n"
            f"DELIVER[c:Colours] = (at_bin[c] -> drop[c] -> WANDER[0]) + {{off}}.\n\n")
        k += 1
    return "".join(parts)


BAD_INPUTS = {  # each must exit 2 with file:line:col (tests/cli/test_bad_input.py pins the texts)
    "syntax.fsp": b"P = (a -> P)\nQ = (b -> Q).\n",
    "undefined.fsp": b"P = (a -> P).\n||S = (P || Q).\n",  # (an undefined local is ERROR, as in LTSA)
    "divzero.fsp": b"const N = 3/0\nP = (a -> P).\n",
    "unguarded.fsp": b"P = Q,\nQ = P.\n",
    "latin1.fsp": "P = (caf\u00e9 -> P).\n".encode("latin-1"),
    "binary.fsp": b"\x7fELF\x00\x00\x01",
    "empty.fsp": b"",
    "deep.fsp": b"P = " + b"(" * 3000 + b"a -> P" + b")" * 3000 + b".\n",
    "explosion.fsp": b"P = (a -> b -> c -> P).\n||S = forall[i:1..30] p[i]:P.\n",
}


def bad_input_times(runs: int) -> list[tuple[str, int, float]]:
    """(file, exit code, median seconds) of `fsmlang check` on each bad input."""
    import tempfile

    out = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, data in BAD_INPUTS.items():
            path = Path(tmp) / name
            path.write_bytes(data)
            cmd = [sys.executable, "-m", "fsmlang.cli", "check", str(path), "--max-states", "100000"]
            code = subprocess.run(cmd, capture_output=True).returncode
            out.append((name, code, median_time(lambda cmd=cmd: subprocess.run(cmd, capture_output=True),
                                                runs)))
    return out


def single_process_check(runs: int) -> tuple[float, float, int]:
    """(median wall seconds, median CPU seconds, bytes) of `fsmlang check` on
    models.single_process_spec(2 MB)."""
    import tempfile

    from models import single_process_spec

    text = single_process_spec(2_000_000)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "single.fsp"
        path.write_text(text)
        cmd = [sys.executable, "-m", "fsmlang.cli", "check", str(path)]
        code = subprocess.run(cmd, capture_output=True).returncode
        assert code == 0, f"fsmlang check of the one-process spec exited {code}"
        wall, cpu = median_times(lambda: subprocess.run(cmd, capture_output=True), runs)
        return wall, cpu, len(text.encode())


def paired_medians(f, g, runs: int) -> tuple[float, float]:
    """Median seconds of f and of g, timed in turn (f, g, f, g, ...)."""
    tf, tg = [], []
    for _ in range(runs):
        tf.append(median_time(f, 1))
        tg.append(median_time(g, 1))
    return statistics.median(tf), statistics.median(tg)


def median_time(f, runs: int) -> float:
    return median_times(f, runs)[0]


def _cpu() -> float:
    """CPU seconds of this process and its finished children, user and system."""
    import resource

    me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def median_times(f, runs: int) -> tuple[float, float]:
    """Median wall seconds and median CPU seconds of f (CPU: on a loaded machine the wall time
    includes waiting for a core; the CPU time is the work). What f returns (a parsed AST) is
    freed after the clock stops: making it is timed, freeing it is its user's business, as a
    parser benchmark times `json.loads` and not the freeing of what it returned."""
    walls, cpus = [], []
    for _ in range(runs):
        t, c = time.perf_counter(), _cpu()
        result = f()
        walls.append(time.perf_counter() - t)
        cpus.append(_cpu() - c)
        del result
    return statistics.median(walls), statistics.median(cpus)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--size-mb", type=float, default=1.0)
    args = ap.parse_args()

    from fsmlang.semantics.program import Program
    from fsmlang.syntax.definition_spans import close_definitions
    from fsmlang.syntax.parser import accelerator, fast_parse, grammar_parser, lark_parse, parse

    text = generated_spec(int(args.size_mb * 1_000_000))
    grammar_parser()  # built once per process; not part of the throughput
    n_bytes = len(text.encode())
    assert fast_parse(text, "gen.fsp") is not None, "the generated spec takes the fast path"
    # the two paths alternate, so that other work on the machine weighs on both alike
    t_parse, t_lark = paired_medians(lambda: parse(text, "gen.fsp"),
                                     lambda: close_definitions(lark_parse(text, "gen.fsp"), text),
                                     args.runs)
    cpu_parse = median_times(lambda: parse(text, "gen.fsp"), args.runs)[1]
    spec = parse(text, "gen.fsp")

    def compile_all():
        prog = Program.of(spec)
        for name in prog.processes:
            prog.compile_process(name)

    t_compile = median_time(compile_all, max(1, args.runs // 2))
    n_proc = sum(1 for d in spec.definitions if type(d).__name__ == "ProcessDef")

    cmd = [sys.executable, "-m", "fsmlang.cli", "check", str(ROOT / "specs")]
    t_cold = median_time(lambda: subprocess.run(cmd, capture_output=True), args.runs)
    cmd_table = [sys.executable, "-m", "fsmlang.cli", "table", str(ROOT / "specs" / "hom_for.fsp")]
    t_table = median_time(lambda: subprocess.run(cmd_table, capture_output=True), args.runs)
    t_python = median_time(lambda: subprocess.run([sys.executable, "-c", "pass"]), args.runs)
    t_single, cpu_single, single_bytes = single_process_check(max(1, args.runs // 2))
    load = open("/proc/loadavg").read().split()[0] if Path("/proc/loadavg").exists() else "?"

    print(f"front end (medians of {args.runs} runs; load average {load} on {os.cpu_count()} cores)")
    print(f"{'measure':<44}{'value':>14}")
    print(f"{'generated spec size':<44}{n_bytes / 1e6:>11.2f} MB")
    print(f"{'processes in it':<44}{n_proc:>14,}")
    print(f"{'parse (text -> AST)':<44}{t_parse:>12.2f} s")
    print(f"{'parse throughput':<44}{n_bytes / 1e6 / t_parse:>9.2f} MB/s")
    print(f"{'parse throughput, by CPU time':<44}{n_bytes / 1e6 / cpu_parse:>9.2f} MB/s"
          f"   goal 5 MB/s (issue 17); compiled parser: "
          f"{'yes' if accelerator() is not None else 'no (lark alone)'}")
    print(f"{'parse throughput, lark path (today before)':<44}{n_bytes / 1e6 / t_lark:>9.2f} MB/s"
          f"   fast/lark {t_lark / t_parse:.1f}x")
    print(f"{'compile every process (AST -> LTS)':<44}{t_compile:>12.2f} s")
    print(f"{'cold start: fsmlang check specs/':<44}{t_cold:>12.3f} s")
    print(f"{'cold start: fsmlang table hom_for.fsp':<44}{t_table:>12.3f} s")
    print(f"{'bare python start (for the ratio)':<44}{t_python:>12.3f} s")
    label = f"fsmlang check, one process, {single_bytes / 1e6:.1f} MB"
    print(f"{label:<44}{t_single:>12.2f} s   LTSA {LTSA_SINGLE_PROCESS_S} s (published), "
          f"ratio {t_single / LTSA_SINGLE_PROCESS_S:.2f}")
    print(f"{'  the same, CPU time':<44}{cpu_single:>12.2f} s   "
          f"ratio {cpu_single / LTSA_SINGLE_PROCESS_S:.2f}")
    print("\nbad input: `fsmlang check FILE` (exit code, wall time)")
    for name, code, t in bad_input_times(args.runs):
        print(f"  {name:<42}{code:>4}{t:>10.3f} s")


if __name__ == "__main__":
    main()
