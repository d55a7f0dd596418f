"""Language server latency: diagnostics of a generated 1 MB spec when it is opened, and after a
one-character edit in its middle, measured over the server's real stdio protocol. Medians.

    python benchmarks/bench_lsp.py [--runs 3] [--size-mb 1] [--symbols-mb 7]

"static" is the time from the notification (didOpen or didChange) to the published diagnostics of the
static checks (parse, names, nondeterminism, unreachable states); "explored" to those of the explored
checks (the DEFAULT composition, within the editor's state budget). `--symbols-mb N` also times a
documentSymbol request sent right after opening an N MB spec (answered from the text's index while
the checks still run), and the server's peak memory then.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_frontend import generated_spec  # noqa: E402

from tests.lsp.client import LspClient  # noqa: E402

TIMEOUT = 600.0  # [s]


def one_edit(text: str) -> str:
    """The text with one character changed in its middle (`tick` becomes `tack`: still valid FSP)."""
    at = text.index("tick", len(text) // 2) + 1
    return text[:at] + "a" + text[at + 1:]


def measure(text: str, folder: Path, max_states: int) -> tuple[float, float, float]:
    """(open -> static, open -> explored, edit -> static) seconds for one server."""
    c = LspClient(cwd=folder)
    c.initialize(folder, {"staticDelay": 0.0, "exploreDelay": 0.0, "maxStates": max_states})
    t0 = time.perf_counter()
    uri = c.open(folder / "big.fsp", text)
    c.diagnostics(uri, 1, timeout=TIMEOUT)
    opened = time.perf_counter() - t0
    c.wait_notification("window/logMessage", lambda p: p["message"].startswith("explored"), TIMEOUT)
    explored = time.perf_counter() - t0
    t1 = time.perf_counter()
    c.change(uri, one_edit(text), 2)
    c.diagnostics(uri, 2, timeout=TIMEOUT)
    edited = time.perf_counter() - t1
    c.close()
    return opened, explored, edited


def peak_memory_mb(pid: int) -> float:
    """The peak resident memory of a process so far (Linux's VmHWM), in MB."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def measure_symbols(text: str, folder: Path) -> tuple[float, float]:
    """(open -> documentSymbol answered seconds, the server's peak memory by then in MB)."""
    c = LspClient(cwd=folder)
    c.initialize(folder, {"staticDelay": 0.0, "explore": False})
    t0 = time.perf_counter()
    uri = c.open(folder / "huge.fsp", text)
    symbols = c.request("textDocument/documentSymbol", {"textDocument": {"uri": uri}}, TIMEOUT)
    answered = time.perf_counter() - t0
    assert symbols.get("result"), symbols
    peak = peak_memory_mb(c.proc.pid)
    try:
        c.close()
    except subprocess.TimeoutExpired:  # still in a check phase of the huge text: killed, as is fine
        pass
    return answered, peak


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--size-mb", type=float, default=1.0)
    ap.add_argument("--max-states", type=int, default=100_000, help="the explored checks' budget")
    ap.add_argument("--symbols-mb", type=float, default=0.0,
                    help="also time documentSymbol on a spec of this size (0: not)")
    args = ap.parse_args()
    import tempfile

    text = generated_spec(int(args.size_mb * 1_000_000))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.runs):
            rows.append(measure(text, Path(tmp), args.max_states))
    med = [statistics.median(r[k] for r in rows) for k in range(3)]
    print(f"spec: {len(text) / 1e6:.2f} MB, {text.count(chr(10)):,} lines, {args.runs} runs, "
          f"budget {args.max_states:,} states")
    print(f"{'measure':<42} {'median s':>9}")
    print(f"{'open -> static diagnostics':<42} {med[0]:>9.2f}")
    print(f"{'open -> explored diagnostics':<42} {med[1]:>9.2f}")
    print(f"{'one-character edit -> static diagnostics':<42} {med[2]:>9.2f}")
    if args.symbols_mb:
        huge = generated_spec(int(args.symbols_mb * 1_000_000))
        with tempfile.TemporaryDirectory() as tmp:
            answered, peak = measure_symbols(huge, Path(tmp))
        print(f"{f'open {len(huge) / 1e6:.1f} MB -> documentSymbol':<42} {answered:>9.2f}")
        print(f"{'server peak memory [MB]':<42} {peak:>9.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
