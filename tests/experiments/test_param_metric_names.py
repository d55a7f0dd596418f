"""A task parameter and a metric never share a name unless the metric repeats the parameter's value:
results.csv has one column per name, and foraging's `attractors` (10 per colour per robot) once hid
the metric `attractors` (how many the world scattered, 40 for two robots)."""

from __future__ import annotations

import pytest

from fsmlang.experiments.grid import expand_grid, format_value, spec_team
from fsmlang.experiments.runner import flatten_metrics, run_one
from fsmlang.sim.env import make_task
from fsmlang.sim.tasks.registry import TASKS

ROBOTS = {"foraging": 2, "soccer": 10, "formation": 4}


@pytest.mark.parametrize("task", sorted(TASKS))
def test_a_metric_named_as_a_parameter_repeats_its_value(task):
    sim = make_task(task, robots=ROBOTS[task], seed=0)
    sim.step()
    metrics = flatten_metrics(sim.metrics())
    params = TASKS[task].all_params()
    for name in set(params) & set(metrics):
        assert format_value(metrics[name]) == format_value(params[name].default), \
            f"{task}: the parameter {name} and the metric {name} mean different things"


def test_results_rows_carry_the_attractors_parameter_and_the_metric():
    (run,) = expand_grid("foraging", [spec_team(None)], (2,), 1, 2, ())
    row = run_one(run)
    assert row["attractors_per_colour_per_robot"] == format_value(10.0)
    assert row["attractors"] == 40  # 2 colours x 10 per colour per robot x 2 robots
