"""Fixtures of the controller tests."""

from __future__ import annotations

import pytest

from fsmlang.model.lts import LTS

from ._support import hom_for_by_hand


@pytest.fixture
def hom_for() -> LTS:
    """The paper's HOM_FOR, built by hand."""
    return hom_for_by_hand()
