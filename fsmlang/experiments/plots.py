"""Plots of a sweep: a metric against team size (mean and spread over seeds) with the social entropy
beside it, one line per configuration (specs and parameter values). matplotlib Agg, imported lazily.
"""

from __future__ import annotations

import io
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np


def _number(text: str) -> float:
    try:
        return float(text)
    except (TypeError, ValueError):
        return float("nan")


def configuration_of(row: Mapping[str, str], param_names: Sequence[str]) -> str:
    """The line a row belongs to: its specs (file stems) and parameter values."""
    stems = []
    for part in row["specs"].split(","):
        path, sep, share = part.rpartition(":")
        name = Path(path if sep else part).stem
        stems.append(f"{name}:{share}" if sep else name)
    label = " + ".join(stems)
    params = [f"{p}={row[p]}" for p in param_names if row.get(p, "")]
    return label + (f" ({', '.join(params)})" if params else "")


def summarise(rows: Sequence[Mapping[str, str]], column: str, param_names: Sequence[str]
              ) -> dict[str, dict[int, np.ndarray]]:
    """configuration -> robots -> the column's values over seeds (non-numbers left out)."""
    out: dict[str, dict[int, list[float]]] = {}
    for row in rows:
        value = _number(row.get(column, ""))
        if np.isnan(value):
            continue
        per = out.setdefault(configuration_of(row, param_names), {})
        per.setdefault(int(row["robots"]), []).append(value)
    return {c: {n: np.array(v) for n, v in sorted(per.items())} for c, per in out.items()}


def measured_team(rows: Sequence[Mapping[str, str]]) -> str:
    """The label suffix ' (west)' when the rows' diversity columns measure one side (soccer), else ''."""
    teams = {r.get("diversity_of", "") for r in rows}
    return f" ({teams.pop()})" if len(teams) == 1 and next(iter(teams)) not in ("", "team") else ""


def summary_table(rows: Sequence[Mapping[str, str]], metric: str, param_names: Sequence[str]) -> str:
    """A Markdown table: configuration, robots, runs, metric and social entropy as mean ± sd."""
    values = summarise(rows, metric, param_names)
    entropy = summarise(rows, "social_entropy", param_names)
    lines = [f"| configuration | robots | runs | {metric} | social_entropy{measured_team(rows)} |",
             "|---|---:|---:|---:|---:|"]
    for config, per in values.items():
        for n, v in per.items():
            e = entropy.get(config, {}).get(n, np.array([]))
            lines.append(f"| {config} | {n} | {len(v)} | {_mean_sd(v)} | {_mean_sd(e, 3)} |")
    return "\n".join(lines) + "\n"


def _mean_sd(v: np.ndarray, digits: int = 1) -> str:
    if len(v) == 0:
        return ""
    sd = float(v.std(ddof=1)) if len(v) > 1 else 0.0
    return f"{v.mean():.{digits}f} ± {sd:.{digits}f}"


def plot_sweep(rows: Sequence[Mapping[str, str]], metric: str, param_names: Sequence[str],
               path: str | Path) -> Path:
    """Write `path` (PNG): metric vs robots (mean ± sd, seeds as dots) and social entropy beside it."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from ..fileio import write_atomically

    fig = Figure(figsize=(10, 5.0), dpi=100)
    FigureCanvasAgg(fig)
    panels = fig.subplots(1, 2)
    task = rows[0]["task"] if rows else ""
    steps = sorted({r["steps"] for r in rows}, key=int)
    for ax, column, title in ((panels[0], metric, f"{metric}"),
                              (panels[1], "social_entropy",
                               f"hierarchic social entropy{measured_team(rows)} [bits]")):
        configs = summarise(rows, column, param_names)
        for k, (config, per) in enumerate(configs.items()):
            # configurations side by side at each size, so their bars and dots do not hide each other
            shift = 1 + 0.04 * (k - (len(configs) - 1) / 2)
            n = np.array(list(per)) * shift
            mean = np.array([v.mean() for v in per.values()])
            sd = np.array([v.std(ddof=1) if len(v) > 1 else 0.0 for v in per.values()])
            colour = f"C{k % 10}"
            ax.errorbar(n, mean, yerr=sd, marker="o", capsize=4, color=colour, label=config)
            for x, v in per.items():  # each seed, jittered a little so equal values stay visible
                jitter = x * shift * (1 + 0.02 * (np.arange(len(v)) - (len(v) - 1) / 2) / max(1, len(v)))
                ax.scatter(jitter, v, s=10, color=colour, alpha=0.4)
        ax.set_xscale("log", base=2)
        ax.set_xlabel("robots")
        ax.set_ylabel(title)
        ax.grid(True, alpha=0.3)
        sizes = sorted({int(r["robots"]) for r in rows})
        ax.set_xticks(sizes, [str(s) for s in sizes])
        ax.set_xlim(min(sizes) / 1.4, max(sizes) * 1.4)  # one size alone gets room too
    # the legend under the panels, where it hides no point
    handles, labels = panels[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=8, frameon=False)
    seeds = len({r["seed"] for r in rows})
    fig.suptitle(f"{task}: {metric} and behavioural diversity against team size "
                 f"({seeds} seeds, {', '.join(steps)} steps; bars: ± 1 sd)", fontsize=10)
    fig.tight_layout(rect=(0, 0.06 + 0.04 * ((len(handles) + 1) // 2), 1, 1))
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    out = Path(path)
    write_atomically(out, buf.getvalue())
    return out


def default_metric(task: str) -> str:
    """The headline metric of a task's plot (the registry's)."""
    from ..sim.tasks.registry import get_task

    return get_task(task).metric

