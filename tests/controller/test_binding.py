"""bind(): every state a behaviour, every releaser a predicate, one error listing all mismatches."""

from __future__ import annotations

import numpy as np
import pytest

from fsmlang.controller import BindingError, Controller, SchemaBlend, TeamController, bind
from fsmlang.diagnostics import UsageError

from ._support import HOM_FOR_STATES

SCHEMAS = {"wander": 1.0, "avoid_obstacles": 2.0}


def _releasers(hom_for):
    return {r: (lambda p, r=r: p.get(r, False)) for r in hom_for.alphabet}


def test_complete_binding_steps_on_perception(hom_for):
    behaviours = {s: SCHEMAS for s in HOM_FOR_STATES}
    behaviours["OFF"] = lambda robot: None
    b = bind(hom_for, behaviours=behaviours, releasers=_releasers(hom_for))
    assert isinstance(b.controller, Controller) and callable(b.behaviour())
    assert b.step({"on": True}) == "WANDER"
    assert isinstance(b.behaviour(), SchemaBlend) and dict(b.behaviour()) == SCHEMAS
    assert b.step({"red_visible": True, "blue_visible": True}) == "ACQUIRE_RED"
    assert b.behaviour_table[0] is behaviours["OFF"]


def test_mismatches_are_listed_in_one_error_with_hints(hom_for):
    behaviours = {s: SCHEMAS for s in HOM_FOR_STATES if s != "ACQUIRE_RED"}
    behaviours["AQUIRE_RED"] = SCHEMAS
    releasers = _releasers(hom_for)
    del releasers["red_visible"], releasers["off"]
    releasers["red_visable"] = lambda p: True
    with pytest.raises(BindingError) as e:
        bind(hom_for, behaviours=behaviours, releasers=releasers)
    assert isinstance(e.value, UsageError)
    assert str(e.value) == (
        "binding does not match the spec HOM_FOR:\n"
        "  states without a behaviour: ACQUIRE_RED\n"
        "  behaviours for states the spec does not have: AQUIRE_RED (did you mean 'ACQUIRE_RED'?)\n"
        "  releasers without a predicate: red_visible, off\n"
        "  predicates for releasers the spec does not have: "
        "red_visable (did you mean 'red_visible'?)")
    assert e.value.missing_releasers == ["red_visible", "off"]


def test_bad_behaviours_and_predicates_are_reported(hom_for):
    behaviours = {s: SCHEMAS for s in HOM_FOR_STATES}
    behaviours["OFF"], behaviours["WANDER"] = 3, {"wander": float("nan")}
    releasers = _releasers(hom_for)
    releasers["on"] = True
    with pytest.raises(BindingError) as e:
        bind(hom_for, behaviours=behaviours, releasers=releasers)
    msg = str(e.value)
    assert "behaviour of OFF must be a callable or a mapping schema -> weight, got int" in msg
    assert "behaviour of WANDER: weight of motor schema 'wander' must be a finite number" in msg
    assert "predicate of on must be callable, got bool" in msg


def test_team_binding_builds_the_releaser_matrix(hom_for):
    team = TeamController(hom_for, 3)
    releasers = {r: (lambda p: np.zeros(3, bool)) for r in hom_for.alphabet}
    releasers["on"] = lambda p: p["switch"]
    b = bind(team, behaviours={s: SCHEMAS for s in HOM_FOR_STATES}, releasers=releasers)
    out = b.step({"switch": np.array([True, False, True])})
    assert [team.state_names[s] for s in out] == ["WANDER", "OFF", "WANDER"]
    assert b.behaviour(state="WANDER")["avoid_obstacles"] == 2.0
    with pytest.raises(UsageError, match="no single current state"):
        b.behaviour()


def test_a_generated_controller_binds_too(tmp_path, hom_for):
    from fsmlang.controller import generate

    from ._support import import_generated

    path = tmp_path / "m.py"
    path.write_text(generate(hom_for))
    c = import_generated(path).Controller()
    b = bind(c, behaviours={s: SCHEMAS for s in HOM_FOR_STATES}, releasers=_releasers(hom_for))
    assert b.step({"on": True}) == "WANDER" and b.controller is c
    with pytest.raises(TypeError, match="needs an LTS or a controller"):
        bind(42, behaviours={}, releasers={})
