"""Language server latency: diagnostics of a generated 1 MB spec when it is opened, and after a
one-character edit in its middle, measured over the server's real stdio protocol. Medians.

    python benchmarks/bench_lsp.py [--runs 3] [--size-mb 1]

"static" is the time from the notification (didOpen or didChange) to the published diagnostics of the
static checks (parse, names, nondeterminism, unreachable states); "explored" to those of the explored
checks (the DEFAULT composition, within the editor's state budget).
"""

from __future__ import annotations

import argparse
import statistics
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


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--size-mb", type=float, default=1.0)
    ap.add_argument("--max-states", type=int, default=100_000, help="the explored checks' budget")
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
    return 0


if __name__ == "__main__":
    sys.exit(main())
