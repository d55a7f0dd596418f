"""Foraging performance against behavioural diversity, as Balch plotted it: teams of N robots with
0...N colour specialists (RED_FOR and BLUE_FOR in turn) and HOM_FOR generalists for the rest.

Each mixture runs over seeds 0..S-1; a row is one run (fsmlang.experiments.runner.run_one: the same
row a sweep writes). The plot shows delivered attractors (mean +- sd over seeds) against the team's
hierarchic social entropy, situations weighted by how often the run met them (filled markers) and
every situation alike (open markers). docs/diversity-foraging.png is this script's output:

    python scripts/diversity_sweep.py --robots 6 --seeds 5 --out docs/diversity-foraging.png
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
SPECS = ROOT / "specs"
GENERALIST, RED, BLUE = SPECS / "hom_for.fsp", SPECS / "spec_for_red.fsp", SPECS / "spec_for_blue.fsp"


def mixture(robots: int, specialists: int) -> str:
    """The --team text of `specialists` specialists (red first, then alternating) and generalists."""
    red = (specialists + 1) // 2
    parts = [(GENERALIST, robots - specialists), (RED, red), (BLUE, specialists - red)]
    return ",".join(f"{path}:{k}" for path, k in parts if k)


def rows_of(robots: int, seeds: int, steps: int) -> list[dict]:
    """One row per (mixture, seed): specialists, seed, delivered and the diversity columns."""
    from fsmlang.experiments.grid import expand_grid, parse_team
    from fsmlang.experiments.runner import run_one

    out = []
    for k in range(robots + 1):
        for run in expand_grid("foraging", [parse_team(mixture(robots, k))], (robots,), seeds, steps, ()):
            row = run_one(run)
            out.append({"specialists": k, "seed": run.seed, "team": row["team"],
                        "delivered": row["delivered"], "social_entropy": row["social_entropy"],
                        "social_entropy_uniform": row["social_entropy_uniform"]})
    return out


def plot(rows: list[dict], robots: int, steps: int, path: Path) -> None:
    """Delivered (mean +- sd) against social entropy, one point per mixture, written to `path`."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for k in sorted({r["specialists"] for r in rows}):
        mine = [r for r in rows if r["specialists"] == k]
        y = np.array([r["delivered"] for r in mine], float)
        for column, face in (("social_entropy", None), ("social_entropy_uniform", "none")):
            x = float(np.mean([r[column] for r in mine]))
            ax.errorbar(x, y.mean(), yerr=y.std(), fmt="o", color=f"C{k}", mfc=face, capsize=3,
                        label=f"{k} specialist{'s' if k != 1 else ''}" if face is None else None)
        ax.annotate(str(k), (float(np.mean([r["social_entropy"] for r in mine])), y.mean()),
                    textcoords="offset points", xytext=(6, 4), fontsize=8)
    ax.set_xlabel("hierarchic social entropy [bits] (filled: visited situations; open: uniform)")
    ax.set_ylabel(f"attractors delivered in {steps} steps")
    ax.set_title(f"Foraging, {robots} robots: performance against diversity "
                 f"({len({r['seed'] for r in rows})} seeds)")
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    """Run the mixtures, write the plot (and the rows as CSV with --csv)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", type=int, default=6)
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "diversity-foraging.png")
    ap.add_argument("--csv", type=Path, help="also write the rows here")
    args = ap.parse_args(argv)
    if args.robots < 2 or args.seeds < 1 or args.steps < 1:
        ap.error("--robots must be >= 2, --seeds and --steps >= 1")
    rows = rows_of(args.robots, args.seeds, args.steps)
    plot(rows, args.robots, args.steps, args.out)
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
    for r in rows:
        print(f"{r['specialists']} {r['seed']} {r['delivered']} {r['social_entropy']:.3f} "
              f"{r['social_entropy_uniform']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
