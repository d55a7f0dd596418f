"""Hand-made results and automata for the report tests (they do not need the parser)."""

from __future__ import annotations

import pytest

from fsmlang.analysis.findings import FileResult, Finding, TargetResult
from fsmlang.diagnostics import Diagnostic, Span
from fsmlang.model.lts import lts_from_labelled
from tests.corpus import PAPER_HOM_FOR
from tests.corpus import hom_for_lts as _hand_built_hom_for

HOM_FOR_SOURCE = PAPER_HOM_FOR

BROKEN_SOURCE = """\
STUCK = (on -> WANDER),
WANDER = (red_visible -> STOP).
property SAFE = (on -> off -> SAFE).
"""


@pytest.fixture
def hom_for_lts():
    """HOM_FOR as LTSA numbers it (hand-built: no parser)."""
    return _hand_built_hom_for()


@pytest.fixture
def odd_lts():
    """Names Mermaid and DOT would misread, an END state and a transition to ERROR."""
    names = ['C[2]', "(a,b)", 'say "hi"; ok', "E"]
    labelled = [(0, "go[1]", 1), (1, "x:y", 2), (2, "done", 3), (1, "bad", -1)]
    return lts_from_labelled("ODD", names, labelled, end_states=[3])


@pytest.fixture
def clean(path: str = "specs/hom_for.fsp") -> FileResult:
    """A file whose only target passes every check."""
    t = TargetResult("HOM_FOR", "process", 6, 10, (), Span(1, 1, 1, 8, path))
    return FileResult(path, HOM_FOR_SOURCE, (), (t,))


@pytest.fixture
def violating(path: str = "specs/broken.fsp") -> FileResult:
    """A file with a deadlock, a property violation, a progress violation and a warning."""
    span = Span(2, 11, 2, 32, path)
    # wording and details keys as fsmlang.analysis (safety.py, progress.py) and fsmlang.check set them
    findings = (
        Finding("deadlock", "error", "Trace to DEADLOCK:", ("on", "red_visible"),
                state="STOP", span=span, details={"deadlock_states": 1}),
        Finding("property", "error", "Trace to property violation in SAFE:", ("on", "on"),
                span=Span(3, 1, 3, 37, path), details={"property": "SAFE"}),
        Finding("progress", "error", "Progress violation: OFF_AGAIN", ("on",), ("red_visible",),
                state="WANDER",
                details={"progress": "OFF_AGAIN", "terminal_set_states": 1,
                         "actions_in_terminal_set": ["red_visible"]}),
        Finding("unreachable", "warning", "NEVER is never reached from the start of STUCK",
                state="NEVER"),
    )
    t = TargetResult("STUCK", "process", 3, 2, findings, Span(1, 1, 1, 6, path))
    return FileResult(path, BROKEN_SOURCE, (), (t,))


@pytest.fixture
def bad_syntax(path: str = "specs/typo.fsp") -> FileResult:
    """A file that does not parse."""
    d = Diagnostic("error", "syntax", "unexpected '->'", Span(1, 7, 1, 9, path),
                   hint="a process definition starts with NAME =")
    return FileResult(path, "P = ( -> STOP).\n", (d,), ())


@pytest.fixture
def noted(path: str = "specs/team.fsp") -> FileResult:
    """A file checked by the symbolic engine: a note diagnostic, and a clean composite."""
    d = Diagnostic("note", "symbolic", "TEAM: checked with BDDs (deadlock, safety and progress); LTL "
                   "needs the explicit engine", Span(1, 3, 1, 7, path))
    t = TargetResult("TEAM", "composite", 36, 120, (), Span(1, 3, 1, 7, path))
    return FileResult(path, "||TEAM = (A || B).\n", (d,), (t,))
