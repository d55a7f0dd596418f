"""One run of a sweep, as a Dask worker executes it: build the task world, step it, return a tidy row.

`run_one` is a plain top-level function of picklable arguments (the specs travel compiled), so any
worker that can import fsmlang runs it, on this machine or another; the row depends only on the Run.
"""

from __future__ import annotations

import numpy as np

from .diversity import team_diversity
from .grid import Run


def build_sim(run: Run):
    """The task world of `run`, seeded as fsmlang.sim.make_task seeds it (same seed, same world)."""
    from ..sim.env import make_task

    members = run.team.members
    team = None
    if any(m.lts is not None for m in members):
        team = [(m.lts, k) for m, k in zip(members, run.counts())]
    return make_task(run.task, robots=run.robots, seed=run.seed, team=team, **dict(run.params))


def flatten_metrics(metrics: dict, prefix: str = "") -> dict[str, object]:
    """{'delivered': {'red': 3, 'blue': 4}} -> {'delivered_red': 3, 'delivered_blue': 4, 'delivered': 7}.

    Nested dicts are joined with '_'; a dict whose values are all integers also gets its total under
    its own name (a count split by colour, team or state adds up).
    """
    out: dict[str, object] = {}
    for key, value in metrics.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten_metrics(value, f"{name}_"))
            leaves = list(value.values())
            if leaves and all(isinstance(v, (int, np.integer)) and not isinstance(v, bool)
                              for v in leaves):
                out[name] = int(sum(leaves))
        elif isinstance(value, (list, tuple)):
            out.update(flatten_metrics({str(i): v for i, v in enumerate(value)}, f"{name}_"))
        elif isinstance(value, np.generic):
            out[name] = value.item()
        else:
            out[name] = value
    return out


def team_label(run: Run) -> str:
    """The actual composition, e.g. 'RED_FOR:2,BLUE_FOR:2' (process names and robot counts)."""
    parts = []
    for m, k in zip(run.team.members, run.counts()):
        parts.append(f"{m.lts.name if m.lts is not None else 'default'}:{k}")
    return ",".join(parts)


def team_rows(sim) -> dict[str, list[int]]:
    """The robots of each team of `sim`, teams in order (soccer: west, then east)."""
    out: dict[str, list[int]] = {}
    for r, team in enumerate(sim.teams_of_robots()):
        out.setdefault(team, []).append(r)
    return out


def diversity_columns(sim, initial: list[str], steps: int) -> dict[str, object]:
    """Diversity per team: the first team's (the one a sweep's team plays: soccer's west) under the
    plain names with `diversity_of` naming it; any other team's prefixed by its name (east_...)."""
    spec_of_robot = [""] * sim.n
    controllers = [None] * sim.n
    for group in sim.groups:  # castes for the simple entropy: robots partitioned by their spec
        for r in group.rows:
            spec_of_robot[int(r)] = group.lts.name
            controllers[int(r)] = group.lts
    out: dict[str, object] = {}
    for k, (team, rows) in enumerate(team_rows(sim).items()):
        number = {r: i for i, r in enumerate(rows)}  # the team's robots renumbered 0..len-1
        trace = [{**e, "robot": number[e["robot"]]} for e in sim.trace if e["robot"] in number]
        situations = None if sim.situations is None else sim.situations.of_team(team)
        columns = team_diversity(trace, [initial[r] for r in rows], steps,
                                 [spec_of_robot[r] for r in rows], [controllers[r] for r in rows],
                                 sim.options.policy, situations)
        if k == 0:
            out["diversity_of"] = team
            out.update(columns)
        else:
            out.update({f"{team}_{name}": v for name, v in columns.items()})
    return out


def run_one(run: Run) -> dict[str, object]:
    """Simulate `run` and return its row: key columns, team, diversity and flattened metrics."""
    from ..sim.situations import SituationLog

    sim = build_sim(run)
    sim.situations = SituationLog(sim.teams_of_robots())
    initial = sim.states_by_robot()
    for _ in range(run.steps):
        sim.step()
    row: dict[str, object] = dict(run.key_fields())
    row["team"] = team_label(run)
    row.update(diversity_columns(sim, initial, run.steps))
    for name, value in flatten_metrics(sim.metrics()).items():
        row.setdefault(name, value)  # a metric that repeats a parameter (formation's shape) is dropped
    row.update(platform_columns())
    return row


def platform_columns() -> dict[str, str]:
    """The worker's platform as results.csv columns (platform_cpu, platform_numpy, ...): where the
    run's floats were computed (fsmlang's version is a key column already)."""
    from ..provenance import platform_record

    return {f"platform_{k}": v for k, v in platform_record().items() if k != "fsmlang"}
