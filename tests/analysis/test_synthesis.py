"""Controller synthesis: supervisors, nonblocking supervisors and GR(1) games, each result verified by
the project's own checkers on the closed loop (controller || environment), both engines agreeing."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fsmlang
from fsmlang.analysis.ltl import Always, And, Atom, Eventually, Fluent, Implies, Not, Or, check_ltl
from fsmlang.analysis.synthesis import Goal, Proposition, synthesise
from fsmlang.diagnostics import FsmlangError
from fsmlang.model.compose import parallel
from fsmlang.model.lts import ERROR, lts_from_labelled

BIN = """
ROBOT(I=1) = (r[I].request -> r[I].enter -> INSIDE),
INSIDE = (r[I].work -> INSIDE | r[I].leave -> ROBOT).
||ROBOTS = (ROBOT(1) || ROBOT(2)).
property MUTEX = (r[i:1..2].enter -> r[i].leave -> MUTEX).
"""

def _bin():
    env = fsmlang.compile_lts(BIN, "ROBOTS")
    mutex = fsmlang.compile_lts(BIN, "MUTEX")
    enters = frozenset(a for a in env.alphabet if a.endswith("enter"))
    return env, mutex, enters


def _fluents(env):
    """Waiting_i: robot i has asked and not yet entered; Inside_i: robot i is in the bin."""
    out = {}
    for i in (1, 2):
        out[f"Waiting{i}"] = Fluent(f"Waiting{i}", frozenset({f"r.{i}.request"}), frozenset({f"r.{i}.enter"}))
        out[f"Inside{i}"] = Fluent(f"Inside{i}", frozenset({f"r.{i}.enter"}), frozenset({f"r.{i}.leave"}))
    return out


def _closed_loop(controller, environment):
    return parallel([controller, *environment], "CLOSED")


def _assert_safe(closed, properties):
    """No move of the closed loop (with the properties composed in) reaches ERROR."""
    checked = parallel([closed, *properties], "CHECKED") if properties else closed
    assert all(d != ERROR for _, _, d in checked.transitions)


def _assert_no_deadlock(closed):
    sources = {s for s, _, _ in closed.transitions}
    assert sources == set(range(closed.n_states)) - set(closed.end_states)


def test_supervisor_keeps_the_bin_mutually_exclusive_and_is_maximally_permissive():
    env, mutex, enters = _bin()
    for engine in ("explicit", "symbolic"):
        result = synthesise([env], Goal("G", controllable=enters, safety=(mutex,)), name="SUP",
                            engine=engine)
        assert result.realisable and result.kind == "safety"
        closed = _closed_loop(result.controller, [env])
        _assert_safe(closed, [mutex])
        # maximally permissive: the closed loop is exactly ROBOTS || MUTEX without the ERROR moves
        free = parallel([env, mutex], "FREE")
        assert closed.n_states == free.n_states
        assert closed.n_transitions == sum(1 for _, _, d in free.transitions if d != ERROR)


def test_unrealisable_safety_names_the_uncontrollable_trace():
    env, mutex, _ = _bin()
    result = synthesise([env], Goal("G", controllable=frozenset(), safety=(mutex,)), name="SUP")
    assert not result.realisable
    assert result.counter.trace[-1].endswith("enter") and len(result.counter.trace) == 4
    assert "safety property MUTEX is violated" in result.counter.explain()


def test_nonblocking_supervisor_never_gets_stuck_and_can_always_reach_a_mark():
    # the machine may break (uncontrollable); once broken a second start is fatal, and only a
    # repair marks the job as done: the supervisor must never start twice without a finish
    env = fsmlang.compile_lts("""
        M = (start -> WORK), WORK = (finish -> M | break -> BROKEN), BROKEN = (repair -> M | start -> BROKEN).
    """, "M")
    never_start_broken = fsmlang.compile_lts(
        "property P = (start -> (finish -> P | break -> repair -> P)).", "P")
    goal = Goal("G", controllable=frozenset({"start", "repair"}), safety=(never_start_broken,),
                marking=frozenset({"finish", "repair"}), nonblocking=True)
    results = [synthesise([env], goal, name="C", engine=e) for e in ("explicit", "symbolic")]
    for r in results:
        assert r.realisable and r.kind == "nonblocking"
        closed = _closed_loop(r.controller, [env])
        _assert_safe(closed, [never_start_broken])
        _assert_no_deadlock(closed)
        assert {a for _, a, _ in closed.iter_labelled()} == {"start", "finish", "break", "repair"}
    assert results[0].controller.transitions == results[1].controller.transitions


def test_nonblocking_fails_where_no_mark_stays_reachable():
    env = lts_from_labelled("ENV", ["A", "B", "TRAP"], [(0, "go", 1), (1, "done", 0), (1, "slip", 2),
                                                        (2, "spin", 2)])
    goal = Goal("G", controllable=frozenset({"go"}), marking=frozenset({"done"}), nonblocking=True)
    result = synthesise([env], goal, name="C")
    assert not result.realisable
    assert result.counter.defeated == "a marked state reachable"


def _gr1_formula(goal):
    """[]<> each assumption -> []<> each goal, as an LTL formula the project's checker reads."""
    def gf(props):
        parts = [Always(Eventually(p.formula)) for p in props]
        out = parts[0]
        for p in parts[1:]:
            out = And(out, p)
        return out
    return Implies(gf(goal.assumptions), gf(goal.liveness)) if goal.assumptions else gf(goal.liveness)


