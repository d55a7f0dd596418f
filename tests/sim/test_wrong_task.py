"""A spec given to the wrong task is refused with the task whose names it uses."""

from __future__ import annotations

from pathlib import Path

import pytest

from fsmlang.diagnostics import UsageError
from fsmlang.sim.env import make_task
from fsmlang.sim.tasks.registry import TASKS

SPECS = Path(__file__).resolve().parents[2] / "specs"
TASK_OF = {"hom_for.fsp": "foraging", "spec_for_red.fsp": "foraging", "spec_for_blue.fsp": "foraging",
           "formation.fsp": "formation", "soccer_forward.fsp": "soccer",
           "soccer_goalkeeper.fsp": "soccer", "soccer_passer.fsp": "soccer"}
ROBOTS = {"foraging": 2, "formation": 3, "soccer": 10}


@pytest.mark.parametrize("spec, wrong", [(s, t) for s, right in sorted(TASK_OF.items())
                                         for t in sorted(TASKS) if t != right])
def test_the_wrong_task_names_the_right_one(spec, wrong):
    right = TASK_OF[spec]
    with pytest.raises(UsageError) as e:
        make_task(wrong, spec=str(SPECS / spec), robots=ROBOTS[wrong])
    assert f"does not match the {wrong} task (" in str(e.value)
    assert f" is a {right} spec: simulate {right})" in str(e.value)


@pytest.mark.parametrize("spec", sorted(TASK_OF))
def test_each_spec_binds_its_own_task(spec):
    make_task(TASK_OF[spec], spec=str(SPECS / spec), robots=ROBOTS[TASK_OF[spec]])
