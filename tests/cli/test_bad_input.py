"""Bad input of every kind: exit 2, `file:line:col` and the cause, never a traceback or a hang."""

from __future__ import annotations

import subprocess
import sys

import pytest

CASES = {
    "syntax.fsp": (b"P = (a -> P)\nQ = (b -> Q).\n",
                   "syntax.fsp:1:13: error: missing '.' at the end of the definition of P"),
    "undefined.fsp": (b"P = (a -> P).\n||S = (P || Q).\n",
                      "undefined.fsp:2:13: error: the process 'Q' is not defined"),
    "const.fsp": (b"P = (a[N] -> P).\n", "const.fsp:1:8: error: 'N' is not defined"),
    "duplicate.fsp": (b"P = (a -> P).\nP = (b -> P).\n",
                      "duplicate.fsp:2:1: error: 'P' is defined twice (first at line 1)"),
    "divzero.fsp": (b"const N = 3/0\nP = (a -> P).\n", "divzero.fsp:1:11: error: division by zero"),
    "unguarded.fsp": (b"P = Q,\nQ = P.\n", "unguarded.fsp:1:1: error: unguarded recursion"),
    "latin1.fsp": ("P = (caf\u00e9 -> P).\n".encode("latin-1"),
                   "latin1.fsp:1:9: error: this file is not UTF-8 text"),
    "binary.fsp": (b"\x7fELF\x00\x00\x01", "binary.fsp:1:5: error: this is not a text file"),
    "empty.fsp": (b"", "empty.fsp:1:1: error: the file has no definitions"),
    "deep.fsp": (b"P = " + b"(" * 3000 + b"a -> P" + b")" * 3000 + b".\n",
                 "deep.fsp:1:205: error: brackets nested more than 200 levels deep"),
    "range.fsp": (b"range R = 0..4\nP = (a[i:R] -> Q[i]),\nQ[i:0..2] = (b -> P).\n||S = (P || Z).\n",
                  "range.fsp:4:13: error: the process 'Z' is not defined"),
}


def fsmlang(*args: str, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "fsmlang.cli", *args], capture_output=True,
                          text=True, timeout=60, cwd=cwd)


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_file_exits_2_with_position(tmp_path, name):
    data, expected = CASES[name]
    (tmp_path / name).write_bytes(data)
    result = fsmlang("check", name, cwd=tmp_path)
    out = result.stdout + result.stderr
    assert result.returncode == 2, out
    assert expected in out
    assert "Traceback" not in out


def test_unknown_target_is_a_usage_error(tmp_path):
    (tmp_path / "p.fsp").write_text("WANDER = (a -> WANDER).\n")
    result = fsmlang("table", "p.fsp", "--target", "WANDR", cwd=tmp_path)
    assert result.returncode == 2
    assert "no process or composite named 'WANDR'; did you mean 'WANDER'?" in result.stderr


def test_missing_file_and_bad_option(tmp_path):
    result = fsmlang("check", "nope.fsp", cwd=tmp_path)
    assert result.returncode == 2 and "no such file or folder" in result.stdout
    assert result.stdout.splitlines()[1].startswith("nope.fsp")
    result = fsmlang("check", "--max-states", "-5", "x.fsp", cwd=tmp_path)
    assert result.returncode == 2 and "must be a positive number" in result.stderr
    result = fsmlang("check", "--format", "yaml", "x.fsp", cwd=tmp_path)
    assert result.returncode == 2 and "invalid choice" in result.stderr


def test_state_explosion_stops_with_a_message(tmp_path):
    spec = ("P = (a -> b -> c -> P).\n||S = forall[i:1..12] p[i]:P.\n")
    (tmp_path / "big.fsp").write_text(spec)
    result = fsmlang("check", "big.fsp", "--max-states", "1000", cwd=tmp_path)
    assert result.returncode == 2, result.stdout + result.stderr
    assert "big.fsp:2:3: error: S: more than 1,000 states (explored" in result.stdout
    assert "Traceback" not in result.stdout + result.stderr


