"""The animator replays a scripted session: numbered choices, names, back, trace, reset, quit."""

from __future__ import annotations

import io
import subprocess
import sys
from pathlib import Path

import pytest

import fsmlang
from fsmlang.analysis.animator import Animator
from fsmlang.commands.animate import run_session
from fsmlang.model.lts import lts_from_labelled
from tests.corpus import PAPER_HOM_FOR, hom_for_lts

HOM_FOR = PAPER_HOM_FOR


@pytest.fixture
def hom_for():
    """HOM_FOR as LTSA numbers it (hand-built: no parser)."""
    return hom_for_lts()


def _session(lts, script: str) -> str:
    out = io.StringIO()
    assert run_session(lts, io.StringIO(script), out, echo=True) == 0
    return out.getvalue()


def test_scripted_session_replays(hom_for):
    out = _session(hom_for, "on\nred_visible\nback\ntrace\nquit\n")
    assert out.splitlines()[:4] == [
        "Animating HOM_FOR: 6 states, 10 transitions",
        "commands: a number or an action name, back, trace, reset, help, quit",
        "state 0 OFF",
        "  1 on",
    ]
    assert "> on\n-> on\nstate 1 WANDER\n  1 red_visible\n  2 blue_visible\n  3 off\n" in out
    assert "> red_visible\n-> red_visible\nstate 4 ACQUIRE_RED\n" in out
    assert "> back\nstate 1 WANDER\n" in out
    assert "> trace\ntrace:\n    on\n> quit\n" in out


def test_numbers_reset_and_errors(hom_for):
    assert "> trace\ntrace:\n    (empty)\n" in _session(hom_for, "trace\n")
    out = _session(hom_for, "1\n2\n9\nfly\nblue_visibl\nreset\nback\n")
    assert "-> blue_visible\nstate 2 ACQUIRE_BLUE" in out
    assert "no action numbered 9 here (1..2)" in out
    assert "'fly' is not enabled here (not in the alphabet)" in out
    assert ("'blue_visibl' is not enabled here (not in the alphabet); "
            "did you mean 'not_blue_visible'?") in out
    assert "> reset\nstate 0 OFF\n" in out
    assert "already at the start state" in out  # back after reset
    assert out.endswith("> \n")  # end of input ends the session


def test_deadlock_error_and_nondeterminism_are_shown():
    lts = lts_from_labelled("N", ["S", "A", "B"], [(0, "a", 1), (0, "a", 2), (1, "bad", -1)],
                            end_states=[2])
    out = _session(lts, "a\n1\nbad\nback\nback\n2\n")
    assert "  1 a (-> A)\n  2 a (-> B)" in out
    assert "'a' leads to 2 states here; choose by number: 1, 2" in out
    assert "state -1 ERROR\n  ERROR: a property was violated" in out
    assert "state 2 B\n  no action is enabled: END: terminated" in out


def test_animator_trace_follows_steps(hom_for):
    anim = Animator(hom_for)
    anim.step(1)
    anim.step(anim.resolve("off"))
    assert anim.trace == ["on", "off"] and anim.state == 0


@pytest.mark.skipif(not hasattr(fsmlang, "compile_lts"), reason="fsmlang.compile_lts not built yet")
def test_cli_scripted_from_a_pipe(tmp_path):
    spec = tmp_path / "hom_for.fsp"
    spec.write_text(HOM_FOR)
    proc = subprocess.run([sys.executable, "-m", "fsmlang.cli", "animate", str(spec)],
                          input="on\nred_visible\nback\ntrace\nquit\n", capture_output=True,
                          text=True, timeout=60, check=False, cwd=Path(__file__).resolve().parents[2])
    assert proc.returncode == 0, proc.stderr
    assert "> trace\ntrace:\n    on\n" in proc.stdout
    assert "state 1 WANDER" in proc.stdout


def test_a_trace_is_replayed_step_by_step_and_the_alphabet_marked(hom_for):
    from fsmlang.report.tracefile import Trace

    trace = Trace("HOM_FOR", "deadlock", "Trace to DEADLOCK:", ("on", "blue_visible", "blue_in_gripper"),
                  final_state="DELIVER_BLUE")
    out = io.StringIO()
    script = "next\n\nback\noff\nnext\nreset\nreplay\nquit\n"
    assert run_session(hom_for, io.StringIO(script), out, echo=True, trace=trace) == 0
    text = out.getvalue()
    assert "the deadlock trace of HOM_FOR, 3 steps; replaying a trace: next (or an empty line)" in text
    assert ("state 0 OFF\n  1 on\n  not enabled: red_visible, blue_visible, off, red_in_gripper, "
            "not_red_visible, close_to_red_bin, blue_in_gripper, not_blue_visible, "
            "close_to_blue_bin\n  replay: step 1 of 3 is on (next, or an empty line)\n") in text
    assert "> next\n-> on\nstate 1 WANDER\n" in text
    assert "> \n-> blue_visible\nstate 2 ACQUIRE_BLUE\n" in text  # an empty line is `next`
    assert "> back\nstate 1 WANDER\n" in text and "replay: step 2 of 3 is blue_visible" in text
    assert "> off\n-> off\nstate 0 OFF" in text  # leaving the trace by hand ...
    assert "> next\nnot on the trace here: reset, or back to where it was left\n" in text
    tail = text[text.index("> replay"):]
    assert tail.count("-> ") == 3 and "state 3 DELIVER_BLUE" in tail
    assert "replay: the end of the trace (3 steps; check reported state DELIVER_BLUE)" in tail
    # this made-up "deadlock" ends where an action is enabled: the replay says it diverged
    assert ("  replay diverged at its end: the trace ended in a deadlock (state DELIVER_BLUE); here, "
            "in state DELIVER_BLUE, 1 action enabled\n") in tail
