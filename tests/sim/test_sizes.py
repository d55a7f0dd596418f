"""Simulations have a memory budget: `simulate` and `sweep` estimate what a run needs before anything
is allocated and refuse past `--max-memory` (the default is check's) with exit 2 naming the option
and the estimate; a sweep's grid, a run's steps, an animation's frames and the obstacles that can
fit are bounded with a clear message too (fsmlang.sim.sizes). Each refusal comes before the work,
so these tests are quick: they would run out of memory or time if it did not."""

from __future__ import annotations

import pytest

from fsmlang.cli import main
from fsmlang.limits import Limits, resident, within
from fsmlang.sim.sizes import MAX_RUNS, run_bytes

ROOM = 2 ** 30  # [bytes] the budget the tests give a run, on top of what this process holds already


def _budget() -> str:
    """--max-memory's value: ROOM more than this process (the test runner) holds now."""
    return str(resident() + ROOM)


def _err(capsys) -> str:
    out = capsys.readouterr()
    return out.err + out.out


@pytest.mark.parametrize("args, message", [
    (["foraging", "--robots", "100000000", "--steps", "10"],
     "simulate foraging: 100,000,000 robots need about 429.2 GiB of memory, past the memory budget "
     "of "),
    (["formation", "--robots", "100000", "--steps", "1"],
     "simulate formation: 100,000 robots need about 372.7 GiB of memory, past the memory budget of "),
    (["foraging", "--robots", "1000000", "--param", "attractors_per_colour_per_robot=1000",
      "--steps", "1"],
     "simulate foraging: 1,000,000 robots need about 240.3 GiB of memory"),
    (["foraging", "--robots", "2000", "--param", "obstacles=10000", "--steps", "1"],
     "obstacles=10,000: at most 44 obstacles fit in the foraging arena (each keeps 44.9 m clear"),
])
def test_simulate_refuses_a_run_past_the_memory_budget(tmp_path, monkeypatch, capsys, args, message):
    monkeypatch.chdir(tmp_path)
    assert main(["simulate", *args, "--max-memory", _budget()]) == 2
    err = _err(capsys)
    assert message in err, err
    if "memory" in message:
        assert "--max-memory" in err and "robots (about " in err


def test_the_default_budget_is_checks(tmp_path, monkeypatch, capsys):
    from fsmlang.fileio import size_text
    from fsmlang.limits import default_max_memory

    monkeypatch.chdir(tmp_path)
    assert main(["simulate", "foraging", "--robots", "100000000", "--steps", "10"]) == 2
    assert f"past the memory budget of {size_text(default_max_memory())} (" in _err(capsys)


@pytest.mark.parametrize("args, message", [
    (["--robots", "100000000"], "sweep foraging: 100,000,000 robots need about 429.2 GiB of memory"),
    (["--seeds", "1000000000"],
     f"sweep foraging: the grid has 1,000,000,000 runs, more than the {MAX_RUNS:,} one sweep may hold"),
    (["--seeds", "600000", "--robots", "2,4"], "sweep foraging: the grid has 1,200,000 runs"),
    (["--steps", "1000000000"], "--steps 1,000,000,000 is too many: a run takes at most"),
])
def test_sweep_refuses_a_grid_past_its_bounds(tmp_path, monkeypatch, capsys, args, message):
    monkeypatch.chdir(tmp_path)
    code = main(["sweep", "foraging", *args, "--workers", "0", "--out", "out",
                 "--max-memory", _budget()])
    assert code == 2
    assert message in _err(capsys)
    assert not (tmp_path / "out").exists()  # refused before anything was written


def test_a_sweep_counts_its_workers_runs_side_by_side(tmp_path, monkeypatch, capsys):
    import os

    monkeypatch.chdir(tmp_path)
    # one fits, two do not
    robots = ROOM // run_bytes("foraging", 1, {"attractors_per_colour_per_robot": 10.0}) * 3 // 4
    code = main(["sweep", "foraging", "--robots", str(robots), "--workers", "2", "--out", "out",
                 "--max-memory", _budget()])
    if (os.cpu_count() or 1) >= 2:
        assert code == 2
        assert "(2 runs at once, one per worker)" in _err(capsys)


@pytest.mark.parametrize("args, message", [
    (["--steps", "1000000000"], "--steps 1,000,000,000 is too many: a run takes at most 100,000,000"),
    (["--steps", "10", "--fps", "1e9", "--render", "x.gif"],
     "--fps 1e+09 for 1 s is 1,000,000,000 frames, more than the 100,000 an animation may hold"),
    (["--robots", "200000", "--steps", "10000", "--render", "x.gif"],
     "200,000 robots with 200 animation frames need about"),
])
def test_simulate_bounds_steps_and_frames(tmp_path, monkeypatch, capsys, args, message):
    monkeypatch.chdir(tmp_path)
    assert main(["simulate", "foraging", *args, "--max-memory", _budget()]) == 2
    assert message in _err(capsys)
    assert not (tmp_path / "x.gif").exists()


def test_a_run_within_the_budget_still_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["simulate", "foraging", "--robots", "4", "--steps", "5",
                 "--max-memory", _budget()]) == 0
    assert '"steps": 5' in capsys.readouterr().out


def test_the_estimate_grows_with_every_size_it_counts():
    def foraging(robots: int, per_robot: float = 10.0, obstacles: int = 0, frames: int = 0) -> int:
        params = {"attractors_per_colour_per_robot": per_robot, "obstacles": obstacles}
        return run_bytes("foraging", robots, params, frames=frames)

    base = foraging(100)
    assert foraging(200) > base
    assert foraging(100, per_robot=20.0) > base
    assert foraging(100, obstacles=5) > base
    assert foraging(100, frames=10) > base
    assert run_bytes("formation", 2000, {}) > 2 * run_bytes("formation", 1000, {})  # pairs


def test_the_api_reads_the_record_in_force():
    from fsmlang.diagnostics import UsageError
    from fsmlang.sim import run_simulation

    with within(Limits(max_memory=resident() + 2 ** 20)), pytest.raises(UsageError) as e:
        run_simulation("foraging", robots=1000, steps=1)
    assert "simulate foraging: 1,000 robots need about 4.4 MiB of memory, past" in str(e.value)


def test_a_run_that_grows_past_the_budget_stops_with_the_step(monkeypatch):
    from fsmlang.diagnostics import UsageError
    from fsmlang.sim import run_simulation, sizes

    calls = []

    def budget():  # before the run: room; from step 50 on: past the budget (its trace grew)
        calls.append(1)
        return (2 ** 30, 0) if len(calls) == 1 else (2 ** 30, 2 ** 31)

    monkeypatch.setattr(sizes, "_budget", budget)
    with pytest.raises(UsageError) as e:
        run_simulation("foraging", robots=4, steps=200)
    assert str(e.value).startswith("simulate foraging: stopped at step 50: the run holds 2 GiB, "
                                   "past the memory budget of 1 GiB (--max-memory)")
