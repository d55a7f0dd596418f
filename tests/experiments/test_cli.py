"""`fsmlang sweep` end to end on Dask: a local cluster, a separately started scheduler, bad input."""

import csv
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from fsmlang.cli import main

pytest.importorskip("distributed", reason="dask.distributed is not installed")

ROOT = Path(__file__).resolve().parents[2]
HOM = str(ROOT / "specs" / "hom_for.fsp")
SWEEP = ["sweep", "foraging", "--spec", HOM, "--robots", "2,4", "--seeds", "2", "--steps", "800"]
WAIT = 30.0  # [s] the most any start-up or shut-down in these tests may take


def test_sweep_on_a_local_cluster_writes_rows_plot_and_resumes(tmp_path, capsys):
    out = tmp_path / "out"
    assert main([*SWEEP, "--out", str(out)]) == 0
    with open(out / "results.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 4
    assert {"robots", "seed", "delivered", "social_entropy"} <= set(rows[0])
    assert [(r["robots"], r["seed"]) for r in rows] == [("2", "0"), ("2", "1"), ("4", "0"),
                                                        ("4", "1")]
    assert all(int(r["delivered"]) == int(r["delivered_red"]) + int(r["delivered_blue"])
               for r in rows)
    assert list(out.glob("*.png")) == [out / "delivered_vs_robots.png"]
    first = (out / "results.csv").read_bytes()
    text = capsys.readouterr().out
    assert "4 run now, 0 already" in text and "| hom_for | 2 | 2 |" in text
    assert main([*SWEEP, "--out", str(out)]) == 0
    assert "0 run now, 4 already" in capsys.readouterr().out
    assert (out / "results.csv").read_bytes() == first


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=10)


@pytest.fixture
def dask_scheduler():
    """A `dask scheduler` and one `dask worker` on 127.0.0.1 in subprocesses; yields the address."""
    from distributed import Client

    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "DASK_DISTRIBUTED__LOGGING__DISTRIBUTED": "error"}
    cli = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    procs = [subprocess.Popen([*cli, "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)]
    try:
        procs.append(subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
             "--nworkers", "1", "--no-dashboard", "--no-nanny"], env=env,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        with Client(address, timeout=WAIT) as client:
            client.wait_for_workers(1, timeout=WAIT)
        yield address
    finally:
        for p in reversed(procs):
            _stop(p)


def test_sweep_on_a_separately_started_scheduler(tmp_path, dask_scheduler, capsys):
    local = tmp_path / "local"
    remote = tmp_path / "remote"
    started = time.monotonic()
    assert main([*SWEEP, "--scheduler", dask_scheduler, "--out", str(remote)]) == 0
    assert time.monotonic() - started < WAIT
    assert "4 run now" in capsys.readouterr().out
    # the same rows as in this process: a run depends only on its seed
    assert main([*SWEEP, "--workers", "0", "--out", str(local)]) == 0
    assert (remote / "results.csv").read_bytes() == (local / "results.csv").read_bytes()


@pytest.mark.parametrize("argv, message", [
    (["sweep", "fooraging", "--out", "{out}"], "unknown task 'fooraging'"),
    (["sweep", "foraging", "--robots", "2,four", "--out", "{out}"], "'four' is not an integer"),
    (["sweep", "foraging", "--spec", str(ROOT / "specs" / "formation.fsp"), "--out", "{out}"],
     "does not match the foraging task"),
    (["sweep", "foraging", "--robots", "2", "--steps", "5", "--scheduler", "tcp://127.0.0.1:{port}",
      "--connect-timeout", "1", "--out", "{out}"], "cannot reach the Dask scheduler"),
    (["sweep", "foraging", "--workers", "0", "--scheduler", "tcp://127.0.0.1:1", "--out", "{out}"],
     "exclude each other"),
    (["sweep", "foraging", "--connect-timeout", "soon", "--out", "{out}"], "--connect-timeout"),
    (["sweep", "foraging", "--workers", "-1", "--out", "{out}"], "--workers must be"),
])
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, argv, message):
    out = tmp_path / "out"
    argv = [a.format(out=out, port=_free_port()) for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1, err
    assert err.startswith("fsmlang sweep: error:")


def test_the_specialised_specs_pass_fsmlang_check(capsys):
    specs = [str(ROOT / "specs" / f"spec_for_{c}.fsp") for c in ("red", "blue")]
    assert main(["check", *specs]) == 0
    assert "No deadlocks/errors" in capsys.readouterr().out
