"""The text report speaks LTSA's words, marks warnings and ends in one summary line."""

from fsmlang.report import text


def test_clean_target_reports_sizes_and_no_deadlocks(clean):
    out = text.render([clean])
    assert "HOM_FOR (process): 6 states, 10 transitions\n  No deadlocks/errors\n" in out
    assert out.rstrip().splitlines()[-1] == "OK: 1 file, 1 target, 0 errors, 0 warnings"


def test_deadlock_trace_is_one_action_a_line(violating):
    out = text.render([violating])
    assert "  Trace to DEADLOCK: (line 2)\n      on\n      red_visible\n" in out
    assert "No deadlocks/errors" not in out


def test_property_and_progress_use_ltsa_headings(violating):
    out = text.render([violating])
    assert "Trace to property violation in SAFE:" in out
    assert ("  Progress violation: OFF_AGAIN\n  Trace to terminal set of states:\n      on\n"
            "  Cycle in terminal set:\n      red_visible\n"
            "  Actions in terminal set:\n      {red_visible}\n") in out


def test_warnings_are_marked_and_strict_fails_on_them(violating):
    only_warning = violating.targets[0].findings[-1]
    target = violating.targets[0].__class__("W", "process", 1, 0, (only_warning,))
    result = violating.__class__("w.fsp", "", (), (target,))
    assert "warning: unreachable: NEVER is never reached from the start of STUCK" in text.render([result])
    assert text.render([result]).splitlines()[-1].startswith("OK:")
    assert text.render([result], strict=True).splitlines()[-1].startswith("FAILED:")


def test_diagnostics_are_rendered_with_caret_and_hint(bad_syntax):
    out = text.render([bad_syntax])
    assert "specs/typo.fsp:1:7: error: unexpected '->'\n    P = ( -> STOP).\n          ^^\n" in out
    assert "hint: a process definition starts with NAME =" in out
    assert out.splitlines()[-1] == "FAILED: 1 file, 0 targets, 1 error, 0 warnings"
