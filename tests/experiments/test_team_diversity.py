"""Diversity per team and weighted by the situations a run meets (issue 32 §2), and the script that
plots foraging performance against diversity."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fsmlang.experiments.diversity import policy_differences
from fsmlang.experiments.grid import expand_grid, parse_team
from fsmlang.experiments.runner import run_one
from fsmlang.model.lts import lts_from_labelled
from fsmlang.sim import make_task
from fsmlang.sim.situations import SituationLog, Situations

ROOT = Path(__file__).resolve().parents[2]
SPECS = ROOT / "specs"


def test_a_homogeneous_soccer_team_scores_zero_whatever_the_opponent():
    team = parse_team(f"{SPECS / 'soccer_forward.fsp'}:1")
    run = expand_grid("soccer", [team], None, 1, 60, (("opponent", ("paper",)),))[0]
    row = run_one(run)
    assert row["diversity_of"] == "west"
    assert row["social_entropy"] == 0.0 and row["social_entropy_uniform"] == 0.0
    assert row["caste_entropy"] == 0.0
    assert row["east_social_entropy_uniform"] > 0.3  # the paper's keeper + forwards


def _two_choosers():
    """A and B differ only in WANDER with x true and y false."""
    a = lts_from_labelled("A", ["W", "P", "Q"], [(0, "x", 1), (0, "y", 2), (1, "y", 0), (2, "x", 0)])
    b = lts_from_labelled("B", ["W", "P", "Q"], [(0, "x", 2), (0, "y", 2), (1, "y", 0), (2, "x", 0)])
    return a, b


def _met(rows, weights):
    vals = np.array([[x, y] for _, x, y in rows], bool)
    return Situations(tuple(s for s, _, _ in rows), vals, ("x", "y"), np.array(weights, float))


def test_visited_weighting_counts_only_what_was_met():
    a, b = _two_choosers()
    uniform = policy_differences([a, b])[0, 1]
    assert 0 < uniform < 1
    # met only where they agree -> 0; only where they differ -> 1; half and half -> 0.5
    assert policy_differences([a, b], situations=_met([("W", False, True)], [5]))[0, 1] == 0.0
    assert policy_differences([a, b], situations=_met([("W", True, False)], [5]))[0, 1] == 1.0
    both = _met([("W", True, False), ("P", True, True)], [3, 3])
    assert policy_differences([a, b], situations=both)[0, 1] == pytest.approx(0.5)


def test_the_log_counts_every_robot_step_by_team_state_and_releasers():
    sim = make_task("soccer", seed=0)
    sim.situations = SituationLog(sim.teams_of_robots())
    for _ in range(30):
        sim.step()
    for team in ("west", "east"):
        met = sim.situations.of_team(team)
        assert met.weights.sum() == 5 * 30
        assert set(met.states) <= {"OFF", "WANDER", "GO_TO_BALL", "BEHIND_BALL", "DEFEND"}
        assert met.valuations.shape == (len(met.states), len(met.releasers))


def test_the_diversity_sweep_script_runs_on_a_tiny_size(tmp_path):
    out, table = tmp_path / "d.png", tmp_path / "d.csv"
    done = subprocess.run([sys.executable, str(ROOT / "scripts" / "diversity_sweep.py"), "--robots", "2",
                           "--seeds", "1", "--steps", "40", "--out", str(out), "--csv", str(table)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    lines = table.read_text().splitlines()
    assert lines[0].startswith("specialists,seed,team,delivered,social_entropy")
    assert [line.split(",")[0] for line in lines[1:]] == ["0", "1", "2"]  # 0...N specialists
    assert float(lines[1].split(",")[4]) == 0.0  # all generalists: no diversity


def test_the_summary_table_says_which_team_its_entropy_measures():
    from fsmlang.experiments.plots import summary_table

    row = {"task": "soccer", "specs": "x", "robots": "10", "goal_difference": "1",
           "social_entropy": "0.0", "diversity_of": "west"}
    assert "| social_entropy (west) |" in summary_table([row], "goal_difference", [])
    assert "| social_entropy |" in summary_table([{**row, "diversity_of": "team"}], "goal_difference", [])
