"""Studio responsiveness: the diagnostics request for specs/hom_for.fsp after warm-up (goal: under
50 ms), and the same request while a 10^6-state check runs in the same tab's worker.

    python benchmarks/bench_studio.py [--requests 100]
"""

from __future__ import annotations

import argparse
import http.client
import json
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GOAL_MS = 50.0
BIG = ("range R = 0..9\nP = P[0],\nP[i:R] = (tick -> P[(i + 1) % 10]).\n"
       "||BIG = (c[1..6]:P).\n")  # 10^6 states, 6 x 10^6 transitions


def timed_requests(studio, text: str, n: int) -> list[float]:
    """Latencies [ms] of `n` diagnostics requests over one keep-alive connection."""
    host, port = studio.url.removeprefix("http://").split(":")
    conn = http.client.HTTPConnection(host, int(port), timeout=60)
    body = json.dumps({"text": text})
    out = []
    for _ in range(n):
        t0 = time.perf_counter()
        conn.request("POST", f"/api/diagnostics?token={studio.token}", body,
                     {"Content-Type": "application/json"})
        reply = conn.getresponse().read()
        out.append((time.perf_counter() - t0) * 1000)
        assert json.loads(reply)["ok"], reply
    conn.close()
    return out


def row(label: str, ms: list[float]) -> str:
    q = statistics.quantiles(ms, n=20)
    return f"| {label} | {len(ms)} | {statistics.median(ms):.1f} | {q[18]:.1f} | {max(ms):.1f} |"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--requests", type=int, default=100)
    args = ap.parse_args()
    from websockets.sync.client import connect

    from fsmlang.studio.background import serving

    text = (ROOT / "specs" / "hom_for.fsp").read_text(encoding="utf-8")
    folder = Path(tempfile.mkdtemp())
    shutil.copy(ROOT / "specs" / "hom_for.fsp", folder)
    try:
        with serving(folder) as studio:
            hub = studio.app.state.hub
            with connect(studio.url.replace("http", "ws") + f"/ws?token={studio.token}") as ws:
                # warm-up: the parser's tables, the thread pool, and the forkserver's imports (one
                # small check through a worker), so that the quiet figures are quiet
                ws.send(json.dumps({"type": "check", "seq": 0, "text": text}))
                while json.loads(ws.recv(timeout=120))["type"] != "check":
                    pass
                timed_requests(studio, text, 10)
                quiet = timed_requests(studio, text, args.requests)
                ws.send(json.dumps({"type": "check", "seq": 1, "text": BIG}))
                while not any(s.jobs.get("check") for s in hub.sessions):
                    time.sleep(0.01)
                (job,) = [s.jobs["check"] for s in hub.sessions]
                time.sleep(0.5)  # the worker is exploring now
                busy = timed_requests(studio, text, max(20, args.requests // 4))
                still_running = job.running
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    print("| diagnostics request, specs/hom_for.fsp | requests | median [ms] | p95 [ms] | max [ms] |")
    print("| --- | --- | --- | --- | --- |")
    print(row("after warm-up", quiet))
    print(row("while a 10^6-state check runs", busy))
    print(f"the 10^6-state check was still running after the last request: {still_running}")
    ok = statistics.median(quiet) < GOAL_MS and still_running
    print(f"goal: median under {GOAL_MS:.0f} ms after warm-up: {'met' if ok else 'NOT met'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
