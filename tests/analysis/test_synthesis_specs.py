"""Synthesis from FSP text: MTSA's controllerSpec and controller definitions, the CLI, the API, the
examples of docs/synthesis.md and specs/forage_synth.fsp, each controller verified by the project's
own checkers on the closed loop and by both engines alike."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import fsmlang
from fsmlang.analysis.ltl import Always, And, Eventually, Implies, check_ltl
from fsmlang.cli import main
from fsmlang.model.compose import parallel
from fsmlang.model.lts import ERROR
from fsmlang.syntax.parser import parse
from fsmlang.syntax.printer import print_spec

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "docs" / "examples" / "synthesis"
REALISABLE = {"bin_supervisor.fsp": ("SUPERVISOR", "safety"),
              "machine_nonblocking.fsp": ("OPERATOR", "nonblocking"),
              "bin_gr1.fsp": ("SCHEDULER", "gr1")}
FORAGE = ROOT / "specs" / "forage_synth.fsp"


def _gr1(goal):
    """[]<> each assumption -> []<> each goal, the GR(1) implication as LTL."""
    def gf(props):
        out = None
        for p in props:
            part = Always(Eventually(p.formula))
            out = part if out is None else And(out, part)
        return out
    return Implies(gf(goal.assumptions), gf(goal.liveness)) if goal.assumptions else gf(goal.liveness)


def _verify(path: Path, name: str, kind: str):
    """Both engines agree; C || ENV keeps every safety property, never deadlocks where liveness or
    nonblocking is asked, and satisfies the GR(1) implication (the project's LTL checker)."""
    from fsmlang.analysis.synthesis.lowering import environment, lower_goal

    prog = fsmlang.load(path).program
    results = [fsmlang.synthesize(path, name, engine) for engine in ("explicit", "symbolic")]
    ex, sy = results
    assert ex.realisable and sy.realisable and ex.kind == kind
    assert (ex.winning_states, ex.controller.state_names, ex.controller.transitions) == \
        (sy.winning_states, sy.controller.state_names, sy.controller.transitions)
    env = environment(prog, prog.controllers[name])
    goal = lower_goal(prog, prog.controllers[name], env)
    closed = parallel([ex.controller, *env, *goal.safety], "CLOSED")
    assert all(d != ERROR for _, _, d in closed.transitions)
    if kind != "safety":
        sources = {s for s, _, _ in closed.transitions}
        assert sources == set(range(closed.n_states)), "the closed loop deadlocks"
    if goal.liveness:
        assert check_ltl(closed, _gr1(goal), goal.fluents, "GR1") is None
    return ex, goal


@pytest.mark.parametrize("file", sorted(REALISABLE))
def test_every_example_controller_holds_on_the_closed_loop(file):
    name, kind = REALISABLE[file]
    _verify(EXAMPLES / file, name, kind)
    # and `fsmlang check` agrees on the file: realisable, CLOSED safe and its LTL assertions hold
    assert main(["check", str(EXAMPLES / file)]) == 0


def test_the_supervisor_is_maximally_permissive():
    ex, goal = _verify(EXAMPLES / "bin_supervisor.fsp", "SUPERVISOR", "safety")
    robots = fsmlang.compile_lts(EXAMPLES / "bin_supervisor.fsp", "ROBOTS")
    free = parallel([robots, *goal.safety], "FREE")
    closed = fsmlang.compile_lts(EXAMPLES / "bin_supervisor.fsp", "CLOSED")
    assert closed.n_states == free.n_states
    assert closed.n_transitions == sum(1 for _, _, d in free.transitions if d != ERROR)


def test_forage_synth_synthesises_hom_for():
    ex, _ = _verify(FORAGE, "FORAGE", "gr1")
    from fsmlang.sim.tasks.foraging import default_lts

    def labelled(lts):
        return {(lts.state_names[s], a, lts.state_names[d]) for s, a, d in lts.iter_labelled()}
    assert labelled(ex.controller) == labelled(default_lts())


def test_forage_synth_delivers_both_colours_with_no_safety_violation(tmp_path):
    from fsmlang.controller import Monitor
    from fsmlang.sim import run_simulation

    metrics = run_simulation("foraging", spec=FORAGE, seed=0, out_dir=tmp_path)
    assert metrics["delivered"]["red"] > 0 and metrics["delivered"]["blue"] > 0
    one_load = fsmlang.compile_lts(FORAGE, "ONE_LOAD")
    monitors: dict[int, Monitor] = {}
    events = [json.loads(line) for line in (tmp_path / "trace.jsonl").read_text().splitlines()]
    assert any(e["action"] == "red_in_gripper" for e in events)
    for e in events:
        m = monitors.setdefault(e["robot"], Monitor(one_load))
        assert m.observe(e["action"]), m.violation


def test_unrealisable_is_exit_1_with_the_counter_strategy_at_the_goal(capsys):
    path = EXAMPLES / "bin_unrealisable.fsp"
    assert main(["synthesize", str(path)]) == 1
    out = capsys.readouterr().out
    assert out.startswith(f"{path}:16:17: error: the controller SCHEDULER is unrealisable")
    assert "and then repeat\n    r.2.work\nforever" in out
    for engine in ("explicit", "symbolic"):
        r = fsmlang.synthesize(path, engine=engine)
        assert not r.realisable and r.counter.cycle == ("r.2.work",)
    assert main(["check", str(path), "-t", "SCHEDULER", "-f", "json"]) == 1
    report = json.loads(capsys.readouterr().out)
    (finding,) = report["files"][0]["targets"][0]["findings"]
    assert finding["check"] == "synthesis" and finding["line"] == 16
    assert finding["trace"] == ["r.1.request", "r.2.request", "r.2.enter"]


def test_an_unrealisable_controller_in_a_composition_is_a_positioned_error(tmp_path):
    text = (EXAMPLES / "bin_unrealisable.fsp").read_text() + "||CLOSED = (SCHEDULER || ROBOTS).\n"
    with pytest.raises(fsmlang.diagnostics.FspSemanticError) as e:
        fsmlang.compile_lts(text, "CLOSED")
    (d,) = e.value.diagnostics
    assert (d.span.line, d.span.column, d.code) == (16, 17, "unrealisable")
    assert "SCHEDULER (GREEDY_BIN) is unrealisable" in d.message and "r.2.work" in d.message


@pytest.mark.parametrize("suffix", [".lts", ".aut", ".json"])
def test_synthesize_writes_the_controller(tmp_path, suffix, capsys):
    out = tmp_path / f"ctrl{suffix}"
    assert main(["synthesize", str(FORAGE), "-o", str(out), "--engine", "symbolic"]) == 0
    ctl = fsmlang.synthesize(FORAGE).controller
    text = out.read_text()
    if suffix == ".lts":  # FSP text that compiles back to the same machine, state names kept
        back = fsmlang.compile_lts(out)
        assert sorted(back.state_names) == sorted(ctl.state_names)
        assert {(back.state_names[s], a, back.state_names[d]) for s, a, d in back.iter_labelled()} \
            == {(ctl.state_names[s], a, ctl.state_names[d]) for s, a, d in ctl.iter_labelled()}
    elif suffix == ".aut":
        assert text.startswith(f"des (0, {ctl.n_transitions}, {ctl.n_states})")
    else:
        data = json.loads(text)
        assert (data["name"], data["states"]) == ("FORAGE", list(ctl.state_names))
        assert len(data["transitions"]) == ctl.n_transitions


def test_compile_accepts_a_synthesised_controller(tmp_path):
    out = tmp_path / "forage.py"
    assert main(["compile", str(FORAGE), "-o", str(out)]) == 0
    assert "ACQUIRE_RED" in out.read_text()


BAD = """M = (start -> finish -> M).
P = (start -> P).
fluent F = <start, finish>
assert T = []F
assert OK = F
controllerSpec G = {
    safety = {P, NOPE}
    liveness = {T, OK, MISSING}
    controllable = {start, jump}
}
controller ||C = (M)~{G}.
"""


def test_bad_goals_are_positioned_errors(tmp_path, capsys):
    path = tmp_path / "bad.fsp"
    path.write_text(BAD)
    assert main(["synthesize", str(path)]) == 2
    err = capsys.readouterr().err
    expected = [
        "bad.fsp:7:15: error: safety names P, which is not a property (write 'property P = ...')",
        "bad.fsp:7:18: error: the safety property 'NOPE' is not defined",
        "bad.fsp:8:17: error: liveness T of G uses the temporal operator []: MTSA's goals are "
        "propositions over fluents (GR(1) reads each as 'infinitely often')",
        "bad.fsp:8:24: error: liveness 'MISSING' of G is not an assert definition",
        "bad.fsp:9:21: error: controllable action 'jump' of G is not an action of the environment",
    ]
    for line in expected:
        assert line in err
    assert "Traceback" not in err


@pytest.mark.parametrize("text, message", [
    ("M = (a -> M).\ncontroller ||C = (M || Q)~{G}.\n",
     "2:24: error: the process 'Q' is not defined"),
    ("M = (a -> M).\ncontroller ||C = (M)~{H}.\n",
     "2:23: error: the controllerSpec 'H' is not defined"),
    ("M = (a -> M).\ncontrollerSpec G = {\n safety = {}\n safety = {}\n}\n",
     "2:16: error: the controllerSpec G has two 'safety' clauses"),
    ("M = (a -> M).\ncontrollerSpec G = {controllable = {a}}\n",
     "defines no controller"),
])
def test_bad_controller_input_exits_2(tmp_path, capsys, text, message):
    path = tmp_path / "bad.fsp"
    path.write_text(text)
    assert main(["synthesize", str(path)]) == 2
    assert message in capsys.readouterr().err


def test_synthesize_usage_errors(tmp_path, capsys):
    assert main(["synthesize", str(FORAGE), "-t", "NOPE"]) == 2
    assert "no controller named 'NOPE'" in capsys.readouterr().err
    assert main(["synthesize", str(FORAGE), "-o", str(tmp_path / "c.txt")]) == 2
    assert "use .lts, .fsp, .aut or .json" in capsys.readouterr().err
    assert not (tmp_path / "c.txt").exists()


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.fsp")) + [FORAGE], ids=lambda p: p.name)
def test_controller_syntax_round_trips(path):
    spec = parse(path.read_text())
    again = parse(print_spec(spec))
    assert [type(d).__name__ for d in again.definitions] == [type(d).__name__ for d in spec.definitions]
    assert print_spec(again) == print_spec(spec)


def test_heuristic_is_the_same_controller():
    text = FORAGE.read_text().replace("controller ||FORAGE", "heuristic ||FORAGE")
    assert fsmlang.load(text).program.controllers["FORAGE"].heuristic
    lazy, eager = fsmlang.compile_lts(text, "FORAGE"), fsmlang.compile_lts(FORAGE, "FORAGE")
    assert lazy.transitions == eager.transitions
