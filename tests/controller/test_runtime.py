"""The scalar Controller's interface on the paper's HOM_FOR."""

from __future__ import annotations

import random

import pytest

from fsmlang.controller import Controller, TransitionError, compile_controller
from fsmlang.model.lts import make_lts


def test_start_enabled_fire(hom_for):
    c = compile_controller(hom_for)
    assert c.state == "OFF" and c.enabled() == ("on",)
    assert c.fire("on") == "WANDER"
    assert c.enabled() == ("red_visible", "blue_visible", "off")
    assert c.state_index == hom_for.state_names.index("WANDER")


def test_step_prefers_spec_order_when_releasers_coincide(hom_for):
    c = Controller(hom_for)
    c.fire("on")
    assert c.step({"red_visible": True, "blue_visible": True}) == "ACQUIRE_RED"
    assert c.step({"red_visible": True}) == "ACQUIRE_RED"  # not enabled here: stays
    assert c.step({"not_red_visible": True, "red_in_gripper": False}) == "WANDER"
    assert c.step({}) == "WANDER"
    assert c.step({"blue_visible": True, "off": True}) == "ACQUIRE_BLUE"


def test_fire_not_enabled_names_state_and_enabled_actions(hom_for):
    c = Controller(hom_for)
    with pytest.raises(TransitionError) as e:
        c.fire("off")
    assert isinstance(e.value, ValueError)
    assert str(e.value) == "HOM_FOR: 'off' is not enabled in state OFF; enabled: on"
    assert (e.value.state, e.value.action, e.value.enabled) == ("OFF", "off", ("on",))
    assert c.state == "OFF" and not c.history


def test_fire_unknown_action_hints(hom_for):
    c = Controller(hom_for)
    c.fire("on")
    with pytest.raises(TransitionError, match=r"\('red_visble' is not an action of this spec; "
                                              r"did you mean 'red_visible'\?\)"):
        c.fire("red_visble")


def test_step_rejects_unknown_releaser_names(hom_for):
    c = Controller(hom_for)
    with pytest.raises(ValueError, match="unknown releaser 'onn'; did you mean 'on'\\?"):
        c.step({"onn": True})


def test_history_is_bounded_and_reset_forgets(hom_for):
    c = Controller(hom_for, history_limit=3)
    for a in ["on", "off", "on", "red_visible", "not_red_visible"]:
        c.fire(a)
    assert list(c.history) == ["on", "red_visible", "not_red_visible"]
    c.reset()
    assert c.state == "OFF" and list(c.history) == []


def test_observers_see_every_transition(hom_for):
    c = Controller(hom_for)
    seen = []
    c.add_observer(lambda a, s, d: seen.append((a, s, d)))
    c.fire("on")
    c.step({"off": True})
    assert seen == [("on", "OFF", "WANDER"), ("off", "WANDER", "OFF")]


def test_end_state_offers_nothing():
    c = Controller(make_lts("P", ["S", "E"], ["go"], [(0, 0, 1)], end_states=[1]))
    c.fire("go")
    assert c.at_end and c.enabled() == ()
    with pytest.raises(TransitionError, match="enabled: nothing"):
        c.fire("go")


def test_random_walk_agrees_with_the_lts(hom_for):
    c, rng, state = Controller(hom_for), random.Random(7), 0
    for _ in range(5000):
        moves = hom_for.successors(state)
        a, state = rng.choice(moves)
        assert c.fire(a) == hom_for.state_names[state]


def test_controller_from_a_team_spec_is_rejected_with_a_type_error():
    with pytest.raises(TypeError, match="expected an LTS"):
        Controller("not an lts")
