"""Which LTSs compile to controllers, and the diagnostics for those that do not."""

from __future__ import annotations

import pytest

from fsmlang.controller import ControllerSpecError, compile_controller, controller_table
from fsmlang.controller.table import NOT_ENABLED
from fsmlang.diagnostics import FsmlangError, Span
from fsmlang.model.lts import make_lts


def test_hom_for_table_follows_spec_order(hom_for):
    t = controller_table(hom_for)
    assert t.releasers == ("on", "red_visible", "blue_visible", "off", "red_in_gripper",
                           "not_red_visible", "close_to_red_bin", "blue_in_gripper",
                           "not_blue_visible", "close_to_blue_bin")
    wander = t.state_names.index("WANDER")
    assert [(t.releasers[a], t.state_names[d]) for a, d in t.moves(wander)] == [
        ("red_visible", "ACQUIRE_RED"), ("blue_visible", "ACQUIRE_BLUE"), ("off", "OFF")]
    assert t.next_state[0][t.releasers.index("off")] == NOT_ENABLED


def test_nondeterministic_choice_gives_one_diagnostic_each_at_the_transition():
    span = Span(3, 17, 3, 18, "p.fsp")
    lts = make_lts("P", ["S", "X", "Y"], ["a", "b"],
                   [(0, 0, 1), (0, 0, 2), (1, 1, 0), (1, 1, 1), (1, 1, 2)],
                   transition_spans={(0, 1, 2): span})
    with pytest.raises(FsmlangError) as e:
        compile_controller(lts)
    msgs = [d.message for d in e.value.diagnostics]
    assert msgs == ["state S has two transitions on a: to X and to Y",
                    "state X has 3 transitions on b: to S, to X and to Y"]
    assert e.value.diagnostics[0].span == span
    assert all(d.code == "nondeterminism" and d.severity == "error" for d in e.value.diagnostics)


def test_position_falls_back_to_the_state_then_the_process():
    state_span, proc_span = Span(2, 1, 2, 5, "p.fsp"), Span(1, 1, 1, 3, "p.fsp")
    lts = make_lts("P", ["S", "T"], ["a"], [(0, 0, 0), (0, 0, 1), (1, 0, 0), (1, 0, 1)],
                   state_spans=(state_span, None), span=proc_span)
    spans = [d.span for d in pytest.raises(ControllerSpecError, controller_table, lts)
             .value.diagnostics]
    assert spans == [state_span, proc_span]


def test_error_and_tau_moves_are_refused_with_reasons():
    lts = make_lts("P", ["S", "T"], ["tau", "a", "b"], [(0, 0, 1), (1, 1, -1), (1, 2, 0)])
    with pytest.raises(ControllerSpecError) as e:
        controller_table(lts)
    assert [(d.code, d.message) for d in e.value.diagnostics] == [
        ("controller_tau", ("state S has an internal (tau) transition to T; "
                           "a controller moves only on releasers")),
        ("controller_error", "state T reaches ERROR on a; a controller must never enter ERROR"),
    ]
    assert "Monitor" in e.value.diagnostics[1].hint


def test_alphabet_extension_gives_a_column_never_enabled():
    lts = make_lts("P", ["S"], ["a", "extra"], [(0, 0, 0)])
    t = controller_table(lts)
    assert t.releasers == ("a", "extra") and t.next_state == ((0, NOT_ENABLED),)
