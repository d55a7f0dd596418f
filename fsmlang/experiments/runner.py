"""One run of a sweep, as a Dask worker executes it: build the task world, step it, return a tidy row.

`run_one` is a plain top-level function of picklable arguments (the specs travel compiled), so any
worker that can import fsmlang runs it, on this machine or another; the row depends only on the Run.
"""

from __future__ import annotations

import numpy as np

from ..diagnostics import UsageError
from .diversity import team_diversity
from .grid import Run

ROBOT_PARAMS = ("radius", "v_max", "a_max")  # foraging parameters that make the RobotSpec
GAIN_PARAMS = ("eta", "rho_0")  # foraging parameters that make the RepulsionGains


def build_sim(run: Run):
    """The task world of `run`, seeded as fsmlang.sim.make_task seeds it (same seed, same world)."""
    rng = np.random.default_rng(run.seed)
    params = dict(run.params)
    members = run.team.members
    counts = run.counts()
    if run.task == "foraging":
        from ..sim.tasks.foraging import GAINS, ROBOT, Foraging, default_lts
        from ..sim.world import RepulsionGains, RobotSpec

        robot = RobotSpec(**{k: params.get(k, getattr(ROBOT, k)) for k in ROBOT_PARAMS})
        gains = RepulsionGains(**{k: params.get(k, getattr(GAINS, k)) for k in GAIN_PARAMS})
        team = [(default_lts() if m.lts is None else m.lts, k) for m, k in zip(members, counts)]
        return Foraging(None, run.robots, rng, robot=robot, gains=gains, team=team)
    if len(members) > 1:
        raise UsageError(f"--team (robots of one team on different specs) is supported for "
                         f"foraging only, not {run.task}")
    lts = members[0].lts
    if run.task == "formation":
        from ..sim.tasks.formation import Formation

        return Formation(lts, run.robots, rng, **params)
    from ..sim.env import make_task

    return make_task(run.task, lts, run.robots, run.seed)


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


def run_one(run: Run) -> dict[str, object]:
    """Simulate `run` and return its row: key columns, team, diversity and flattened metrics."""
    sim = build_sim(run)
    initial = sim.states_by_robot()
    for _ in range(run.steps):
        sim.step()
    spec_of_robot = [""] * sim.n
    for group in sim.groups:  # castes for the simple entropy: robots partitioned by their spec
        for r in group.rows:
            spec_of_robot[int(r)] = group.lts.name
    row: dict[str, object] = dict(run.key_fields())
    row["team"] = team_label(run)
    row.update(team_diversity(sim.trace, initial, run.steps, spec_of_robot))
    for name, value in flatten_metrics(sim.metrics()).items():
        row.setdefault(name, value)  # a metric that repeats a parameter (formation's shape) is dropped
    return row
