"""Monitors from property LTSs, alone, on a Controller and on a TeamController."""

from __future__ import annotations

import numpy as np
import pytest

from fsmlang.controller import (
    Controller,
    ControllerSpecError,
    Monitor,
    SafetyViolation,
    TeamController,
    TeamMonitor,
)
from fsmlang.model.lts import make_lts


def grip_once():
    """property: after red_in_gripper, close_to_red_bin before the next red_in_gripper (completed
    with ERROR like LTSA's properties)."""
    return make_lts("DELIVER_FIRST", ["S0", "S1"], ["red_in_gripper", "close_to_red_bin"],
                    [(0, 0, 1), (0, 1, 0), (1, 0, -1), (1, 1, 0)], is_property=True)


def never_blue():
    """property: blue_in_gripper never happens (left incomplete: the monitor completes it)."""
    return make_lts("NEVER_BLUE", ["S"], ["blue_in_gripper"], [], is_property=True)


def test_monitor_ignores_foreign_actions_and_reports_the_trace():
    m = Monitor(grip_once())
    assert all(m.observe(a) for a in ["on", "red_in_gripper", "wander", "close_to_red_bin"])
    assert m.observe("red_in_gripper") and m.state == "S1"
    assert not m.observe("red_in_gripper")
    v = m.violation
    assert v.trace == ("on", "red_in_gripper", "wander", "close_to_red_bin", "red_in_gripper",
                       "red_in_gripper")
    assert (v.action, v.state, m.state, m.ok) == ("red_in_gripper", "S1", "ERROR", False)
    assert str(v).splitlines()[:2] == ["Trace to property violation in DELIVER_FIRST:", "\ton"]
    assert not m.observe("close_to_red_bin") and m.violation is v  # ERROR is absorbing
    m.reset()
    assert m.ok and m.state == "S0"


def test_monitor_on_a_controller_can_raise(hom_for):
    c = Controller(hom_for)
    m = Monitor(never_blue(), raise_on_violation=True).attach(c)
    for a in ["on", "red_visible", "red_in_gripper", "close_to_red_bin", "blue_visible"]:
        c.fire(a)
    with pytest.raises(SafetyViolation, match="Trace to property violation in NEVER_BLUE") as e:
        c.fire("blue_in_gripper")
    assert e.value.violation.trace[-2:] == ("blue_visible", "blue_in_gripper")
    m.detach(c)


def test_nondeterministic_property_is_refused():
    lts = make_lts("P", ["S", "T"], ["a"], [(0, 0, 0), (0, 0, 1)], is_property=True)
    with pytest.raises(ControllerSpecError, match="two transitions on a"):
        Monitor(lts)


def test_team_monitor_matches_scalar_monitors(hom_for):
    rng = np.random.default_rng(3)
    n = 6
    team = TeamController(hom_for, n, history_limit=1000)
    tm = TeamMonitor(never_blue(), team)
    singles = [Controller(hom_for) for _ in range(n)]
    monitors = [Monitor(never_blue()).attach(c) for c in singles]
    for _ in range(12):
        r = rng.random((n, len(team.releasers))) < 0.3
        team.step(r)
        for c, row in zip(singles, r):
            c.step(dict(zip(team.releasers, row.tolist())))
    assert tm.violated.tolist() == [not m.ok for m in monitors]
    assert tm.violated.any() and not tm.violated.all()
    by_robot = {v.robot: v for v in tm.violations}
    for i, m in enumerate(monitors):
        if not m.ok:
            assert by_robot[i].trace == m.violation.trace and by_robot[i].action == "blue_in_gripper"
