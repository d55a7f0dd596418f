"""The docs' tables and figures of long runs, made from their runs (tests/docs checks the pages hold
exactly what this prints; the marker `<!-- doc: produced-by=... -->` names the command).

    python3 scripts/doc_tables.py formation                         # docs/simulator.md's table
    python3 scripts/doc_tables.py foraging-summary STUDY.csv        # docs/experiments.md, study 1
    python3 scripts/doc_tables.py foraging-compare STUDY.csv
    python3 scripts/doc_tables.py foraging-colours STUDY.csv
    python3 scripts/doc_tables.py soccer-summary A.csv B.csv        # docs/experiments.md, study 2
    python3 scripts/doc_tables.py soccer-west A.csv B.csv
    python3 scripts/doc_tables.py soccer-tests A.csv B.csv
    python3 scripts/doc_tables.py platforms A.csv [B.csv ...]      # where the rows were computed
    python3 scripts/doc_tables.py figure METRIC PARAM OUT.png A.csv [B.csv ...]

The soccer tables read the two studies' results.csv files (committed in docs/data/, each row with
the platform it ran on), so the page shows what those runs gave; rerun the study's commands to make
them afresh on another machine.
"""

from __future__ import annotations

import csv
import math
import sys
from collections.abc import Sequence

import numpy as np

SHAPES = ("line", "column", "diamond", "wedge")
FORMATION_COLUMNS = ("closest_obstacle_m", "mean_position_error", "percent_out_of_formation",
                     "time_to_goal_s")
ARMS = (("paper", "soccer_goalkeeper.fsp:1,soccer_forward.fsp:4"),
        ("homogeneous", "soccer_forward.fsp"),
        ("passing", "soccer_goalkeeper.fsp:1,soccer_passer.fsp:4"))


