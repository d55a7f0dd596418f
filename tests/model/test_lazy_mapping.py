"""LazyMapping (an elaborated process's transition places, built on first use) answers as the dict it
makes, makes it once, and the places it gives are those written in the spec, first place first."""

import fsmlang
from fsmlang.model.lts import LazyMapping


def test_it_answers_as_the_dict_it_makes_and_makes_it_once():
    calls = []

    def make():
        calls.append(1)
        return {(0, 1, 2): "x", (1, 1, 0): "y"}

    lazy = LazyMapping(make)
    assert calls == []
    assert lazy[(0, 1, 2)] == "x" and lazy.get((9, 9, 9)) is None and (1, 1, 0) in lazy
    assert list(lazy) == [(0, 1, 2), (1, 1, 0)] and len(lazy) == 2 and bool(lazy)
    assert lazy == {(0, 1, 2): "x", (1, 1, 0): "y"} and repr(lazy) == repr(make())
    assert len(calls) == 2  # the mapping's one call, and the repr comparison's own
    assert not LazyMapping(dict) and LazyMapping(dict) == {}


def test_an_elaborated_process_places_each_transition_where_it_was_first_written():
    text = "P = (a -> Q | a -> Q | b -> P),\nQ = (c -> P | c -> P).\n"
    lts = fsmlang.load(text).program.compile_process("P")
    assert isinstance(lts.transition_spans, LazyMapping)
    places = {lts.actions[a]: (sp.line, sp.column)
              for (_, a, _), sp in lts.transition_spans.items()}
    assert places == {"a": (1, 6), "b": (1, 24), "c": (2, 6)}
    assert set(lts.transition_spans) == set(lts.transitions)
