"""Fuzz fsmlang at length: corpus mutants and grammar-drawn specs, counting each outcome.

    python benchmarks/fuzz.py --minutes 20            # until the time is up
    python benchmarks/fuzz.py --inputs 100000         # until this many inputs

Inputs: mutants of snippets and of whole files of ../shared/corpus (byte flips, token deletions,
duplications, swaps, splices, truncations; odd characters, NUL, CRLF and CR, numbers past 32 bits,
50,000-character names), constructs repeated up to 10,000 times (each bracket kind nested, unary
operators, prefix chains, choices, local processes, forall, labels, sharing, label sets) and
--grammar specs drawn by hypothesis's from_lark from fsmlang/syntax/fsp.lark. Each runs in-process
through check (every target, a small state budget) and the verified formatter
(tests/robustness/harness.py). Exit 1 when any input ended in an internal error (what exit 3 would
be), a hang, or an error without a position.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.robustness import harness as H  # noqa: E402


def grammar_examples(n: int, seed: int) -> list[str]:
    """n specs drawn from the grammar (hypothesis's generation is the slow part: done in bulk)."""
    from hypothesis import HealthCheck, given, settings
    from hypothesis import seed as hseed

    out: list[str] = []

    @hseed(seed)
    @settings(max_examples=n, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    @given(H.grammar_strategy())
    def draw(text):
        out.append(text)

    draw()
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=None, help="stop after this long")
    ap.add_argument("--inputs", type=int, default=None, help="stop after this many inputs")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--grammar", type=int, default=200, help="grammar-drawn specs to include")
    ap.add_argument("--whole-every", type=int, default=20,
                    help="one mutant in this many is of a whole corpus file (the others of snippets)")
    args = ap.parse_args()
    if args.minutes is None and args.inputs is None:
        args.minutes = 1.0
    deadline = time.monotonic() + 60 * args.minutes if args.minutes else float("inf")
    limit = args.inputs or float("inf")
    tally = H.Tally()
    t0 = time.monotonic()
    with H.temp_folder() as d:
        folder = Path(d)
        for text in grammar_examples(args.grammar, args.seed):
            tally.add(*H.run_one(text, folder), text)
        grammar_done = sum(tally.counts.values())
        snippets = H.mutants(args.seed, mixed=True)
        whole = H.mutants(args.seed + 1, whole=True, mixed=True)
        n = grammar_done
        while n < limit and time.monotonic() < deadline:
            text = next(whole) if n % args.whole_every == 0 else next(snippets)
            tally.add(*H.run_one(text, folder), text)
            n += 1
            if n % 10000 == 0:
                print(f"  {n:,} inputs, {dict(tally.counts)}", flush=True)
    secs = time.monotonic() - t0
    total = sum(tally.counts.values())
    print(f"inputs {total:,} ({grammar_done} grammar-drawn, {total - grammar_done:,} mutants) "
          f"in {secs:.0f} s")
    for outcome in ("ok", "input", "internal", "hang", "unpositioned"):
        print(f"  {outcome:>12}: {tally.counts[outcome]:,}")
    for outcome, detail, text in tally.failures:
        print(f"FAIL {outcome}: {detail[:300]}\n  input: {text[:300]!r}")
    return 1 if tally.bad else 0


if __name__ == "__main__":
    sys.exit(main())
