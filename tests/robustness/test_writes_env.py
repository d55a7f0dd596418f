"""Classes 9-12 of issue 12: safe writes, environment failures, simulator parameters, sweep resumption."""

import csv
import errno
import hashlib
import os
import subprocess
import sys
from pathlib import Path

import pytest

from fsmlang.diagnostics import UsageError
from fsmlang.experiments import run_sweep
from fsmlang.experiments.grid import parse_params
from fsmlang.fileio import stale_temporaries, write_atomically

SPECS = Path(__file__).resolve().parents[2] / "specs"
SPEC = "P = (a -> P).\n"


@pytest.mark.parametrize("verb", [["compile", "-o"], ["lts", "-o"], ["check", "-o"],
                                  ["draw", "-o"]])
def test_an_output_naming_the_input_is_refused(cli, tmp_path, verb):
    f = tmp_path / "p.fsp"
    f.write_text(SPEC)
    code, _, err = cli(verb[0], f, verb[1], tmp_path / "." / "p.fsp")
    assert code == 2 and "refusing to overwrite the input" in err and f.read_text() == SPEC


def test_outputs_of_the_wrong_kind_are_exit_2(cli, tmp_path):
    f = tmp_path / "p.fsp"
    f.write_text(SPEC)
    code, _, err = cli("compile", f, "-o", tmp_path)
    assert code == 2 and "is a directory" in err
    afile = tmp_path / "afile"
    afile.write_text("x")
    code, _, err = cli("simulate", "foraging", "--steps", "1", "--out", afile)
    assert code == 2 and "is a file; name a folder" in err
    code, _, err = cli("lts", f, "-o", afile / "x.json")
    assert code == 2 and "is a file, not a folder" in err


def test_sigterm_during_a_write_leaves_no_temporary(tmp_path):
    f = tmp_path / "p.fsp"
    f.write_text(SPEC)
    out = tmp_path / "out.json"
    code = ("import os, signal, sys\n"
            "os.fsync = lambda fd: os.kill(os.getpid(), signal.SIGTERM)\n"
            "from fsmlang.cli import main\n"
            f"sys.exit(main(['lts', {str(f)!r}, '-o', {str(out)!r}]))\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 128 + 15, proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.fsp"]


def test_a_stale_temporary_is_recognised_and_removed(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()
    stale = tmp_path / f".out.txt.fsmlang-{dead}.tmp"
    stale.write_text("half")
    live = tmp_path / f".out.txt.fsmlang-{os.getpid()}.tmp"
    assert stale_temporaries(tmp_path) == [stale]
    write_atomically(tmp_path / "out.txt", "whole")
    assert not stale.exists() and not live.exists() and (tmp_path / "out.txt").read_text() == "whole"


@pytest.mark.parametrize("exc, words", [
    (MemoryError(), "environment failure: out of memory"),
    (OSError(errno.ENOSPC, "No space left on device", "out.json"),
     "environment failure: No space left on device (out.json)"),
])
def test_environment_failures_exit_4(cli, tmp_path, monkeypatch, exc, words):
    import fsmlang.commands.table as table

    def boom(args):
        raise exc
    monkeypatch.setattr(table, "run", boom)
    f = tmp_path / "p.fsp"
    f.write_text(SPEC)
    code, _, err = cli("table", f)
    assert code == 4 and words in err and "bug" not in err


def test_exit_code_4_is_documented(cli):
    from fsmlang import cli as C

    assert "4 the environment failed" in C.build_parser().epilog and "4 the environment" in C.__doc__
    docs = (Path(__file__).resolve().parents[2] / "docs" / "cli.md").read_text()
    assert "| 4 |" in docs


@pytest.mark.parametrize("text, words", [
    ("eta=1e300", "eta must be above 0 and at most 1000 m^2/s^2"),
    ("v_max=inf", "must be a positive finite number"),
    ("radius=nan", "must be a positive finite number"),
    ("rho_0=100", "rho_0 must be above 0 and at most 50 m"),
])
def test_simulator_parameters_are_validated_with_units(text, words):
    with pytest.raises(UsageError) as e:
        parse_params("foraging", [text])
    assert words in str(e.value)


def test_nan_events_make_simulate_exit_non_zero(cli, monkeypatch):
    import fsmlang.sim as sim

    monkeypatch.setattr(sim, "run_simulation", lambda *a, **k: {"nan_events": 3, "delivered": 1})
    code, out, err = cli("simulate", "foraging", "--steps", "1")
    assert code == 1 and "3 motor commands came out NaN" in err


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_sweeps_resume_by_content_not_path(tmp_path, monkeypatch):
    from fsmlang.experiments.cluster import in_process

    spec = tmp_path / "hom.fsp"
    spec.write_bytes((SPECS / "hom_for.fsp").read_bytes())
    out = tmp_path / "out"
    ran = []

    def counting(runs):
        ran.extend(runs)
        return in_process(runs)
    small = {"robots": "2", "seeds": 1, "steps": 20, "executor": counting}
    run_sweep("foraging", out, specs=[str(spec)], **small)
    assert len(ran) == 1
    rows = _rows(out / "results.csv")
    assert rows[0]["spec_sha256"] == hashlib.sha256(spec.read_bytes()).hexdigest()
    assert rows[0]["fsmlang"]
    monkeypatch.chdir(tmp_path)  # the same spec by a relative path: nothing to run, no new row
    again = run_sweep("foraging", out, specs=["hom.fsp"], **small)
    assert len(ran) == 1 and again.resumed == 1 and len(_rows(out / "results.csv")) == 1
    spec.write_text(spec.read_text() + "\n// edited\n")  # new content: run again
    run_sweep("foraging", out, specs=["hom.fsp"], **small)
    assert len(ran) == 2


def test_a_dask_cluster_that_does_not_start_exits_4(cli, tmp_path, monkeypatch):
    import distributed

    def refuse(*a, **k):
        raise RuntimeError("Cluster failed to start: no ports")
    monkeypatch.setattr(distributed, "LocalCluster", refuse)
    code, _, err = cli("sweep", "foraging", "--steps", "1", "--seeds", "1", "--robots", "2",
                       "--out", tmp_path / "out", "--workers", "1")
    assert code == 4 and "environment failure: the local Dask cluster of 1 workers did not start" \
        in err and "bug" not in err
