"""EdgeStore: chunks appended across growths join back to their concatenation, cast, with each
source's edges found through the offsets."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmlang.model import edgestore


@settings(max_examples=40, deadline=None)
@given(st.lists(st.lists(st.integers(0, 5), max_size=40), max_size=12))
def test_appended_chunks_join_to_their_concatenation(chunk_rows):
    import pytest

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(edgestore, "FIRST", 4)   # tiny columns: growths by a quarter and beyond it
        store = edgestore.EdgeStore(np.int16)
        sources, values = [], []
        for i, rows in enumerate(chunk_rows):  # chunk i: 6 sources, each edge's source in `rows`
            rows = np.sort(np.array(rows, dtype=np.int64))
            vals = np.arange(len(rows), dtype=np.int64) + 1000 * i
            store.append(rows, 6, vals % 7, -vals)
            sources += (rows + 6 * i).tolist()
            values += vals.tolist()
        start, act, dst = store.joined()
    want = np.array(values, dtype=np.int64)
    assert (start.dtype, act.dtype, dst.dtype) == (np.int32, np.int16, np.int32)
    assert act.tolist() == (want % 7).tolist() and dst.tolist() == (-want).tolist()
    assert len(start) == 6 * len(chunk_rows) + 1 and start[-1] == len(want)
    assert np.repeat(np.arange(len(start) - 1), np.diff(start)).tolist() == sources
    assert store.n == 0 and store.counts == [] and len(store.dst) == 0


def test_offsets_widen_past_int32():
    assert edgestore.offsets_dtype(2**31 - 2) == np.int32
    assert edgestore.offsets_dtype(2**31) == np.int64
