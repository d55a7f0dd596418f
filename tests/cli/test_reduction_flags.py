"""`check --ignore progress` and `--reduction none|por` through the command line."""

from fsmlang.cli import main

DINERS = """PHIL = (sitdown->right.get->left.get->eat->left.put->right.put->arise->PHIL).
FORK = (get->put->FORK).
||DINERS(N=3) = forall [i:0..N-1] (phil[i]:PHIL || {phil[i].left, phil[((i-1)+N)%N].right}::FORK).
"""


def test_progress_left_out_uses_the_reduction_and_says_so(tmp_path, capsys):
    spec = tmp_path / "diners.lts"
    spec.write_text(DINERS)
    assert main(["check", str(spec), "--ignore", "progress"]) == 1
    out = capsys.readouterr().out
    assert "note: DINERS: deadlock and safety checked with partial-order reduction" in out
    assert "Trace to DEADLOCK:" in out and "Progress violation" not in out
    assert main(["check", str(spec), "--ignore", "progress", "--reduction", "none"]) == 1
    out = capsys.readouterr().out
    assert "DINERS (composite): 214 states, 564 transitions" in out and "partial-order" not in out
    assert main(["check", str(spec)]) == 1  # the default keeps progress and LTSA's full counts
    out = capsys.readouterr().out
    assert "214 states" in out and "Progress violation" in out


def test_an_unknown_rule_to_ignore_is_a_usage_error(tmp_path, capsys):
    spec = tmp_path / "diners.lts"
    spec.write_text(DINERS)
    assert main(["check", str(spec), "--ignore", "progres"]) == 2
    assert "--ignore: unknown rule 'progres'; did you mean 'progress'?" in capsys.readouterr().err
