"""Runtime, generated module and team controller accept exactly the traces of generated LTSs."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fsmlang.controller import Controller, TeamController, TransitionError
from fsmlang.controller.codegen import generate
from fsmlang.model.lts import make_lts

from ._support import import_generated


@st.composite
def deterministic_lts(draw):
    """A random deterministic LTS: each (state, action) has at most one target."""
    n, k = draw(st.integers(1, 6)), draw(st.integers(1, 4))
    moves = [(s, a, d) for s in range(n) for a in range(k)
             if (d := draw(st.none() | st.integers(0, n - 1))) is not None]
    return make_lts("P", [f"S{i}" for i in range(n)], [f"a{j}" for j in range(k)], moves)


def reference_run(lts, trace):
    """States visited by `trace` in `lts`, and how many of its actions were accepted."""
    delta = {(s, lts.actions[a]): d for s, a, d in lts.transitions}
    state, visited = 0, []
    for i, a in enumerate(trace):
        if (state, a) not in delta:
            return visited, i
        state = delta[(state, a)]
        visited.append(lts.state_names[state])
    return visited, len(trace)


def scalar_run(controller, trace, refusal=TransitionError):
    """The same, by firing on a controller until it refuses."""
    visited = []
    for i, a in enumerate(trace):
        try:
            visited.append(controller.fire(a))
        except refusal:
            return visited, i
    return visited, len(trace)


def team_run(team, traces):
    """Each robot fed its own trace by one-hot steps; a robot stops at its first refused action."""
    col = {a: i for i, a in enumerate(team.releasers)}
    runs = [([], len(t)) for t in traces]
    alive = np.ones(len(traces), bool)
    for t in range(max(map(len, traces), default=0)):
        r = np.zeros((len(traces), len(team.releasers)), bool)
        for i, tr in enumerate(traces):
            if alive[i] and t < len(tr):
                r[i, col[tr[t]]] = True
        team.step(r)
        for i, tr in enumerate(traces):
            if alive[i] and t < len(tr):
                if team.last_actions[i] < 0:
                    alive[i], runs[i] = False, (runs[i][0], t)
                else:
                    runs[i][0].append(team.state_of(i))
    return runs


@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])  # session-scoped factory
@given(st.data())
def test_all_three_accept_exactly_the_traces_of_the_lts(tmp_path_factory, data):
    lts = data.draw(deterministic_lts())
    traces = data.draw(st.lists(st.lists(st.sampled_from(lts.alphabet), max_size=20),
                                min_size=1, max_size=4))
    path = tmp_path_factory.mktemp("gen") / "ctrl.py"
    path.write_text(generate(lts))
    generated = import_generated(path)
    team = TeamController(lts, len(traces))
    expected = [reference_run(lts, t) for t in traces]
    assert [scalar_run(Controller(lts), t) for t in traces] == expected
    assert [scalar_run(generated.Controller(), t, generated.TransitionError)
            for t in traces] == expected
    assert team_run(team, traces) == expected
