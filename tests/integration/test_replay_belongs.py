"""`animate --trace` replays only a trace of the spec and target it animates, and says where and why
a replay diverges (the spec changed since the check wrote the trace)."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest

from fsmlang import cli
from fsmlang.analysis.animator import Animator
from fsmlang.commands.animate import _Shell
from tests.corpus import PAPER_HOM_FOR

SPECS = Path(__file__).resolve().parents[2] / "specs"
BROKEN = PAPER_HOM_FOR.replace("close_to_red_bin->WANDER", "close_to_red_bin->STOP")


def _animate(monkeypatch, capsys, *args: str, script: str = "replay\nquit\n") -> tuple[int, str, str]:
    monkeypatch.setattr("sys.stdin", io.StringIO(script))
    code = cli.main(["animate", *args])
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture
def deadlock_trace(tmp_path, monkeypatch, capsys) -> Path:
    """hom_for.fsp with the tutorial's deadlock, and the trace file check wrote for it."""
    monkeypatch.chdir(tmp_path)
    Path("hom_for.fsp").write_text(BROKEN)
    assert cli.main(["check", "hom_for.fsp", "--trace-dir", "traces"]) == 1
    capsys.readouterr()
    return tmp_path / "traces" / "hom_for.HOM_FOR.deadlock.json"


def test_the_trace_file_records_its_spec_and_its_digest(deadlock_trace):
    doc = json.loads(deadlock_trace.read_text())
    assert (doc["file"], doc["target"], len(doc["spec_sha256"])) == ("hom_for.fsp", "HOM_FOR", 64)


def test_a_trace_of_another_target_is_refused(deadlock_trace, monkeypatch, capsys):
    code, _, err = _animate(monkeypatch, capsys, str(SPECS / "team_forage.fsp"), "-t", "SAFE_TEAM",
                            "--trace", str(deadlock_trace))
    assert code == cli.EXIT_INPUT
    assert err.strip() == (f"fsmlang animate: error: --trace {deadlock_trace}: a deadlock trace of "
                           "HOM_FOR (in hom_for.fsp), not of SAFE_TEAM; animate hom_for.fsp -t HOM_FOR")


def test_without_t_the_traces_target_is_animated_or_named_as_missing(deadlock_trace, monkeypatch,
                                                                    capsys):
    code, _, err = _animate(monkeypatch, capsys, str(SPECS / "team_forage.fsp"),
                            "--trace", str(deadlock_trace))
    assert code == cli.EXIT_INPUT
    assert "a deadlock trace of HOM_FOR (in hom_for.fsp); " in err
    assert "no process or composite named 'HOM_FOR'" in err
    Path("two.fsp").write_text("Z = (z -> Z).\n" + BROKEN)  # HOM_FOR is not its first target
    code, out, _ = _animate(monkeypatch, capsys, "two.fsp", "--trace", str(deadlock_trace))
    assert code == 0 and out.startswith("Animating HOM_FOR:")


def test_a_trace_of_actions_outside_the_alphabet_is_refused(tmp_path, monkeypatch, capsys):
    trace = tmp_path / "t.json"
    trace.write_text(json.dumps({"schema": "fsmlang.trace/1", "target": None, "check": "deadlock",
                                 "trace": ["on", "fly", "swim"]}))
    code, _, err = _animate(monkeypatch, capsys, str(SPECS / "hom_for.fsp"), "--trace", str(trace))
    assert code == cli.EXIT_INPUT
    assert err.strip().endswith("the trace's actions fly, swim are not in HOM_FOR's alphabet: it is "
                                "not a trace of this HOM_FOR")


def test_a_replay_on_the_fixed_spec_says_it_diverged_at_its_end(deadlock_trace, monkeypatch, capsys):
    Path("hom_for.fsp").write_text(PAPER_HOM_FOR)  # the fix: DELIVER_RED goes back to WANDER
    code, out, _ = _animate(monkeypatch, capsys, "hom_for.fsp", "--trace", str(deadlock_trace))
    assert code == 0
    assert "note: hom_for.fsp has changed since the trace was written; the replay may diverge\n" in out
    assert ("  replay diverged at its end: the trace ended in a deadlock (state STOP); here, in state "
            "WANDER, 3 actions enabled (hom_for.fsp has changed since the trace was written)\n") in out


