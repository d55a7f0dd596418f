"""The numpy-free check of one process answers exactly as the numpy engine on every corpus process."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmlang.analysis.progress import ProgressSpec, progress_findings
from fsmlang.analysis.search import as_product, search
from fsmlang.analysis.sequential import explore_sequential, progress_sequential
from fsmlang.diagnostics import FsmlangError
from fsmlang.loading import load
from fsmlang.model.lts import ERROR, LTS, lts_from_labelled
from tests.corpus import corpus_files, needs_corpus


def _view(f):
    """What both engines must agree on in a finding (places in the spec come from the numpy graph)."""
    return (f.check, f.severity, f.message, f.trace, f.cycle, f.state, f.details)


def _same(lts: LTS, specs=()):
    graph, got = explore_sequential(lts)
    want = search(as_product(lts))
    for field in ("name", "states", "transitions", "depth", "deadlock_count", "deadlock_trace",
                  "deadlock_state", "verdict"):
        assert getattr(got, field) == getattr(want, field), field
    assert [(v.component, v.trace) for v in got.violations] == \
        [(v.component, v.trace) for v in want.violations]
    assert [_view(f) for f in progress_sequential(graph, specs)] == \
        [_view(f) for f in progress_findings(want.graph, specs)]


def _processes():
    out = []
    for path in corpus_files():
        try:
            prog = load(str(path)).program
        except FsmlangError:
            continue
        for name in prog.processes:
            try:
                out.append((path.name, name, prog.compile_process(name), prog.progress_specs()))
            except FsmlangError:
                continue  # a process that needs parameters: exercised through its composites
    return out


@needs_corpus
@pytest.mark.parametrize("file,name,lts,specs", _processes(),
                         ids=lambda v: v if isinstance(v, str) else "")
def test_every_corpus_process_is_answered_as_the_numpy_engine_answers(file, name, lts, specs):
    _same(lts, specs)


def test_error_end_deadlock_and_progress_with_conditions():
    lts = lts_from_labelled("P", ["A", "B", "C", "D"], [
        (0, "a", 1), (0, "b", 2), (1, "c", ERROR), (1, "d", 0), (2, "e", 3), (2, "e", 2), (3, "f", 3)])
    _same(lts)
    _same(lts, [ProgressSpec("A", frozenset({"a"})), ProgressSpec("C", frozenset({"a"}), frozenset({"f"}))])
    stop = lts_from_labelled("Q", ["A", "B", "E"], [(0, "a", 1), (1, "b", 2), (0, "c", 2)])
    _same(stop)
    _same(stop.with_end_states(frozenset({2})))


@st.composite
def _graphs(draw):
    """A random LTS: some states return to the start, some fall into cycles of their own, some stop or
    reach ERROR (so the start's component is the whole process, or one of several)."""
    n = draw(st.integers(1, 9))
    moves = draw(st.lists(st.tuples(st.integers(0, n - 1), st.sampled_from("abct"),
                                    st.integers(-1, n - 1)), max_size=24))
    labelled = [(s, "tau" if a == "t" else a, d) for s, a, d in moves]
    return lts_from_labelled("P", [f"S{k}" for k in range(n)], labelled)


@settings(max_examples=300, deadline=None)
@given(_graphs())
def test_random_processes_are_answered_as_the_numpy_engine_answers(lts):
    _same(lts)
    _same(lts, [ProgressSpec("A", frozenset({"a"})), ProgressSpec("C", frozenset({"b"}), frozenset({"c"}))])
