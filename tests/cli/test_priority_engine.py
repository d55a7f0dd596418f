"""Priority composites asked of the BDD engine are checked by the explicit one, and a note says so."""

from __future__ import annotations

from fsmlang.cli import main

SPEC = ("P = (a -> b -> P | c -> STOP).\nQ = (a -> Q | c -> Q).\n"
        "||S = (P || Q) << {a}.\n||T = (P || Q) >> {c}.\n")


def _check(tmp_path, monkeypatch, capsys, *args: str) -> tuple[int, str, str]:
    (tmp_path / "p.fsp").write_text(SPEC, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    code = main(["check", *args, "p.fsp"])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_symbolic_engine_on_priority_says_which_engine_answered(tmp_path, monkeypatch, capsys):
    code, out, err = _check(tmp_path, monkeypatch, capsys, "--engine", "symbolic")
    text = out + err
    assert ("p.fsp:3:3: note: S: checked with the explicit engine: the BDD engine does not read "
            "priority ('<<', '>>')\n    ||S = (P || Q) << {a}.\n      ^") in text
    assert "p.fsp:4:3: note: T: checked with the explicit engine" in text
    assert code == 1


def test_verdicts_are_the_explicit_engines_and_no_note_without_the_request(tmp_path, monkeypatch,
                                                                            capsys):
    code, out, _ = _check(tmp_path, monkeypatch, capsys, "--engine", "symbolic")
    code_explicit, out_explicit, err_explicit = _check(tmp_path, monkeypatch, capsys)
    assert "note:" not in out_explicit + err_explicit
    lines = out.splitlines()
    notes = [i for i, line in enumerate(lines) if ": note: " in line]
    kept = [line for i, line in enumerate(lines) if not any(0 <= i - n <= 2 for n in notes)]
    assert code == code_explicit == 1
    assert kept[:-1] == out_explicit.splitlines()[:-1]  # the same findings; the summary counts notes
    assert "Progress violation for actions:" in out_explicit
