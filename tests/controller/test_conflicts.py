"""Releaser conflicts: who wins a simultaneous trigger, silenced by EXCLUSIVE sets."""

from __future__ import annotations

from fsmlang.controller import exclusive_pairs, releaser_conflicts
from fsmlang.diagnostics import Span
from fsmlang.model.lts import make_lts


def test_hom_for_conflicts_name_the_winner(hom_for):
    found = {f.state: f for f in releaser_conflicts(hom_for, {})}
    assert sorted(found) == ["ACQUIRE_BLUE", "ACQUIRE_RED", "WANDER"]
    w = found["WANDER"]
    assert (w.check, w.severity) == ("releaser_conflict", "warning")
    assert w.message == ("state WANDER: when several releasers are true at once, step() fires the "
                         "first in spec order: red_visible (to ACQUIRE_RED) wins over blue_visible, "
                         "off; blue_visible (to ACQUIRE_BLUE) wins over off; priority red_visible > "
                         "blue_visible > off (a binding's ReleaserPolicy may rank them otherwise, or "
                         "choose fairly: policy=fair)")
    assert w.trace == ("on",) and found["ACQUIRE_RED"].trace == ("on", "red_visible")
    assert w.details["hint"] == ("if they can never be true together, declare "
                                 "set EXCLUSIVE_WANDER = {red_visible, blue_visible, off}")


def test_exclusive_sets_silence_declared_pairs(hom_for):
    sets = {
        "EXCLUSIVE_COLOUR": frozenset({"red_visible", "blue_visible", "elsewhere"}),
        "EXCLUSIVE": frozenset({"red_in_gripper", "not_red_visible"}),
        "EXCLUSIVELY": frozenset({"blue_in_gripper", "not_blue_visible"}),  # not the prefix
        "COLOURS": frozenset({"red_visible", "off"}),
    }
    assert frozenset({"red_visible", "blue_visible"}) in exclusive_pairs(sets)
    found = {f.state: f for f in releaser_conflicts(hom_for, sets)}
    assert sorted(found) == ["ACQUIRE_BLUE", "WANDER"]
    assert found["WANDER"].details["wins"] == [["red_visible", "off"], ["blue_visible", "off"]]
    sets["EXCLUSIVE_OFF"] = frozenset({"red_visible", "blue_visible", "off"})
    assert "WANDER" not in {f.state for f in releaser_conflicts(hom_for, sets)}


def test_span_is_the_state_definition_and_unreachable_states_have_no_trace():
    span = Span(4, 1, 4, 7, "p.fsp")
    lts = make_lts("P", ["S", "T"], ["a", "b"], [(0, 0, 0), (1, 0, 0), (1, 1, 1)],
                   state_spans=(None, span))
    (f,) = releaser_conflicts(lts)
    assert f.state == "T" and f.span == span and f.trace == () and not f.details["reachable"]
