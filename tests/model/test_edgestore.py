"""EdgeStore: chunks appended across block boundaries join back to their concatenation, cast."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmlang.model import edgestore


@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(0, 40), max_size=12))
def test_appended_chunks_join_to_their_concatenation(sizes):
    import pytest

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(edgestore, "FIRST", 4)   # tiny blocks: every boundary case within a few chunks
        mp.setattr(edgestore, "BLOCK", 16)
        store = edgestore.EdgeStore(np.int16)
        chunks = [np.arange(k, dtype=np.int64) + 1000 * i for i, k in enumerate(sizes)]
        for c in chunks:
            store.append(c, c % 7, -c)
        src, act, dst = store.joined()
    want = np.concatenate(chunks) if chunks else np.zeros(0, dtype=np.int64)
    assert (src.dtype, act.dtype, dst.dtype) == (np.int32, np.int16, np.int32)
    assert src.tolist() == want.tolist() and act.tolist() == (want % 7).tolist()
    assert dst.tolist() == (-want).tolist() and store.blocks == [[], [], []]
