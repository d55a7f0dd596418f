"""Progress checks: terminal sets, LTSA's default check, declared and conditional progress, traces."""

from fsmlang.analysis.progress import SAFETY_FIRST, ProgressSpec, progress_findings, terminal_sets
from fsmlang.analysis.search import search
from fsmlang.analysis.system import check_system
from fsmlang.model import ops
from fsmlang.model.compose import Product
from fsmlang.model.lts import lts_from_labelled

# start -> either loop on {a, b} forever, or drop into a loop on c alone
SPLIT = lts_from_labelled("SPLIT", ["S", "A", "B", "C"], [
    (0, "go", 1), (0, "skip", 3), (1, "a", 2), (2, "b", 1), (3, "c", 3)])


def graph(lts_or_product):
    return search(lts_or_product).graph


def walk(lts, trace, start=0):
    """The state reached by a deterministic trace (tau steps included by name)."""
    s = start
    for a in trace:
        s = next(d for x, d in lts.successors(s) if x == a)
    return s


def test_terminal_sets_are_the_closed_strong_components():
    sets = terminal_sets(graph(SPLIT))
    assert sorted(len(t.states) for t in sets) == [1, 2]


def test_default_check_wants_every_action_in_every_terminal_set():
    f, = progress_findings(graph(SPLIT))
    assert f.message.startswith("Progress violation for actions: {")
    assert set(f.details["missing"]) >= {"go", "skip"}
    # the trace leads into the terminal set and the cycle returns to where it started
    root = walk(SPLIT, f.trace)
    assert walk(SPLIT, f.cycle, root) == root and f.cycle


def test_declared_progress_and_its_trace_and_cycle():
    f, = progress_findings(graph(SPLIT), [ProgressSpec("AB", frozenset({"a"}))])
    assert f.message == "Progress violation: AB"
    assert f.trace == ("skip",) and f.cycle == ("c",)
    assert f.details["actions_in_terminal_set"] == ["c"]
    assert progress_findings(graph(SPLIT), [ProgressSpec("ANY", frozenset({"a", "c"}))]) == []


def test_conditional_progress_only_where_the_condition_occurs():
    assert progress_findings(graph(SPLIT), [ProgressSpec("IF_B", frozenset({"a"}), frozenset({"b"}))]) == []
    f, = progress_findings(graph(SPLIT), [ProgressSpec("IF_C", frozenset({"a"}), frozenset({"c"}))])
    assert f.message == "Progress violation: IF_C"


def test_deadlock_and_end_states_are_terminal_sets_without_actions():
    once = lts_from_labelled("ONCE", ["0", "E"], [(0, "go", 1)], end_states=[1])
    f, = progress_findings(graph(once), [ProgressSpec("GO", frozenset({"go"}))])
    assert f.trace == ("go",) and f.cycle == ()


def test_hidden_actions_are_tau_and_never_count():
    loop = lts_from_labelled("L", ["0", "1"], [(0, "a", 1), (1, "b", 0)])
    hidden = Product((loop,), "H", hidden=frozenset({"b"}))
    assert progress_findings(graph(hidden)) == []
    f, = progress_findings(graph(hidden), [ProgressSpec("B", frozenset({"b"}))])
    assert "tau" in f.cycle


def test_error_reachable_is_a_progress_violation_in_ltsas_verdict():
    user = lts_from_labelled("U", ["0", "1"], [(0, "a", 1), (1, "b", 0)])
    two = ops.make_property(lts_from_labelled("NOB", ["0", "1"], [(0, "a", 1), (1, "a", 0)],
                                              extra_actions=["b"]))
    r = check_system(Product((user, two), "S"))
    assert r.safety == "PROPERTY_VIOLATION" and r.progress == "VIOLATION"
    assert any(f.message == SAFETY_FIRST and f.severity == "note" for f in r.findings)


def test_terminal_sets_past_the_memory_budget_are_refused_before_the_search_allocates():
    import pytest

    from fsmlang.diagnostics import StateExplosionError
    from fsmlang.limits import Limits, resident, within
    from fsmlang.loading import load
    from fsmlang.model.explore import explore

    system = load("P = (a -> b -> P).\n||S = forall[i:1..15] p[i]:P.\n").program.system("S")
    g = explore(system, record_edges=True, max_states=10 ** 6)
    # (the check needs 16 bytes an edge: 7.5 MiB)
    with within(Limits(max_memory=resident() + 2 ** 20)), pytest.raises(StateExplosionError) as info:
        progress_findings(g)
    assert info.value.diagnostics[0].message.startswith(
        "S: the state space needs more than the memory budget of ")
    assert info.value.diagnostics[0].message.endswith(
        "(finding the terminal sets of 32,768 states, 491,520 transitions)")