def test_exit_codes_for_violation_and_clean(tmp_path):
    (tmp_path / "ok.fsp").write_text("P = (a -> P).\n")
    (tmp_path / "dead.fsp").write_text("P = (a -> STOP).\n")
    assert fsmlang("check", "ok.fsp", cwd=tmp_path).returncode == 0
    dead = fsmlang("check", "dead.fsp", cwd=tmp_path)
    assert dead.returncode == 1 and "Trace to DEADLOCK:" in dead.stdout and "a" in dead.stdout


def test_unreachable_is_a_warning_that_fails_only_with_strict(tmp_path):
    (tmp_path / "u.fsp").write_text("P = (a -> P),\nQ = (a -> P).\n")
    relaxed = fsmlang("check", "u.fsp", cwd=tmp_path)
    strict = fsmlang("check", "u.fsp", "--strict", cwd=tmp_path)
    assert relaxed.returncode == 0 and "Q is never reached" in relaxed.stdout
    assert strict.returncode == 1


def test_nondeterminism_is_a_warning_that_fails_with_controllers_or_when_raised(tmp_path):
    (tmp_path / "n.fsp").write_text("P = (a -> P | a -> Q),\nQ = (b -> P).\n")
    result = fsmlang("check", "n.fsp", "--format", "json", cwd=tmp_path)
    assert result.returncode == 0
    assert "state P has two transitions on a: to P and to Q" in result.stdout
    assert '"severity": "warning"' in result.stdout
    assert fsmlang("check", "n.fsp", "--controllers", cwd=tmp_path).returncode == 1
    assert fsmlang("check", "n.fsp", "--error", "nondeterminism", cwd=tmp_path).returncode == 1


def test_one_exploding_target_spares_the_others(tmp_path):
    from fsmlang.check import check_file

    (tmp_path / "two.fsp").write_text("P = (a -> b -> P).\n||SMALL = (x:P || y:P).\n"
                                      "||BIG = forall[i:1..12] p[i]:P.\n")
    result = check_file(str(tmp_path / "two.fsp"), max_states=100)
    assert [t.name for t in result.targets] == ["SMALL"]
    (d,) = [d for d in result.diagnostics if d.severity == "error"]
    assert d.message.startswith("BIG: more than 100 states") and d.span.line == 3


def test_lts_export_formats_and_minimisation(tmp_path):
    import json

    spec = tmp_path / "m.fsp"
    spec.write_text("P = (a -> Q | a -> R),\nQ = (b -> P),\nR = (b -> P).\n")
    plain = json.loads(fsmlang("lts", "m.fsp", cwd=tmp_path).stdout)
    strong = json.loads(fsmlang("lts", "m.fsp", "--minimise", "strong", cwd=tmp_path).stdout)
    assert (len(plain["states"]), len(strong["states"])) == (3, 2)
    aut = fsmlang("lts", "m.fsp", "--format", "aut", cwd=tmp_path).stdout.splitlines()
    assert aut[0] == "des (0, 4, 3)" and '(0, "a", 1)' in aut


def test_unreachable_states_of_one_definition_are_one_warning():
    import pathlib
    import tempfile

    from fsmlang.check import check_file

    with tempfile.TemporaryDirectory() as tmp:
        path = pathlib.Path(tmp) / "c.fsp"
        path.write_text("P = (a -> P),\nQ[i:0..4] = (a -> P).\n")
        (t,) = check_file(str(path)).targets
    (f,) = [f for f in t.findings if f.check == "unreachable"]
    assert f.message == "Q[0], Q[1], Q[2] and 2 more are never reached from the start of P"
    assert f.details["states"] == ["Q[0]", "Q[1]", "Q[2]", "Q[3]", "Q[4]"] and f.span.line == 2
