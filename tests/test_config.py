"""Findings users tune: [tool.fsmlang] / fsmlang.toml, per-file overrides, --select/--ignore/--error/
--warning, and `// fsmlang: ignore[...]` comments; unknown rules are usage errors (exit 2)."""

import json
from pathlib import Path

import pytest

from fsmlang.check import check_paths, exit_code
from fsmlang.cli import main
from fsmlang.config import ConfigFinder, Policy, Selection, inline_suppressions
from fsmlang.diagnostics import UsageError
from fsmlang.rules import RULES

CORPUS = Path(__file__).resolve().parents[2] / "shared" / "corpus"
COIN = "COIN = (toss -> heads -> COIN | toss -> tails -> COIN).\n"
STUCK = "STUCK = (on -> WANDER), WANDER = (red_visible -> STOP).\n"


def _checks(results) -> list[tuple[str, str]]:
    return [(f.check, f.severity) for r in results for t in r.targets for f in t.findings]


def test_the_books_coin_is_ordinary_fsp_a_positioned_warning(capsys):
    rc = main(["check", str(CORPUS / "book__chapter7_lts__Coin.lts")])
    out = capsys.readouterr().out
    assert rc == 0
    assert ("  warning: nondeterminism: state COIN has two transitions on toss: to COIN.toss and to "
            "COIN.toss#2 (line 6)\n") in out
    assert out.endswith("OK: 1 file, 1 target, 0 errors, 1 warning\n")


def test_controllers_and_error_raise_nondeterminism(tmp_path):
    (tmp_path / "coin.fsp").write_text(COIN)
    path = str(tmp_path / "coin.fsp")
    assert _checks(check_paths([path])) == [("nondeterminism", "warning")]
    assert _checks(check_paths([path], controllers=True)) == [("nondeterminism", "error")]
    assert _checks(check_paths([path], error=["nondeterminism"])) == [("nondeterminism", "error")]
    # the user's own choice wins over --controllers' default
    lowered = check_paths([path], controllers=True, warning=["nondeterminism"])
    assert _checks(lowered) == [("nondeterminism", "warning")]


def test_pyproject_tool_fsmlang_ignores_a_finding(tmp_path):
    (tmp_path / "pyproject.toml").write_text('[project]\nname = "x"\n\n[tool.fsmlang]\n'
                                             'ignore = ["nondeterminism"]\n')
    (tmp_path / "specs").mkdir()
    (tmp_path / "specs" / "coin.fsp").write_text(COIN)
    assert _checks(check_paths([str(tmp_path / "specs" / "coin.fsp")])) == []


def test_pyproject_without_the_table_is_passed_over_for_one_further_up(tmp_path):
    (tmp_path / "fsmlang.toml").write_text('error = ["nondeterminism"]\n')
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "pyproject.toml").write_text('[project]\nname = "x"\n')
    (tmp_path / "sub" / "coin.fsp").write_text(COIN)
    assert _checks(check_paths([str(tmp_path / "sub" / "coin.fsp")])) == [("nondeterminism", "error")]


def test_fsmlang_toml_comes_before_pyproject_in_one_folder(tmp_path):
    (tmp_path / "fsmlang.toml").write_text('warning = ["deadlock"]\n')
    (tmp_path / "pyproject.toml").write_text('[tool.fsmlang]\nignore = ["deadlock"]\n')
    (tmp_path / "stuck.fsp").write_text(STUCK)
    assert ("deadlock", "warning") in _checks(check_paths([str(tmp_path / "stuck.fsp")]))


def test_per_file_overrides_apply_in_order_to_matching_files(tmp_path):
    (tmp_path / "pyproject.toml").write_text(
        '[tool.fsmlang]\nignore = ["nondeterminism"]\n\n'
        '[[tool.fsmlang.overrides]]\nfiles = ["controllers/*.fsp"]\nselect = ["ALL"]\n'
        'error = ["nondeterminism"]\n')
    for folder in ("models", "controllers"):
        (tmp_path / folder).mkdir()
        (tmp_path / folder / "coin.fsp").write_text(COIN)
    models, controllers = check_paths([str(tmp_path / "models"), str(tmp_path / "controllers")])
    assert _checks([models]) == [] and _checks([controllers]) == [("nondeterminism", "error")]


