"""The fuzz test of issue 12: no input ends in an internal error, a hang, or an error without a
position (benchmarks/fuzz.py runs the same at length)."""

import itertools
from pathlib import Path

from hypothesis import HealthCheck, given, settings

from . import harness as H

GRAMMAR_EXAMPLES = 60  # hypothesis's from_lark generation is the slow part (about 0.3 s each)
MUTANTS = 1500  # about 10 ms each


@settings(max_examples=GRAMMAR_EXAMPLES, deadline=None, database=None,
          suppress_health_check=list(HealthCheck))
@given(text=H.grammar_strategy())
def test_grammar_drawn_specs(text):
    with H.temp_folder() as d:
        outcome, detail = H.run_one(text, Path(d))
    assert outcome in ("ok", "input"), f"{outcome}: {detail}\n{text!r}"


def test_corpus_mutants():
    tally = H.Tally()
    with H.temp_folder() as d:
        folder = Path(d)
        for text in itertools.islice(H.mutants(12), MUTANTS):
            tally.add(*H.run_one(text, folder), text)
        for text in itertools.islice(H.mutants(13, whole=True), MUTANTS // 30):
            tally.add(*H.run_one(text, folder), text)
    assert tally.bad == 0, tally.failures[:3]
    assert tally.counts["ok"] > 0 and tally.counts["input"] > 0  # both kinds were reached


def test_the_harness_sees_internal_errors(monkeypatch):
    import fsmlang.check as check

    def broken(*a, **k):
        raise ZeroDivisionError("boom")
    monkeypatch.setattr(check, "check_file", broken)
    with H.temp_folder() as d:
        assert H.run_one("P = (a -> P).\n", Path(d)) == ("internal", "ZeroDivisionError: boom")


def test_the_harness_sees_hangs(monkeypatch):
    import fsmlang.check as check

    def spin(*a, **k):
        while True:
            sum(range(1000))
    monkeypatch.setattr(check, "check_file", spin)
    monkeypatch.setattr(H, "ALARM_SECONDS", 0.2)
    with H.temp_folder() as d:
        outcome, _ = H.run_one("P = (a -> P).\n", Path(d))
    assert outcome == "hang"
