"""Composite states are named as LTSA names a component's state (its local process with indices,
or its number), in every output; `--long-names` gives the path-like names."""

from __future__ import annotations

import io
import json

from fsmlang.cli import main
from fsmlang.commands._target import load_target
from fsmlang.commands.animate import run_session
from fsmlang.model.naming import component_state_names, is_named_state
from fsmlang.report.dot import lts_to_dot
from fsmlang.report.mermaid import lts_to_mermaid

SPEC = """\
A = (a.go -> a.stop -> A).
B = (b.go -> STOP),
C[i:1..2] = (c[i] -> C[i]).
||AB = (A || B).
"""


def _spec(tmp_path):
    path = tmp_path / "ab.fsp"
    path.write_text(SPEC)
    return path


def test_named_states_keep_their_names_and_the_others_their_numbers():
    for name in ("WANDER", "C[2]", "NODE[a.b][1]", "STOP", "END", "p0", "3"):
        assert is_named_state(name), name
    for name in ("A.a.go", "DELIVER_RED.close_to_red_bin", "C[2].x", "ROBOT_A.a.grab_door.a.pass"):
        assert not is_named_state(name), name


def test_every_output_uses_the_short_names(tmp_path, capsys):
    spec = _spec(tmp_path)
    lts = load_target(spec, "AB").lts
    assert lts.state_names == ("(A,B)", "(A,STOP)", "(1,STOP)", "(1,B)")
    assert load_target(spec, "AB", long_names=True).lts.state_names == \
        ("(A,B)", "(A,STOP)", "(A.a.go,STOP)", "(A.a.go,B)")
    assert 's3 [label="3: (1,B)"];' in lts_to_dot(lts)
    assert 'state "(1,B)" as s3' in lts_to_mermaid(lts)
    assert main(["lts", str(spec), "-t", "AB"]) == 0
    assert json.loads(capsys.readouterr().out)["states"] == list(lts.state_names)
    assert main(["check", str(spec), "-t", "AB", "-f", "json"]) == 1
    targets = json.loads(capsys.readouterr().out)["files"][0]["targets"]
    deadlock = next(t for t in targets if t["name"] == "AB")["findings"][0]
    assert deadlock["state"] == "(A,STOP)" and deadlock["steps"][-1]["state"] == "(A,STOP)"
    out = io.StringIO()
    run_session(lts, io.StringIO("a.go\nquit\n"), out, echo=True)
    assert "-> a.go\nstate 3 (1,B)\n" in out.getvalue()
    assert main(["compile", str(spec), "-t", "AB", "--format", "json", "--allow-unsafe"]) == 0
    assert json.loads(capsys.readouterr().out)["states"] == list(lts.state_names)
    assert main(["compile", str(spec), "-t", "AB", "--format", "json", "--allow-unsafe",
                 "--long-names"]) == 0
    assert "(A.a.go,B)" in json.loads(capsys.readouterr().out)["states"]


def test_a_lone_process_keeps_its_own_names(tmp_path):
    lts = load_target(_spec(tmp_path), "A").lts
    assert lts.state_names == ("A", "A.a.go")
    assert component_state_names(lts) == ("A", "1")
