"""Label sets whose parts multiply (found by fuzzing: `{a,b}.{a,b}. ...` thirty times over, or
`{x,y}::` forty times over, ran out of memory or never ended): every place that keeps all the actions
of a label at once, and every operator that copies transitions, stops with a positioned message."""

import pytest

from fsmlang.model import ops
from fsmlang.semantics import scope

CAP = 1000  # the caps, lowered so that each case is quick; one case below runs at the real cap
TWELVE = ".".join(["{a,b}"] * 12)  # 4,096 actions


@pytest.fixture
def low_caps(monkeypatch):
    monkeypatch.setattr(scope, "MAX_SET_ACTIONS", CAP)
    monkeypatch.setattr(ops, "MAX_REMAPPED", CAP)


@pytest.mark.parametrize("spec, where, message", [
    (f"set S = {{{TWELVE}}}\nP = (a -> P).\n", "1:11", "this label denotes more than 1,000 actions "
     "(its sets and ranges multiply them)"),
    ("range R = 0..99\nset S = {a[R], b[R][R]}\nP = (a -> P).\n", "2:16",
     "this label denotes more than 1,000 actions (its sets and ranges multiply them)"),
    ("range R = 0..599\nset S = {a[R], b[R]}\nP = (a -> P).\n", "2:16", "this set has more than "
     "1,000 actions"),
    (f"P = (a -> P) + {{{TWELVE}}}.\n", "1:18", "this label denotes more than 1,000 actions"),
    (f"P = (a -> P)/{{{TWELVE}/a}}.\n", "1:16", "this label denotes more than 1,000 actions"),
    ("range R = 0..39\nP = (a -> P)/{x[R]/a[R]}.\n", "2:15", "this relabelling has more than "
     "1,000 pairs"),
    (f"P = (a -> b -> P).\nfluent F = <{{{TWELVE}}}, b>\nassert A = []F\n", "2:15",
     "this label denotes more than 1,000 actions"),
    (f"P = (a -> P).\n||S = {{{TWELVE}}}:P.\n", "2:9", "this label denotes more than 1,000 actions"),
    ("P = (a -> P).\n||S = " + "{x,y}::" * 14 + "P.\n", "2:36",
     "sharing or relabelling would make 1,024 transitions over 1,025 actions, more than 1,000"),
    ("P = (a -> P)/{forall[i:0..9999] {b[i]/a}}.\n", "1:22", "this forall gives more than 1,000 "
     "relabellings"),
    ("P = (a -> P)/{forall[i:0..99] {x[i][0..99]/a}}.\n", "1:22", "this relabelling has more than "
     "1,000 pairs"),
    ("P = (a -> b -> P).\nprogress G[i:0..9999] = {a}\n", "2:1", "this progress header gives more "
     "than 1,000 instances"),
    ("P(N=1) = (a[N] -> P).\n||S = forall[i:0..10000000] P(i).\n", "2:14", "this composition has "
     "more than 100,000 parts"),
    ("range R = 0..99\nfluent F[i:R][j:R] = <a[i], b[j]>\nassert A = []F[0][0]\n"
     "P = (a[0] -> b[0] -> P).\n", "2:10",
     "this label denotes more than 1,000 actions"),
])
def test_multiplying_labels_stop_with_a_positioned_message(cli, tmp_path, low_caps, spec, where,
                                                           message):
    f = tmp_path / "m.fsp"
    f.write_text(spec)
    code, out, err = cli("check", f)
    assert code == 2, out + err
    assert f"{f}:{where}: error: " in out and message in out, out


def test_at_the_real_cap(cli, tmp_path):
    f = tmp_path / "m.fsp"
    f.write_text("range R = 0..100000\nset S = {a[R][R]}\nP = (a -> P).\n")
    code, out, _ = cli("check", f)
    assert code == 2
    assert f"{f}:2:10: error: this label denotes more than 1,000,000 actions (its sets and ranges " \
           "multiply them)" in out


def test_below_the_caps_nothing_changes(cli, tmp_path, low_caps):
    f = tmp_path / "ok.fsp"
    f.write_text("set S = {" + ".".join(["{a,b}"] * 7) + "}\nP = (a -> P) + S.\n"
                 "||Q = {x,y}::{u,v}::P.\n")
    code, out, _ = cli("check", f)
    assert code == 1 and "error:" not in out, out  # (the 512 added actions never happen: progress)
    assert "Q (composite): 1 state, 4 transitions" in out


def test_renaming_a_large_machine_one_to_one_is_not_refused(cli, tmp_path, low_caps):
    f = tmp_path / "big.fsp"
    f.write_text("P = (a[i:0..1999] -> P).\n||S = x:P/{b/a}.\n")
    code, out, _ = cli("check", f)
    assert code == 0, out
    assert "S (composite): 1 state, 2000 transitions" in out


def test_a_process_whose_action_names_multiply_stops_at_the_character_cap(cli, tmp_path,
                                                                          monkeypatch):
    # 2^12 actions of 23 characters each: past a 50,000-character cap long before the
    # transitions budget (a label of 1,000 such sets took 30 s and 4 GiB to reach the memory error)
    monkeypatch.setattr(scope, "MAX_SET_CHARACTERS", 50_000)
    f = tmp_path / "m.fsp"
    f.write_text(f"P = ({TWELVE} -> P).\n")
    code, out, err = cli("check", f)
    assert code == 2, out + err
    assert (f"{f}:1:7: error: the actions of this process are more than 50,000 characters long "
            "in all (its labels' sets and ranges multiply them)") in out, out
    assert "hint: use fewer or smaller sets and ranges in one label" in out
