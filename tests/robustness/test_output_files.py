"""Issue 28 §7: every verb's output files follow one rule (fileio), and fmt keeps its files' owners' intent.

The rule: an output's missing folders are made (as `mkdir -p`), but a path that climbs (`..`) out of a
folder that does not exist is refused before any work, leaving nothing behind; a read-only file is
refused with exit 2; a hard-linked file is rewritten in place, so all its names keep sharing it.
"""

import os
import stat
from pathlib import Path

import pytest

from fsmlang.fileio import write_atomically

SPECS = Path(__file__).resolve().parents[2] / "specs"
SPEC = "P = (a -> P).\n"
UGLY = "P=(a->P).\n"  # fmt rewrites it as SPEC
VIOLATING = "P = (a -> STOP).\n"  # check finds a deadlock, so --trace-dir gets a trace file


def _verbs(tmp_path, spec, out):
    """(argv, file the verb writes) for each verb with an output path `out` (a file or a folder)."""
    return {
        "check": (["check", spec, "-o", out / "r.txt"], out / "r.txt"),
        "lts": (["lts", spec, "-o", out / "p.aut"], out / "p.aut"),
        "compile": (["compile", spec, "-o", out / "p.py"], out / "p.py"),
        "draw": (["draw", spec, "-o", out / "p.svg"], out / "p.svg"),
        "synthesize": (["synthesize", SPECS / "forage_synth.fsp", "-o", out / "c.lts",
                        "--engine", "symbolic"], out / "c.lts"),
        "trace-dir": (["check", spec.with_name("v.fsp"), "--trace-dir", out / "traces"], out / "traces"),
        "simulate": (["simulate", "foraging", "--steps", "1", "--robots", "1", "--out", out / "sim"],
                     out / "sim" / "metrics.json"),
        "sweep": (["sweep", "foraging", "--steps", "1", "--seeds", "1", "--robots", "1",
                   "--workers", "0", "--out", out / "sw"], out / "sw"),
    }


VERBS = ["check", "lts", "compile", "draw", "synthesize", "trace-dir", "simulate", "sweep"]


@pytest.mark.parametrize("verb", VERBS)
def test_every_verb_makes_the_missing_folders_of_its_output(cli, tmp_path, verb):
    spec = tmp_path / "p.fsp"
    spec.write_text(SPEC)
    spec.with_name("v.fsp").write_text(VIOLATING)
    argv, written = _verbs(tmp_path, spec, tmp_path / "new" / "deeper")[verb]
    code, _, err = cli(*argv)
    assert code in (0, 1), err
    assert written.exists(), err


@pytest.mark.parametrize("verb", VERBS)
def test_every_verb_refuses_climbing_out_of_a_missing_folder_and_leaves_nothing(cli, tmp_path, verb):
    spec = tmp_path / "p.fsp"
    spec.write_text(SPEC)
    spec.with_name("v.fsp").write_text(VIOLATING)
    before = sorted(p.name for p in tmp_path.iterdir())
    argv, _ = _verbs(tmp_path, spec, tmp_path / "a.lts.X" / "..")[verb]
    code, _, err = cli(*argv)
    assert code == 2, err
    assert "a.lts.X, which does not exist" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # no stray folder


@pytest.mark.parametrize("verb", ["check", "lts", "compile", "draw", "synthesize"])
def test_a_read_only_output_is_refused_with_exit_2(cli, tmp_path, verb):
    spec = tmp_path / "p.fsp"
    spec.write_text(SPEC)
    argv, written = _verbs(tmp_path, spec, tmp_path)[verb]
    written.write_text("keep me\n")
    written.chmod(0o444)
    code, _, err = cli(*argv)
    assert code == 2 and "is read-only" in err, err
    assert written.read_text() == "keep me\n"


def test_fmt_refuses_a_read_only_file_and_goes_on_with_the_others(cli, tmp_path):
    locked, free = tmp_path / "locked.fsp", tmp_path / "free.fsp"
    for f in (locked, free):
        f.write_text(UGLY)
    locked.chmod(0o444)
    code, _, err = cli("fmt", locked, free)
    assert code == 2 and f"{locked}: is read-only" in err
    assert locked.read_text() == UGLY and stat.S_IMODE(locked.stat().st_mode) == 0o444
    assert free.read_text() == SPEC


def test_fmt_rewrites_a_hard_linked_file_in_place(cli, tmp_path):
    f, other = tmp_path / "p.fsp", tmp_path / "same.fsp"
    f.write_text(UGLY + "// " + "x" * 100 + "\n")  # longer and shorter rewrites both keep the inode
    os.link(f, other)
    inode = f.stat().st_ino
    code, _, err = cli("fmt", f)
    assert code == 0, err
    assert f.stat().st_ino == inode and other.stat().st_ino == inode and f.stat().st_nlink == 2
    assert other.read_text() == f.read_text() == SPEC + "// " + "x" * 100 + "\n"


@pytest.mark.parametrize("new", [b"", b"short\n", b"a much longer text than before\n" * 50])
def test_a_hard_linked_output_keeps_its_inode_and_holds_exactly_the_new_bytes(tmp_path, new):
    f, other = tmp_path / "out.txt", tmp_path / "link.txt"
    f.write_bytes(b"old content of some length\n" * 3)
    os.link(f, other)
    write_atomically(f, new)
    assert other.read_bytes() == new and f.stat().st_ino == other.stat().st_ino
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary left
