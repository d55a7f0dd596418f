"""Composites of 10^9 states and ranges of 10^8 values end every verb with a positioned exit 2, fast.

With --max-states the search stops there; without it, at the memory budget (here a small
--max-memory, so the test is quick: the default budget behaves alike, later); `draw` composes only
as far as telling how large the refused LTS is; rendering an LTS that fits is checked against the
budget before its text is built (commands/_output.py).
"""

from __future__ import annotations

import pytest

from fsmlang.cli import main
from fsmlang.commands._output import check_render_memory
from fsmlang.diagnostics import StateExplosionError
from fsmlang.limits import Limits, resident, within

HUGE = "P = (a -> b -> P).\n||S = forall[i:1..30] p[i]:P.\n"  # 2^30 states, none shared
RANGE = "range R = 0..100000000\nP = (a[i:R] -> P).\n"
VERBS = {"table": [], "lts": [], "check": [], "draw": ["-o", "x.svg", "--minimise", "weak"]}


def _run(tmp_path, monkeypatch, capsys, text: str, *args: str) -> tuple[int, str]:
    (tmp_path / "s.fsp").write_text(text, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    code = main([*args, "s.fsp"])
    out = capsys.readouterr()
    return code, out.err + out.out


@pytest.mark.parametrize("verb", sorted(VERBS))
def test_max_states_stops_every_verb(tmp_path, monkeypatch, capsys, verb):
    code, text = _run(tmp_path, monkeypatch, capsys, HUGE, verb, *VERBS[verb], "--max-states", "2000")
    assert code == 2
    assert "s.fsp:2:3: error: S: more than 2,000 states (explored " in text
    assert "Traceback" not in text


@pytest.mark.parametrize("verb", sorted(VERBS))
def test_the_memory_budget_stops_every_verb_without_max_states(tmp_path, monkeypatch, capsys, verb):
    limit = resident() + 150 * 2 ** 20
    code, text = _run(tmp_path, monkeypatch, capsys, HUGE, verb, *VERBS[verb],
                      "--max-memory", str(limit))
    assert code == 2
    assert "s.fsp:2:3: error: S: the state space needs more than the memory budget of " in text


@pytest.mark.parametrize("verb", sorted(VERBS))
def test_a_range_of_a_hundred_million_values_is_refused(tmp_path, monkeypatch, capsys, verb):
    code, text = _run(tmp_path, monkeypatch, capsys, RANGE, verb, *VERBS[verb])
    assert code == 2
    assert "s.fsp:1:7: error: the range 0..100000000 has more than ten million values" in text


def test_draw_as_it_is_composes_only_far_enough_to_refuse(tmp_path, monkeypatch, capsys):
    code, text = _run(tmp_path, monkeypatch, capsys, HUGE, "draw", "-o", "x.svg")
    assert code == 2
    assert text.startswith("fsmlang draw: error: S has more than 100,000 states: more than a readable "
                           "drawing holds (--limit 100). Draw instead:\n  --components       its 30 "
                           "components side by side (states: p.1:P 2, p.2:P 2,")
    assert "  --limit N        all of it anyway" in text


def test_draw_components_of_a_huge_composite_does_not_compose_it(tmp_path, monkeypatch, capsys):
    code, _ = _run(tmp_path, monkeypatch, capsys, HUGE, "draw", "--components", "-o", "x.svg")
    assert code == 0 and (tmp_path / "x.svg").stat().st_size > 0


def test_rendering_past_the_budget_is_refused_before_the_text_is_built():
    from fsmlang import compile_lts

    lts = compile_lts("P = (a -> b -> P).\n||S = forall[i:1..8] p[i]:P.\n")
    with within(Limits(max_memory=resident() + 1000)), pytest.raises(StateExplosionError) as info:
        check_render_memory(lts, "json", "s.fsp")
    d = info.value.diagnostics[0]
    assert d.message.startswith("S: writing its 256 states and 2,048 transitions as json needs about "
                                "1012.5 KiB more, past the memory budget of ")
    assert str(d.span) == "s.fsp"


def test_materialising_past_the_budget_is_refused_before_the_tuples_are_made():
    from fsmlang.loading import load
    from fsmlang.model.compose import materialise
    from fsmlang.model.explore import explore

    system = load("P = (a -> b -> P).\n||S = forall[i:1..12] p[i]:P.\n").program.system("S")
    graph = explore(system, record_edges=True, max_states=10 ** 6)
    with within(Limits(max_memory=resident() + 2 ** 20)), pytest.raises(StateExplosionError) as info:
        materialise(graph)
    assert info.value.diagnostics[0].message.startswith(
        "S: the state space needs more than the memory budget of ")
    assert info.value.diagnostics[0].message.endswith(
        "(4,096 states and 49,152 transitions to build as an LTS)")