def test_command_line_ignore_suppresses_and_comes_after_the_config(tmp_path, capsys):
    (tmp_path / "pyproject.toml").write_text('[tool.fsmlang]\nerror = ["unreachable"]\n')
    (tmp_path / "u.fsp").write_text("P = (a -> P),\nQ = (a -> P).\n")
    assert main(["check", str(tmp_path / "u.fsp")]) == 1
    assert "error: unreachable: Q is never reached" in capsys.readouterr().out
    assert main(["check", str(tmp_path / "u.fsp"), "--ignore", "unreachable"]) == 0
    assert "never reached" not in capsys.readouterr().out
    assert main(["check", str(tmp_path / "u.fsp"), "--warning", "unreachable"]) == 0


def test_select_runs_only_the_rules_named(tmp_path):
    (tmp_path / "s.fsp").write_text(STUCK)
    path = str(tmp_path / "s.fsp")
    assert {c for c, _ in _checks(check_paths([path]))} == {"deadlock", "progress"}
    assert _checks(check_paths([path], select=["deadlock"])) == [("deadlock", "error")]
    assert _checks(check_paths([path], select=["deadlock,progress".split(",")[1]])) == \
        [("progress", "error")]


def test_ignoring_progress_skips_the_search_and_says_so(tmp_path, monkeypatch, capsys):
    import fsmlang.analysis.system as system

    def no_progress(*args, **kwargs):
        raise AssertionError("the progress search ran although its rule is ignored")

    monkeypatch.setattr(system, "progress_findings", no_progress)
    (tmp_path / "s.fsp").write_text(STUCK + "progress ON = {on}\n")
    assert main(["check", str(tmp_path / "s.fsp"), "--ignore", "progress", "-f", "json"]) == 1
    (target,) = json.loads(capsys.readouterr().out)["files"][0]["targets"]
    assert [f["check"] for f in target["findings"]] == ["deadlock"]
    assert target["not_checked"] == ["progress"]
    assert target["properties"] == [{"name": "ON", "kind": "progress", "verdict": "not_checked",
                                     "line": 2, "note": "the rule progress is not selected"}]


def test_ignoring_ltl_skips_the_assertions_and_notes_it(tmp_path, capsys):
    (tmp_path / "a.fsp").write_text("P = (a -> b -> P).\nassert ALWAYS_A = [] a\n")
    assert main(["check", str(tmp_path / "a.fsp"), "--ignore", "ltl"]) == 0
    out = capsys.readouterr().out
    assert "  note: LTL property ALWAYS_A not checked: the rule ltl is not selected (line 2)\n" in out


def test_inline_comment_suppresses_the_finding_on_its_line(tmp_path):
    (tmp_path / "c.fsp").write_text(
        "COIN = (toss -> heads -> COIN | toss -> tails -> COIN). // fsmlang: ignore[nondeterminism]\n"
        "TWO = (a -> TWO | a -> STOP).\n")
    results = check_paths([str(tmp_path / "c.fsp")])
    found = [(t.name, f.check) for t in results[0].targets for f in t.findings]
    assert ("COIN", "nondeterminism") not in found and ("TWO", "nondeterminism") in found


def test_inline_comment_on_the_target_line_suppresses_a_deadlock(tmp_path):
    (tmp_path / "d.fsp").write_text("P = (a -> STOP). // fsmlang: ignore[deadlock, progress]\n")
    results = check_paths([str(tmp_path / "d.fsp")])
    assert _checks(results) == [] and exit_code(results) == 0


def test_inline_comment_names_an_unknown_rule_at_its_place(tmp_path, capsys):
    (tmp_path / "x.fsp").write_text("P = (a -> P). // fsmlang: ignore[nondeterminsm]\n")
    assert main(["check", str(tmp_path / "x.fsp")]) == 2
    out = capsys.readouterr().out
    assert f"{tmp_path / 'x.fsp'}:1:34: error: unknown rule 'nondeterminsm' in a suppression comment" in out
    assert "  hint: did you mean 'nondeterminism'?" in out


def test_inline_suppressions_parse():
    lines, problems = inline_suppressions(
        "A = (a -> A). // fsmlang: ignore\nB = (b -> B). //fsmlang:ignore[ Deadlock , unreachable ]\n"
        "C = (c -> C). // a comment about fsmlang\n", "t.fsp")
    assert lines == {1: None, 2: frozenset({"deadlock", "unreachable"})} and problems == []


