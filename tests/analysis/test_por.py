"""Partial-order reduction: the same deadlock and safety verdicts as the full search, valid traces."""

import pytest

from fsmlang.analysis.search import as_product, search
from fsmlang.diagnostics import FsmlangError
from fsmlang.model.lts import ERROR, lts_from_labelled
from fsmlang.model.product import Product
from tests.analysis.test_search import replay
from tests.corpus import CORPUS, expected_rows, needs_corpus
from tests.models import diners_components


def _stuck(components, joint) -> bool:
    """No joint action is possible in `joint` (a tuple of local states)."""
    for a in {x for i, c in enumerate(components) for x, _ in c.successors(joint[i])}:
        movers = [i for i, c in enumerate(components) if a in c.actions]
        if all(any(x == a for x, _ in components[i].successors(joint[i])) for i in movers):
            return False
    return True


def _hidden_to_names(product, trace):
    """A reported trace's steps as the components know them (a hidden step, shown as tau, cannot
    be replayed by name: such traces are checked for their verdict only)."""
    return None if "tau" in trace else list(trace)


def _assert_reduced_agrees(product: Product):
    full = search(product, record_edges=False)
    red = search(product, record_edges=False, reduction="por")
    assert red.verdict == full.verdict
    assert (red.deadlock_trace is None) == (full.deadlock_trace is None)
    # every component that can reach ERROR still does (the order may differ: not shortest traces)
    assert {v.component for v in red.violations} == {v.component for v in full.violations}
    if red.complete:
        assert red.deadlock_count == full.deadlock_count
        assert red.states <= full.states
    comps = product.components
    if red.deadlock_trace is not None:
        steps = _hidden_to_names(product, red.deadlock_trace)
        if steps is not None:
            ends = replay(comps, steps)
            assert ends and any(_stuck(comps, s) for s in ends)
    for v in red.violations:
        steps = _hidden_to_names(product, v.trace)
        if steps is not None:
            assert replay(comps, steps) is None  # the last step enters ERROR


def _corpus_products():
    from fsmlang.loading import load

    out = []
    for row in expected_rows():
        if not row["states"].isdigit() or int(row["states"]) > 60_000:
            continue
        try:
            system = load(str(CORPUS / row["file"])).program.system(row["target"])
        except FsmlangError:
            continue
        p = as_product(system)
        if len(p.components) > 1:
            out.append(pytest.param(p, id=f"{row['file']}:{row['target']}"))
    return out


@needs_corpus
@pytest.mark.parametrize("product", _corpus_products())
def test_every_corpus_target_gets_the_full_searchs_verdict_and_valid_traces(product):
    _assert_reduced_agrees(product)


@pytest.mark.parametrize("n", [2, 3, 5, 6])
def test_diners_deadlock_is_found_along_stubborn_sets(n):
    p = Product(tuple(diners_components(n)), "DINERS")
    _assert_reduced_agrees(p)
    red = search(p, record_edges=False, reduction="por")
    assert red.reduced and red.states < search(p, record_edges=False).states


def test_a_property_violation_is_kept_and_priority_is_never_reduced():
    p = lts_from_labelled("P", ["A", "B"], [(0, "a", 1), (1, "b", 0)])
    q = lts_from_labelled("Q", ["X"], [(0, "c", 0)])
    safe = lts_from_labelled("SAFE", ["S"], [(0, "a", 0), (0, "b", ERROR)])
    prod = Product((p, q, safe))
    _assert_reduced_agrees(prod)
    assert search(prod, record_edges=False, reduction="por").violations[0].component == "SAFE"
    pri = Product((p, q), priority=frozenset({"a"}))
    assert not search(pri, record_edges=False, reduction="por").reduced


def test_edges_kept_means_a_full_search():
    p = Product(tuple(diners_components(3)), "DINERS")
    r = search(p, record_edges=True, reduction="por")
    assert not r.reduced and r.states == search(p).states