def _bin_gr1_goal(with_assumption: bool):
    env, mutex, enters = _bin()
    fl = _fluents(env)
    liveness = tuple(Proposition(f"SERVED{i}", Not(Atom(f"Waiting{i}"))) for i in (1, 2))
    assumptions = (Proposition("BIN_FREED", Not(Or(Atom("Inside1"), Atom("Inside2")))),) \
        if with_assumption else ()
    return env, mutex, Goal("G", controllable=enters, safety=(mutex,), liveness=liveness,
                            assumptions=assumptions, fluents=fl)


def test_gr1_serves_every_robot_when_the_bin_is_freed_infinitely_often():
    env, mutex, goal = _bin_gr1_goal(with_assumption=True)
    results = [synthesise([env], goal, name="C", engine=e) for e in ("explicit", "symbolic")]
    for r in results:
        assert r.realisable and r.kind == "gr1"
        closed = _closed_loop(r.controller, [env])
        _assert_safe(closed, [mutex])
        _assert_no_deadlock(closed)
        assert check_ltl(closed, _gr1_formula(goal), goal.fluents, "GR1") is None
    assert results[0].winning_states == results[1].winning_states
    assert results[0].controller.transitions == results[1].controller.transitions


def test_gr1_without_the_assumption_is_unrealisable_with_a_counter_strategy():
    env, _, goal = _bin_gr1_goal(with_assumption=False)
    # a robot that never leaves keeps the other waiting, whatever the controller does
    r = synthesise([env], goal, name="C")
    assert not r.realisable
    assert r.counter.defeated.startswith("SERVED1 and SERVED2 together (here SERVED")
    assert r.counter.cycle, "a liveness counter-strategy ends in a loop"
    explained = r.counter.explain()
    assert "forever" in explained and r.counter.defeated in explained


def test_a_proposition_must_not_be_temporal():
    with pytest.raises(ValueError, match="proposition over fluents"):
        Goal("G", controllable=frozenset(), liveness=(Proposition("L", Always(Atom("a"))),))


# ---- random games: the two engines agree, and every controller is verified -----------------------
@st.composite
def games(draw):
    n = draw(st.integers(2, 6))
    actions = ["a", "b", "c", "u", "v"]
    # deterministic environments: one move per (state, action), as synthesis requires
    moves = draw(st.dictionaries(st.tuples(st.integers(0, n - 1), st.sampled_from(actions)),
                                 st.integers(-1, n - 1), min_size=1, max_size=14))
    rows = [(src, a, d) for (src, a), d in moves.items()]
    ctrl = frozenset(draw(st.sets(st.sampled_from(actions))))
    live = draw(st.sampled_from([(), ("a",), ("a", "u")]))
    assume = draw(st.sampled_from([(), ("v",)]))
    return sorted(rows), n, ctrl, live, assume


@settings(max_examples=60, deadline=None)
@given(games())
def test_random_games_engines_agree_and_controllers_hold(game):
    rows, n, ctrl, live, assume = game
    env = lts_from_labelled("ENV", [f"S{i}" for i in range(n)], rows, extra_actions=["a", "b", "c", "u", "v"])
    goal = Goal("G", controllable=ctrl, liveness=tuple(Proposition(a, Atom(a)) for a in live),
                assumptions=tuple(Proposition(a, Atom(a)) for a in assume))
    ex = synthesise([env], goal, name="C")
    sy = synthesise([env], goal, name="C", engine="symbolic")
    assert (ex.realisable, ex.winning_states) == (sy.realisable, sy.winning_states)
    if not ex.realisable:
        assert ex.counter is not None and sy.counter is not None
        return
    assert ex.controller.transitions == sy.controller.transitions
    closed = _closed_loop(ex.controller, [env])
    assert all(d != ERROR for _, _, d in closed.transitions)
    if live:
        _assert_no_deadlock(closed)
        fluents = {a: Fluent(a, frozenset({a}), frozenset(env.alphabet) - {a}) for a in (*live, *assume)}
        assert check_ltl(closed, _gr1_formula(goal), fluents, "GR1") is None


def test_an_environment_the_controller_cannot_follow_is_refused():
    # after `a` the environment is in S0 or S1 and which actions are possible depends on which: the
    # controller cannot see it (a game of imperfect information), so the environment is refused
    env = lts_from_labelled("ENV", ["S0", "S1"], [(0, "a", 0), (0, "a", 1), (0, "b", 0), (1, "b", -1)])
    for engine in ("explicit", "symbolic"):
        with pytest.raises(FsmlangError, match="ENV has two moves on a from S0 \\(to S0 and to S1\\)"):
            synthesise([env], Goal("G", controllable=frozenset({"b"})), name="C", engine=engine)
    hidden = lts_from_labelled("ENV", ["S0", "S1"], [(0, "tau", 1), (1, "b", 0)])
    with pytest.raises(FsmlangError, match="ENV has a hidden move from S0"):
        synthesise([hidden], Goal("G", controllable=frozenset({"b"})), name="C")
