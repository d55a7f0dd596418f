"""`check --engine symbolic|auto` gives the explicit engine's states and safety verdicts."""

from __future__ import annotations

import pytest

from fsmlang.check import check_file
from tests.corpus import CORPUS, SPECS, needs_corpus

CASES = [
    ("book__chapter6_lts__DiningPhilosophers.lts", "DINERS"),
    ("book__chapter7_lts__Mutex_property.lts", "CHECK"),
    ("book__chapter5_lts__Semaphore.lts", "DEFAULT"),
    ("book__chapter3_lts__thread_demo.lts", "THREAD_DEMO"),
    ("book__chapter13_lts__bufferimpl.lts", "ProdConsSafety"),
]


def _safety(result, target):
    (t,) = [t for t in result.targets if t.name == target]
    return t.states, sorted({f.check for f in t.findings if f.check in ("deadlock", "property")})


@needs_corpus
@pytest.mark.parametrize("file, target", CASES)
def test_symbolic_equals_explicit_on_the_corpus(file, target):
    path = str(CORPUS / file)
    explicit = _safety(check_file(path, target=target), target)
    symbolic = _safety(check_file(path, target=target, engine="symbolic"), target)
    assert symbolic == explicit


def test_symbolic_on_the_team_spec():
    path = str(SPECS / "team_forage.fsp")
    for target, expected in (("SAFE_TEAM", []), ("UNSAFE_TEAM", ["property"])):
        states, checks = _safety(check_file(path, target=target, engine="symbolic"), target)
        assert (states, checks) == (896, expected)