def test_a_replay_says_the_step_it_diverges_at(deadlock_trace, monkeypatch, capsys):
    Path("hom_for.fsp").write_text(BROKEN.replace("red_in_gripper->DELIVER_RED", "grab->DELIVER_RED"))
    code, _, err = _animate(monkeypatch, capsys, "hom_for.fsp", "--trace", str(deadlock_trace))
    assert code == cli.EXIT_INPUT  # red_in_gripper is no action of the changed spec at all
    assert "the trace's actions red_in_gripper are not in HOM_FOR's alphabet" in err
    Path("hom_for.fsp").write_text(BROKEN.replace("red_visible->ACQUIRE_RED", "red_visible->WANDER"))
    code, out, _ = _animate(monkeypatch, capsys, "hom_for.fsp", "--trace", str(deadlock_trace))
    assert code == 0
    assert ("replay diverged at step 3 of 4: red_in_gripper is not enabled in state WANDER "
            "(hom_for.fsp has changed since the trace was written)\n") in out


def test_the_unchanged_spec_replays_without_a_word_of_divergence(deadlock_trace, monkeypatch, capsys):
    code, out, _ = _animate(monkeypatch, capsys, "hom_for.fsp", "--trace", str(deadlock_trace))
    assert code == 0 and "diverge" not in out and "no action is enabled: DEADLOCK" in out


def test_tab_offers_next_and_replay_only_where_help_lists_them(deadlock_trace, monkeypatch, capsys):
    from fsmlang.commands._target import load_target
    from fsmlang.report.tracefile import read_trace

    lts = load_target(Path("hom_for.fsp")).lts
    plain = _Shell(Animator(lts), io.StringIO(), io.StringIO(), echo=False)
    assert plain.completenames("re") == ["reset"] and plain.completenames("n") == []
    replaying = _Shell(Animator(lts), io.StringIO(), io.StringIO(), echo=False,
                       trace=read_trace(deadlock_trace))
    assert replaying.completenames("re") == ["reset", "replay"]
    for shell in (plain, replaying):
        shell.do_help("")
        shown = shell.stdout.getvalue()
        assert all(w in shown for w in shell.completenames("") if w not in ("on",))


def test_a_misspelt_action_reads_as_sentences():
    from fsmlang.commands._target import load_target

    anim = Animator(load_target(SPECS / "hom_for.fsp").lts)
    assert anim.resolve("red_in_grip") == (
        "'red_in_grip' is not enabled here (not in the alphabet); did you mean 'red_in_gripper'? "
        "It is not enabled here either. Type help for the commands.")
    assert anim.resolve("onn") == ("'onn' is not enabled here (not in the alphabet); did you mean "
                                   "'on'? Type help for the commands.")
    assert anim.resolve("off") == "'off' is not enabled here. Type help for the commands."


def test_a_trace_of_another_file_says_so(deadlock_trace, monkeypatch, capsys):
    Path("copy.fsp").write_text(PAPER_HOM_FOR)
    code, out, _ = _animate(monkeypatch, capsys, "copy.fsp", "--trace", str(deadlock_trace))
    assert code == 0
    assert ("note: the trace was written for hom_for.fsp, whose text differs from copy.fsp; the "
            "replay may diverge\n") in out
    Path("same.fsp").write_text(BROKEN)  # a copy of the very text: nothing to say
    code, out, _ = _animate(monkeypatch, capsys, "same.fsp", "--trace", str(deadlock_trace))
    assert code == 0 and "note:" not in out and "diverge" not in out


def test_draw_refuses_a_trace_of_another_target_too(deadlock_trace, tmp_path, capsys):
    out = tmp_path / "team.svg"
    code = cli.main(["draw", str(SPECS / "team_forage.fsp"), "-t", "SAFE_TEAM", "-o", str(out),
                     "--trace", str(deadlock_trace)])
    assert code == cli.EXIT_INPUT and not out.exists()
    assert "a deadlock trace of HOM_FOR (in hom_for.fsp), not of SAFE_TEAM" in capsys.readouterr().err
