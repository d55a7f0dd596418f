"""The pytest plugin: FSP files become tests, one per target; failures show findings and traces."""

from __future__ import annotations

import importlib.metadata
import importlib.util

import pytest

from tests.corpus import PAPER_HOM_FOR

pytest_plugins = ["pytester"]

CLEAN = PAPER_HOM_FOR

VIOLATING = """\
STUCK = (on -> WANDER),
WANDER = (red_visible -> STOP).
"""

# A stand-in for fsmlang.check_paths with the lead's signature, so the plugin is tested on its own:
# a process whose text reaches STOP deadlocks after `on, red_visible`; `???` is a syntax error.
FAKE_CHECK = '''
import fsmlang
from fsmlang.analysis.findings import FileResult, Finding, TargetResult
from fsmlang.diagnostics import Diagnostic, Span

def fake_check_paths(paths, *, target=None, strict=False, max_states=None):
    out = []
    for p in paths:
        src = open(p).read()
        if "???" in src:
            d = Diagnostic("error", "syntax", "unexpected '?'", Span(1, src.index("?") + 1, 1, 5, p))
            out.append(FileResult(p, src, (d,), ()))
            continue
        name = src.split("=")[0].strip()
        findings = ()
        if "STOP" in src:
            findings = (Finding("deadlock", "error", "deadlock in state STOP",
                                ("on", "red_visible"), state="STOP", span=Span(2, 11, 2, 31, p)),)
        out.append(FileResult(p, src, (), (TargetResult(name, "process", 3, 2, findings,
                                                        Span(1, 1, 1, 6, p)),)))
    return out

_saved = {}

def pytest_configure(config):
    _saved["check_paths"] = getattr(fsmlang, "check_paths", None)
    fsmlang.check_paths = fake_check_paths

def pytest_unconfigure(config):
    if _saved["check_paths"] is None:
        del fsmlang.check_paths
    else:
        fsmlang.check_paths = _saved["check_paths"]
'''


def _plugin_args() -> list[str]:
    """`-p fsmlang.pytest_plugin` unless the installed entry point already loads it."""
    eps = importlib.metadata.entry_points(group="pytest11")
    return [] if any(ep.name == "fsmlang" for ep in eps) else ["-p", "fsmlang.pytest_plugin"]


@pytest.fixture
def specs(pytester):
    pytester.makefile(".fsp", clean=CLEAN, broken=VIOLATING)
    pytester.makeconftest(FAKE_CHECK)
    return pytester


def test_one_failed_one_passed_with_trace(specs):
    result = specs.runpytest(*_plugin_args(), "--fsmlang", "-p", "no:cacheprovider")
    result.assert_outcomes(passed=1, failed=1)
    result.stdout.fnmatch_lines([
        "*broken.fsp:2:11: error: deadlock: deadlock in state STOP*",
        "*Trace to DEADLOCK:*",
        "*on",
        "*red_visible",
    ])
    assert result.ret == 1


def test_items_are_named_after_targets(specs):
    result = specs.runpytest(*_plugin_args(), "--fsmlang", "--collect-only", "-q")
    result.stdout.fnmatch_lines(["broken.fsp::STUCK", "clean.fsp::HOM_FOR"])


def test_off_unless_asked_for(specs):
    """A project with fsmlang installed but no opt-in collects no spec, even a broken one."""
    result = specs.runpytest(*_plugin_args())
    result.assert_outcomes()
    assert result.ret == pytest.ExitCode.NO_TESTS_COLLECTED


def test_no_fsmlang_wins_over_the_ini(specs):
    specs.makeini("[pytest]\nfsmlang_paths = .\n")
    specs.runpytest(*_plugin_args(), "--no-fsmlang").assert_outcomes()
    specs.runpytest(*_plugin_args(), "--fsmlang", "--no-fsmlang").assert_outcomes()


def test_fsmlang_paths_opts_in_for_those_folders_only(specs):
    specs.mkdir("specs")
    (specs.path / "specs" / "inside.fsp").write_text(CLEAN)
    specs.makeini("[pytest]\nfsmlang_paths = specs\n")
    result = specs.runpytest(*_plugin_args(), "--collect-only", "-q")
    result.stdout.fnmatch_lines(["specs/inside.fsp::HOM_FOR"])
    assert "broken.fsp" not in result.stdout.str()
    specs.makepyprojecttoml('[tool.pytest.ini_options]\nfsmlang_paths = ["broken.fsp"]\n')
    (specs.path / "tox.ini").unlink()
    specs.runpytest(*_plugin_args()).assert_outcomes(failed=1)


def test_patterns_choose_files(specs):
    specs.makeini("[pytest]\nfsmlang_patterns = clean.*\n")
    specs.runpytest(*_plugin_args(), "--fsmlang").assert_outcomes(passed=1)


def test_file_that_does_not_compile_fails_with_caret(specs):
    specs.makefile(".lts", typo="P = ??? STOP.\n")
    result = specs.runpytest(*_plugin_args(), "--fsmlang", "typo.lts")
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(["*typo.lts:1:5: error: unexpected '?'*", "*^*"])


def test_real_checker_one_failed_one_passed(pytester):
    pytester.makefile(".fsp", clean=CLEAN, broken=VIOLATING)
    result = pytester.runpytest(*_plugin_args(), "--fsmlang")
    result.assert_outcomes(passed=1, failed=1)
    result.stdout.fnmatch_lines(["*Trace to DEADLOCK:*"])


def test_real_checker_reads_tool_fsmlang_and_fails_clearly_on_a_bad_one(pytester):
    pytester.makefile(".fsp", broken=VIOLATING)
    pytester.makepyprojecttoml('[tool.fsmlang]\nignore = ["deadlock", "progress"]\n')
    pytester.runpytest(*_plugin_args(), "--fsmlang").assert_outcomes(passed=1)
    pytester.makepyprojecttoml('[tool.fsmlang]\nignore = ["dedlock"]\n')
    result = pytester.runpytest(*_plugin_args(), "--fsmlang")
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(["*broken.fsp: error: *pyproject.toml: [[]tool.fsmlang[]]: ignore: "
                                 "unknown rule 'dedlock'; did you mean 'deadlock'?*"])


def test_findings_of_one_kind_on_one_line_are_counted_not_repeated(pytester):
    many = "P = P[0], P[i:0..40] = (a -> P[i] | a -> P[(i+1)%41] | b -> Q[i]), Q[j:0..40] = (c -> P).\n"
    pytester.makefile(".fsp", many=many)
    pytester.makepyprojecttoml('[tool.fsmlang]\nerror = ["nondeterminism"]\n')
    result = pytester.runpytest(*_plugin_args(), "--fsmlang")
    result.assert_outcomes(failed=1)
    shown = result.stdout.str()
    assert "state P[0] has two transitions" in shown
    assert "state P[1] has two transitions" not in shown  # the 40 others are counted
    result.stdout.fnmatch_lines(["*... and 40 more nondeterminism errors at line 1 (fsmlang check "
                                 "*many.fsp --all lists each)*"])
