"""The explicit engine's three interning paths (numpy sorted, numpy unsorted, compiled) agree exactly."""

import numpy as np
import pytest

from fsmlang.analysis.search import as_product
from fsmlang.diagnostics import FsmlangError
from fsmlang.model import explore as explore_module
from fsmlang.model.explore import explore
from fsmlang.model.lts import ERROR, lts_from_labelled
from fsmlang.model.product import Product
from tests.corpus import expected_rows, needs_corpus
from tests.models import diners_components

FIELDS = ("parent", "via", "deadlocks", "ends", "error_edges", "codes")


def _graphs(product, monkeypatch):
    out = {}
    for jit in (False, True):
        monkeypatch.setattr(explore_module, "JIT_EDGES", 0 if jit else 1 << 62)
        for edges in (False, True):
            out[jit, edges] = explore(product, record_edges=edges)
    return out


def _assert_same(product, monkeypatch):
    graphs = _graphs(product, monkeypatch)
    ref = graphs[False, True]
    for key, g in graphs.items():
        for f in FIELDS:
            assert np.array_equal(getattr(g, f), getattr(ref, f)), (key, f)
        assert (g.layers, g.first_error, g.n_transitions) == \
            (ref.layers, ref.first_error, ref.n_transitions), key
        if key[1]:
            for f in ("edge_start", "edge_act", "edge_dst"):
                assert np.array_equal(getattr(g, f), getattr(ref, f)), (key, f)


def _corpus_products():
    from fsmlang.loading import load
    from tests.corpus import CORPUS

    out = []
    for row in expected_rows():
        if not row["states"].isdigit() or int(row["states"]) > 30_000:
            continue
        try:
            system = load(str(CORPUS / row["file"])).program.system(row["target"])
        except FsmlangError:
            continue
        out.append(pytest.param(as_product(system), id=f"{row['file']}:{row['target']}"))
    return out


@needs_corpus
@pytest.mark.parametrize("product", _corpus_products())
def test_corpus_targets_explore_identically_on_every_path(product, monkeypatch):
    _assert_same(product, monkeypatch)


def test_errors_nondeterminism_and_deadlocks_on_every_path(monkeypatch):
    p = lts_from_labelled("P", ["A", "B", "C"], [(0, "a", 1), (0, "a", 2), (1, "b", ERROR), (2, "c", 0),
                                                 (1, "tick", 1)])
    q = lts_from_labelled("Q", ["X", "Y"], [(0, "a", 1), (1, "b", 0), (1, "c", 0), (1, "tick", 1)])
    _assert_same(Product((p, q)), monkeypatch)
    _assert_same(Product(tuple(diners_components(4))), monkeypatch)