@pytest.mark.parametrize("args, message", [
    (["--ignore", "progres"], "fsmlang check: error: command line: --ignore: unknown rule 'progres'; "
                              "did you mean 'progress'? (the rules: docs/rules.md)\n"),
    (["--error", "syntax"], "fsmlang check: error: command line: --error: 'syntax' cannot be tuned: the "
                            "file cannot be checked until it is fixed\n"),
    (["--error", "deadlock", "--warning", "deadlock"],
     "fsmlang check: error: command line: deadlock is both in error and in warning\n"),
])
def test_bad_rule_on_the_command_line_is_a_usage_error(tmp_path, capsys, args, message):
    (tmp_path / "p.fsp").write_text("P = (a -> P).\n")
    assert main(["check", str(tmp_path / "p.fsp"), *args]) == 2
    captured = capsys.readouterr()
    assert captured.err == message and captured.out == ""


@pytest.mark.parametrize("text, message", [
    ('[tool.fsmlang]\nignore = ["dedlock"]\n',
     "[tool.fsmlang]: ignore: unknown rule 'dedlock'; did you mean 'deadlock'?"),
    ('[tool.fsmlang]\nignore = "deadlock"\n', "[tool.fsmlang]: ignore must be a list of rule names"),
    ('[tool.fsmlang]\nignored = ["deadlock"]\n',
     "[tool.fsmlang]: unknown key 'ignored' (known: select, ignore, error, warning)"),
    ('[[tool.fsmlang.overrides]]\nerror = ["deadlock"]\n',
     "[tool.fsmlang]: overrides[0] needs files = [\"glob\", ...]"),
    ('[tool.fsmlang\n', "not valid TOML: "),
    ('[tool.fsmlang]\nignore = ["\xff"]\n', "not valid TOML: not UTF-8 text (byte 0xff at offset 26)"),
    ('[tool]\nfsmlang = 3\n', "[tool.fsmlang] must be a table"),
    ('[tool.fsmlang]\noverrides = {files = "x"}\n', "overrides must be an array of tables"),
])
def test_bad_configuration_is_a_usage_error_naming_the_file(tmp_path, capsys, text, message):
    (tmp_path / "pyproject.toml").write_bytes(text.encode("latin-1"))
    (tmp_path / "p.fsp").write_text("P = (a -> P).\n")
    assert main(["check", str(tmp_path / "p.fsp")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"fsmlang check: error: {tmp_path / 'pyproject.toml'}") and message in err


def test_policy_layers_later_wins_and_untunable_rules_always_run():
    p = Policy().then(Selection.of("a", ignore=["deadlock"], error=["unreachable"]))
    p = p.then(Selection.of("b", select=["deadlock", "unreachable"], warning=["unreachable"]))
    assert p.runs("deadlock") and not p.runs("progress") and p.runs("syntax")
    assert p.severity == {"unreachable": "warning"}


def test_finder_caches_per_folder(tmp_path):
    (tmp_path / "fsmlang.toml").write_text('ignore = ["progress"]\n')
    (tmp_path / "a" / "b").mkdir(parents=True)
    finder = ConfigFinder()
    first = finder.config_for(tmp_path / "a" / "b" / "x.fsp")
    assert first is not None and first.path == tmp_path / "fsmlang.toml"
    assert finder.config_for(tmp_path / "a" / "y.fsp") is first
    with pytest.raises(UsageError):
        Selection.of("t", select=["ALL", "nothing"])


_TUNABLE = sorted(code for code, r in RULES.items() if r.tunable)


@pytest.mark.parametrize("spacing", ["", " ", "  "])
def test_inline_suppressions_read_any_subset_in_any_spelling(spacing):
    from hypothesis import given, settings
    from hypothesis import strategies as st

    @settings(max_examples=40, deadline=None)
    @given(st.lists(st.sampled_from(_TUNABLE), min_size=1, unique=True), st.booleans())
    def round_trip(codes, hyphens):
        names = [c.replace("_", "-") if hyphens else c for c in codes]
        line = f"P = (a -> P).{spacing}//{spacing}fsmlang:{spacing}ignore[{f',{spacing}'.join(names)}]"
        lines, problems = inline_suppressions(line + "\n", "t.fsp")
        assert lines == {1: frozenset(codes)} and problems == []

    round_trip()

