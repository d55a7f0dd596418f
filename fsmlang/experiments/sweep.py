"""run_sweep: check the whole grid, skip the runs results.csv already holds, run the rest (Dask by
default), keep results.csv current in grid order after every finished run, then plot.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from contextlib import closing
from dataclasses import dataclass
from pathlib import Path

from ..diagnostics import UsageError
from ..sim.sizes import check_steps, check_sweep
from ..sim.tasks.registry import get_task
from .cluster import CONNECT_TIMEOUT, DEFAULT_WORKERS, Executor, ProgressBar, dask_executor
from .grid import (
    DEFAULT_STEPS,
    PARAMETERS,
    Run,
    Team,
    check_task,
    expand_grid,
    parse_count,
    parse_int_list,
    parse_params,
    parse_team,
    spec_team,
)
from .plots import default_metric, plot_sweep, summary_table
from .results import RESULTS_NAME, RUN_KEY_COLUMNS, read_rows, row_text, write_rows
from .runner import build_sim, flatten_metrics


@dataclass(frozen=True)
class SweepResult:
    """What a sweep did: its files, how many runs it ran and skipped, and the grid's rows in order."""

    results_path: Path
    plot_path: Path
    ran: int
    resumed: int
    rows: list[dict[str, str]]
    summary: str


def _teams(specs: Sequence[str], teams: Sequence[str]) -> list[Team]:
    out = [spec_team(p) for p in specs] + [parse_team(t) for t in teams]
    if not out:
        out = [spec_team(None)]
    labels = [t.specs for t in out]
    for label in labels:
        if labels.count(label) > 1:
            raise UsageError(f"the team {label!r} is given twice")
    return out


def _metric_names(runs: Sequence[Run]) -> set[str]:
    """Build every distinct configuration once (binding, team split and parameters are checked here,
    before any run starts) and return the metric columns one step of it produces."""
    names: set[str] = set()
    seen = set()
    for run in runs:
        config = (run.team.specs, run.robots, run.params)
        if config in seen:
            continue
        seen.add(config)
        try:
            sim = build_sim(run)
        except ValueError as e:  # a parameter the world refuses (RobotSpec checks its own fields)
            raise UsageError(f"{run.task} with {dict(run.params)}: {e}") from None
        sim.step()
        names.update(flatten_metrics(sim.metrics()))
    return names | {"social_entropy", "social_entropy_uniform", "occupancy_entropy", "caste_entropy"}


def _check_size(task: str, teams: Sequence[Team], sizes: Sequence[int] | None, seeds: int,
                param_grid, at_once: int) -> None:
    """UsageError before the grid is made when it has too many runs or its largest run (`at_once`
    of them side by side, one per local worker) would pass the memory budget (fsmlang.sim.sizes)."""
    info = get_task(task)
    defaults = [info.fixed_robots or (t.total if len(t.members) > 1 else info.robots) for t in teams]
    largest = max(sizes) if sizes else max(defaults, default=info.robots)
    runs = max(1, len(teams)) * (len(sizes) if sizes else 1) * seeds
    for _, values in param_grid:
        runs *= len(values)
    worst = dict(info.defaults())  # each numeric parameter at its largest value (the estimate grows)
    for name, values in param_grid:
        numbers = [v for v in values if isinstance(v, (int, float)) and not isinstance(v, bool)]
        if numbers:
            worst[name] = max(numbers)
    check_sweep(task, runs, largest, worst, at_once)


def run_sweep(task: str, out_dir: str | Path, specs: Sequence[str] = (), teams: Sequence[str] = (),
              robots: str | Sequence[int] | None = None, seeds: int = 1, steps: int | None = None,
              params: Sequence[str] = (), scheduler: str | None = None,
              workers: int = DEFAULT_WORKERS, executor: Executor | None = None,
              progress: bool | None = None, metric: str | None = None,
              connect_timeout: float = CONNECT_TIMEOUT) -> SweepResult:
    """Run the grid teams x params x robots x seeds of `task`; write out_dir/results.csv and a plot.

    `specs`: spec files, each a homogeneous team; `teams`: 'A.fsp:1,B.fsp:1' mixed teams (shares
    scaled to each size in `robots`, '2,4,8'); seeds 0..seeds-1; `params`: 'name=v1,v2'. Runs go to
    `executor` if given, else to Dask (`scheduler` address, or a LocalCluster of `workers`
    processes). Runs already in results.csv are skipped. Bad input raises UsageError before any run.
    """
    check_task(task)
    sizes = None if robots is None else (
        parse_int_list("--robots", robots) if isinstance(robots, str)
        else parse_int_list("--robots", ",".join(str(r) for r in robots)))
    seeds = parse_count("--seeds", seeds)
    steps = DEFAULT_STEPS[task] if steps is None else check_steps("--steps", parse_count("--steps", steps))
    param_grid = parse_params(task, params)
    swept = [n for n, _ in param_grid]  # shown in plot labels; every parameter is a column
    param_names = list(PARAMETERS[task])
    team_list = _teams(specs, teams)
    _check_size(task, team_list, sizes, seeds, param_grid,
                at_once=min(workers, os.cpu_count() or 1) if executor is None and scheduler is None
                else 1)  # (the local cluster has at most a worker per core)
    grid = expand_grid(task, team_list, sizes, seeds, steps, param_grid)
    metric = default_metric(task) if metric is None else metric
    known = _metric_names(grid)
    if metric not in known:
        raise UsageError(f"--metric {metric!r} is not a {task} metric; choose one of "
                         f"{', '.join(sorted(known))}")
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {str(out)!r} is a file, not a folder")
    results_path = out / RESULTS_NAME
    header, old_rows = read_rows(results_path)
    columns = list(RUN_KEY_COLUMNS) + param_names

    def key_of_row(row: dict[str, str]) -> tuple[str, ...]:
        return tuple(row.get(c, "") for c in columns)

    done = {key_of_row(r): r for r in old_rows}
    grid_keys = [run.key() for run in grid]
    in_grid = set(grid_keys)
    extras = [r for r in old_rows if key_of_row(r) not in in_grid]  # older runs, kept after the grid
    slots: list[dict[str, str] | None] = [done.get(k) for k in grid_keys]
    pending = [i for i, s in enumerate(slots) if s is None]

    def current_rows() -> list[dict[str, str]]:
        return [s for s in slots if s is not None] + extras

    execute = executor or dask_executor(scheduler, workers, connect_timeout)
    bar = ProgressBar(len(pending), progress)
    try:
        with closing(execute([grid[i] for i in pending])) as finished:
            for j, row in finished:
                slots[pending[j]] = row_text(row)
                write_rows(results_path, current_rows(), param_names, header)
                bar.advance()
    finally:
        bar.close()
    write_rows(results_path, current_rows(), param_names, header)
    rows = [s for s in slots if s is not None]
    plot_path = plot_sweep(rows, metric, swept, out / f"{metric}_vs_robots.png")
    return SweepResult(results_path, plot_path, len(pending), len(grid) - len(pending), rows,
                       summary_table(rows, metric, swept))
