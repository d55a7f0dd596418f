"""Hand-made results and automata for the report tests (they do not need the parser)."""

from __future__ import annotations

import pytest

from fsmlang.analysis.findings import FileResult, Finding, TargetResult
from fsmlang.diagnostics import Diagnostic, Span
from fsmlang.model.lts import lts_from_labelled
from tests.corpus import PAPER_HOM_FOR

HOM_FOR_SOURCE = PAPER_HOM_FOR

BROKEN_SOURCE = """\
STUCK = (on -> WANDER),
WANDER = (red_visible -> STOP).
property SAFE = (on -> off -> SAFE).
"""


@pytest.fixture
def hom_for_lts():
    """HOM_FOR as LTSA numbers it: 0 OFF, 1 WANDER, 2 ACQUIRE_BLUE, 3 DELIVER_BLUE, 4 ACQUIRE_RED, ..."""
    names = ["OFF", "WANDER", "ACQUIRE_BLUE", "DELIVER_BLUE", "ACQUIRE_RED", "DELIVER_RED"]
    labelled = [(0, "on", 1), (1, "red_visible", 4), (1, "blue_visible", 2), (1, "off", 0),
                (4, "red_in_gripper", 5), (4, "not_red_visible", 1), (5, "close_to_red_bin", 1),
                (2, "blue_in_gripper", 3), (2, "not_blue_visible", 1),
                (3, "close_to_blue_bin", 1)]
    return lts_from_labelled("HOM_FOR", names, labelled)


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
    d = Diagnostic("note", "symbolic", "TEAM: checked with BDDs (deadlock and safety); progress and "
                   "LTL need the explicit engine", Span(1, 3, 1, 7, path))
    t = TargetResult("TEAM", "composite", 36, 120, (), Span(1, 3, 1, 7, path))
    return FileResult(path, "||TEAM = (A || B).\n", (d,), (t,))
