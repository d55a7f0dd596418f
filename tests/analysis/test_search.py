"""Safety search: LTSA's counts, shortest replayable traces for deadlock and ERROR, its verdict order."""

import itertools

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmlang.analysis.safety import NO_ERRORS, safety_findings, safety_summary
from fsmlang.analysis.search import search
from fsmlang.analysis.system import check_system
from fsmlang.diagnostics import StateExplosionError
from fsmlang.model import ops
from fsmlang.model.compose import Product
from fsmlang.model.lts import ERROR, lts_from_labelled
from tests.models import diners_components


def diners(n):
    return Product(tuple(diners_components(n)), "DINERS")


def replay(components, trace):
    """Run `trace` on the components jointly; the set of reachable joint states (None on ERROR)."""
    states = {tuple(0 for _ in components)}
    for a in trace:
        nxt = set()
        for st_ in states:
            movers = [i for i, c in enumerate(components) if a in c.actions]
            options = [[d for x, d in c.successors(st_[i]) if x == a] for i, c in
                       ((i, components[i]) for i in movers)]
            if any(not o for o in options):
                continue
            for choice in itertools.product(*options):
                if ERROR in choice:
                    return None
                s2 = list(st_)
                for i, d in zip(movers, choice):
                    s2[i] = d
                nxt.add(tuple(s2))
        assert nxt, f"trace step {a} is not possible"
        states = nxt
    return states


def test_diners_deadlock_is_the_book_trace():
    r = search(diners(5))
    assert (r.states, r.transitions, r.verdict) == (7774, 34240, "DEADLOCK")
    assert r.deadlock_trace == tuple(x for i in range(5)
                                     for x in (f"phil.{i}.sitdown", f"phil.{i}.right.get"))
    assert r.deadlock_count == 1
    f, = safety_findings(r)
    assert (f.check, f.message) == ("deadlock", "Trace to DEADLOCK:")
    # the trace leads to a state where nothing can move
    end = replay(diners(5).components, r.deadlock_trace)
    comps = diners(5).components
    for st_ in end:
        acts = {a for i, c in enumerate(comps) for a, _ in c.successors(st_[i])}
        assert all(any(a in c.actions and not any(x == a for x, _ in c.successors(st_[i]))
                       for i, c in enumerate(comps)) for a in acts)


MUTEX = ops.make_property(lts_from_labelled("MUTEX", ["0", "1"], [
    (0, "p.enter", 1), (1, "p.exit", 0), (0, "q.enter", 1), (1, "q.exit", 0)]))
LOOP = lts_from_labelled("LOOP", ["0", "1"], [(0, "enter", 1), (1, "exit", 0)])


def test_property_violation_names_the_property_and_gives_the_shortest_trace():
    r = search(Product((ops.prefix(LOOP, "p"), ops.prefix(LOOP, "q"), MUTEX), "S"))
    assert r.verdict == "PROPERTY_VIOLATION"
    v, = r.violations
    assert v.component == "MUTEX" and v.is_property and len(v.trace) == 2
    assert replay([ops.prefix(LOOP, "p"), ops.prefix(LOOP, "q"), MUTEX], v.trace) is None
    assert safety_summary(r) == "Trace to property violation in MUTEX:"


def test_no_deadlocks_or_errors():
    r = search(Product((ops.prefix(LOOP, "p"),), "S"))
    assert r.verdict == "OK" and safety_findings(r) == [] and safety_summary(r) == NO_ERRORS


def test_end_is_not_a_deadlock():
    once = lts_from_labelled("ONCE", ["0", "E"], [(0, "go", 1)], end_states=[1])
    assert search(once).verdict == "OK"
    stop = lts_from_labelled("STOP", ["0", "S"], [(0, "go", 1)])
    assert search(stop).verdict == "DEADLOCK"


def test_verdict_is_what_ltsas_breadth_first_search_meets_first():
    # From the start, `a` reaches a deadlock and `b` violates SAFE: both at depth 1, so the order of
    # the actions in the alphabet decides which one LTSA's queue meets first.
    safe = ops.make_property(lts_from_labelled("SAFE", ["0", "1"], [(0, "c", 1), (1, "b", 0)]))
    a_first = lts_from_labelled("P", ["0", "1", "2"], [(0, "a", 1), (0, "b", 2), (2, "c", 0)])
    b_first = lts_from_labelled("P", ["0", "1", "2"], [(0, "b", 2), (0, "a", 1), (2, "c", 0)])
    r = search(Product((a_first, safe), "S"))
    assert r.verdict == "DEADLOCK" and r.violations[0].trace == ("b",)
    assert [f.check for f in safety_findings(r)] == ["deadlock", "property"]
    r = search(Product((b_first, safe), "S"))
    assert r.verdict == "PROPERTY_VIOLATION" and r.deadlock_trace == ("a",)
    assert [f.check for f in safety_findings(r)] == ["property", "deadlock"]


def test_state_explosion_reports_depth_and_progress_callback_sees_layers():
    seen = []
    with pytest.raises(StateExplosionError, match="depth"):
        search(diners(4), max_states=200, on_progress=lambda s, t, d: seen.append((s, t, d)))
    assert seen and seen[-1][0] <= 200 and [d for _, _, d in seen] == list(range(1, len(seen) + 1))


def test_check_system_gives_counts_verdicts_and_the_lts():
    lts = lts_from_labelled("C", ["0", "1"], [(0, "a", 1), (1, "b", 0)])
    r = check_system(lts)
    assert (r.states, r.transitions, r.safety, r.progress) == (2, 2, "OK", "OK")
    assert r.lts() is lts and r.safety_text == NO_ERRORS
    d = check_system(diners(3))
    assert d.lts().n_states == d.states == 214


# ---- a property's ERROR is reachable iff some trace violates it ----------------------------------

@st.composite
def process(draw, deterministic=False):
    n = draw(st.integers(1, 3))
    pairs = draw(st.lists(st.tuples(st.integers(0, n - 1), st.sampled_from("ab")), max_size=6,
                          unique=deterministic))
    trans = [(s, a, draw(st.integers(0, n - 1))) for s, a in pairs]
    return lts_from_labelled("X", [str(i) for i in range(n)], trans, extra_actions="ab")


def shortest_violation(p, q):
    """BFS over (P state, Q state): the length of the shortest trace of P that Q does not allow."""
    frontier, seen, depth = {(0, 0)}, {(0, 0)}, 0
    while frontier:
        depth += 1
        nxt = set()
        for s, t in frontier:
            for a, d in p.successors(s):
                qd = [e for x, e in q.successors(t) if x == a]
                if not qd:
                    return depth
                if (d, qd[0]) not in seen:
                    seen.add((d, qd[0]))
                    nxt.add((d, qd[0]))
        frontier = nxt
    return None


@settings(max_examples=40, deadline=None)
@given(process(), process(deterministic=True))
def test_property_error_iff_a_trace_violates_it_and_traces_are_shortest(p, q):
    prop = ops.make_property(q.with_name("PROP"))
    r = search(Product((p, prop), "S"))
    expected = shortest_violation(p, q)
    if expected is None:
        assert not r.violations
    else:
        v, = r.violations
        assert len(v.trace) == expected
        assert replay([p, prop], v.trace) is None