def formation_table() -> str:
    """Seed 0, 3000 steps, four robots, each shape: the formation metrics as a Markdown table."""
    from fsmlang.sim import run_simulation

    lines = ["| shape | " + " | ".join(FORMATION_COLUMNS) + " |", "|---|" + "---:|" * 4]
    for shape in SHAPES:
        m = run_simulation("formation", robots=4, steps=3000, seed=0, shape=shape)
        cells = [f"{m['closest_obstacle_m']:.3f}", f"{m['mean_position_error']:.3f}",
                 f"{m['percent_out_of_formation']:.1f}", f"{m['time_to_goal_s']:.1f}"]
        lines.append(f"| {shape} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def read_rows(paths: Sequence[str]) -> list[dict[str, str]]:
    """The rows of the results.csv files, in order."""
    rows: list[dict[str, str]] = []
    for path in paths:
        with open(path, newline="", encoding="utf-8") as fh:
            rows.extend(csv.DictReader(fh))
    return rows


def arm_of(row: dict[str, str]) -> str:
    """The study arm a row belongs to, from its specs' file names."""
    names = ",".join(part.rsplit("/", 1)[-1] for part in row["specs"].split(","))
    return next(arm for arm, specs in ARMS if specs == names)


def _arm_rows(rows, stem: str, policy: str, robots: int) -> list[dict[str, str]]:
    return [r for r in rows if r["policy"] == policy and int(r["robots"]) == robots
            and r["specs"].split(",")[0].rsplit("/", 1)[-1].startswith(stem)]


def _column(rows, column: str) -> np.ndarray:
    return np.array([float(r[column]) for r in rows])


def foraging_summary(paths: Sequence[str]) -> str:
    """The table the foraging study's sweep printed (delivered and social entropy)."""
    from fsmlang.experiments.plots import summary_table

    return summary_table(read_rows(paths), "delivered", ["policy"]).rstrip("\n")


def foraging_compare(paths: Sequence[str]) -> str:
    """HOM_FOR against the specialists per team size (spec-order): delivered, advantage,
    Mann–Whitney p, HOM_FOR's delivered fraction, both arms' occupancy entropy."""
    from scipy.stats import mannwhitneyu

    rows = read_rows(paths)
    lines = ["| robots | HOM_FOR / specialists delivered (spec-order) | advantage | p | "
             "delivered_fraction (HOM_FOR) | occupancy_entropy HOM_FOR / specialists |",
             "|---:|---:|---:|---:|---:|---:|"]
    for n in sorted({int(r["robots"]) for r in rows}):
        hom, spec = _arm_rows(rows, "hom_for", "spec-order", n), _arm_rows(rows, "spec_for", "spec-order", n)
        h, sp = _column(hom, "delivered"), _column(spec, "delivered")
        frac, occ_h, occ_s = (_column(hom, "delivered_fraction"), _column(hom, "occupancy_entropy"),
                              _column(spec, "occupancy_entropy"))
        advantage = 100 * (h.mean() / sp.mean() - 1)
        lines.append(f"| {n} | {h.mean():.1f} / {sp.mean():.1f} | {advantage:+.0f} % | "
                     f"{_p(mannwhitneyu(h, sp).pvalue)} | {frac.mean():.2f} ± {frac.std(ddof=1):.2f} | "
                     f"{occ_h.mean():.2f} / {occ_s.mean():.2f} |")
    return "\n".join(lines)


def foraging_colours(paths: Sequence[str]) -> str:
    """HOM_FOR's deliveries by colour at the largest team size, under each policy, a sentence."""
    rows = read_rows(paths)
    n = max(int(r["robots"]) for r in rows)
    parts = []
    for policy in ("spec-order", "fair"):
        arm = _arm_rows(rows, "hom_for", policy, n)
        red, blue = _column(arm, "delivered_red"), _column(arm, "delivered_blue")
        parts.append(f"{policy}: red {red.mean():.1f} ± {red.std(ddof=1):.1f}, "
                     f"blue {blue.mean():.1f} ± {blue.std(ddof=1):.1f}")
    return f"HOM_FOR's colours at {n} robots, " + "; ".join(parts) + "."


def soccer_summary(paths: Sequence[str]) -> str:
    """The table each soccer sweep printed (goal difference and social entropy), both sweeps."""
    from fsmlang.experiments.plots import summary_table

    return summary_table(read_rows(paths), "goal_difference", ["opponent"]).rstrip("\n")


def _values(rows, arm: str, column: str) -> np.ndarray:
    return np.array([float(r[column]) for r in rows if arm_of(r) == arm])


def _p(value: float) -> str:
    """A p-value to two significant digits."""
    digits = max(2, 1 - math.floor(math.log10(value))) if value > 0 else 2
    return f"{value:.{digits}f}"


def _signed(x: float, digits: int) -> str:
    return f"{x:.{digits}f}".replace("-", "−")


def soccer_west(paths: Sequence[str]) -> str:
    """The west team's figures per arm (mean ± sd; Mann–Whitney U against the paper arm)."""
    from scipy.stats import mannwhitneyu

    rows = read_rows(paths)

    def cell(arm: str, column: str, digits: int, test: bool) -> str:
        v = _values(rows, arm, column)
        text = f"{_signed(v.mean(), digits)} ± {v.std(ddof=1):.{digits}f}"
        if test and arm != "paper":
            text += f" (p = {_p(mannwhitneyu(v, _values(rows, 'paper', column)).pvalue)})"
        return text

    header = ("| west team | goal difference | goals for / against | shots | passes attempted / "
              "completed | possession | BEHIND_BALL share | ball at a wall |")
    lines = [header, "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for arm, _ in ARMS:
        mean = {c: _values(rows, arm, c).mean() for c in
                ("goals_west", "goals_east", "passes_attempted_west", "passes_completed_west")}
        lines.append(
            f"| {arm} | {cell(arm, 'goal_difference', 2, True)} | {mean['goals_west']:.2f} / "
            f"{mean['goals_east']:.2f} | {cell(arm, 'shots_west', 1, True)} | "
            f"{mean['passes_attempted_west']:.2f} / {mean['passes_completed_west']:.2f} | "
            f"{cell(arm, 'possession_west', 2, False)} | {cell(arm, 'behind_ball_fraction_west', 2, True)} | "
            f"{cell(arm, 'ball_at_wall_fraction', 2, False)} |")
    return "\n".join(lines)


def soccer_tests(paths: Sequence[str]) -> str:
    """Homogeneous against passing (Mann–Whitney U) and each arm's goal difference against 0
    (Wilcoxon signed-rank), as a sentence."""
    from scipy.stats import mannwhitneyu, wilcoxon

    rows = read_rows(paths)
    gd = {arm: _values(rows, arm, "goal_difference") for arm, _ in ARMS}
    against = _p(mannwhitneyu(gd["homogeneous"], gd["passing"]).pvalue)
    zero = ", ".join(f"{arm} p = {_p(wilcoxon(gd[arm]).pvalue)}" for arm, _ in ARMS)
    return (f"Homogeneous against passing: goal difference p = {against}. Each arm's goal "
            f"difference against 0 (Wilcoxon signed-rank): {zero}.")


def platforms(paths: Sequence[str]) -> str:
    """Where the rows were computed: each distinct platform of the results.csv files, a sentence."""
    rows = read_rows(paths)
    seen = sorted({(r.get("platform_cpu", "?"), r.get("platform_numpy", "?"),
                    r.get("platform_numpy_simd", "?"), r.get("platform_python", "?"),
                    r.get("platform_libc", "?"), r["fsmlang"]) for r in rows})
    return "Run on " + "; ".join(f"{cpu} (numpy {numpy}, SIMD {simd}; Python {py}, {libc}; "
                                f"fsmlang {version})" for cpu, numpy, simd, py, libc, version in seen) + "."


def figure(metric: str, param: str, out: str, paths: Sequence[str]) -> None:
    """Redraw a study's figure (metric and social entropy against team size, one line per arm, the
    arms labelled with `param`) from its rows, as the sweep draws it."""
    from fsmlang.experiments.plots import plot_sweep

    plot_sweep(read_rows(paths), metric, [param], out)


def main(argv: Sequence[str]) -> int:
    """Print (or draw) what argv[0] names; exit 2 on a wrong command line."""
    if argv[:1] == ["formation"] and len(argv) == 1:
        print(formation_table())
    elif argv[:1] == ["soccer-summary"] and len(argv) == 3:
        print(soccer_summary(argv[1:]))
    elif argv[:1] == ["soccer-west"] and len(argv) == 3:
        print(soccer_west(argv[1:]))
    elif argv[:1] == ["soccer-tests"] and len(argv) == 3:
        print(soccer_tests(argv[1:]))
    elif argv[:1] in (["foraging-summary"], ["foraging-compare"], ["foraging-colours"]) \
            and len(argv) == 2:
        make = {"foraging-summary": foraging_summary, "foraging-compare": foraging_compare,
                "foraging-colours": foraging_colours}[argv[0]]
        print(make(argv[1:]))
    elif argv[:1] == ["platforms"] and len(argv) >= 2:
        print(platforms(argv[1:]))
    elif argv[:1] == ["figure"] and len(argv) >= 5:
        figure(argv[1], argv[2], argv[3], argv[4:])
    else:
        print(__doc__, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
