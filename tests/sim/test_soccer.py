"""Soccer: one source for the default team, the paper's BEHIND_BALL condition, passing, traced restarts."""

import json
from pathlib import Path

import numpy as np

from fsmlang.cli import main
from fsmlang.sim import make_task
from fsmlang.sim.tasks.sectors import ROLES

SPECS = Path(__file__).resolve().parents[2] / "specs"
KEEPER, FORWARD, PASSER = (str(SPECS / n) for n in ("soccer_goalkeeper.fsp", "soccer_forward.fsp",
                                                    "soccer_passer.fsp"))


def test_default_and_shipped_specs_give_byte_identical_metrics(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    assert main(["simulate", "soccer", "--steps", "600", "--seed", "2", "--out", str(a)]) == 0
    assert main(["simulate", "soccer", "--spec", FORWARD, "--spec", KEEPER, "--steps", "600",
                 "--seed", "2", "--out", str(b)]) == 0
    assert (a / "metrics.json").read_bytes() == (b / "metrics.json").read_bytes()
    assert (a / "trace.jsonl").read_bytes() == (b / "trace.jsonl").read_bytes()


def test_every_trace_entry_starts_where_the_robot_last_was_even_after_restarts():
    sim = make_task("soccer", seed=0)
    for _ in range(3000):
        sim.step()
    assert sim.restarts > 0
    last = {r: "OFF" for r in range(sim.n)}  # every robot starts in OFF
    for entry in sim.trace:
        assert entry["from"] == last[entry["robot"]], entry
        last[entry["robot"]] = entry["to"]
    assert any(e["action"] == "reset" for e in sim.trace)
    assert [last[r] for r in range(sim.n)] == sim.states_by_robot()


def _west(sim, role):
    return int(np.nonzero((sim.team == 0) & (sim.role == ROLES.index(role)))[0][0])


def test_close_to_ball_needs_the_player_between_ball_and_opponent_goal():
    sim = make_task("soccer", seed=0)
    fwd = _west(sim, "forward")
    sim.step()
    sim.ball = np.array([0.9, 0.0])
    for x, expected in ((1.05, True), (0.75, False)):  # west attacks +x: ahead of the ball, behind it
        sim.pos[fwd] = (x, 0.0)
        assert sim.perceive(sim.last_percepts)["close_to_ball"][fwd] == expected


def test_a_player_without_a_shot_passes_to_a_mate_nearer_the_goal():
    sim = make_task("soccer", seed=0, team=[(_lts(KEEPER), 1), (_lts(PASSER), 4)], opponent="paper")
    sim.step()
    ch, fwd = _west(sim, "centre_half"), _west(sim, "forward")
    sim.ball = np.array([-0.3, 0.0])
    sim.pos[ch] = (-0.3 - 0.085, 0.0)  # holding the ball, 1.67 m from goal: no shot
    sim.pos[fwd] = (0.8, 0.3)  # open, nearer the goal
    east = np.nonzero(sim.team == 1)[0]
    sim.pos[east] = [(1.3, 0.0), (1.2, -0.6), (0.0, 0.7), (0.0, -0.7), (0.6, -0.6)][:len(east)]
    rel = sim.perceive(sim.last_percepts)
    assert rel["mate_open"][ch] and sim.pass_target[ch] == fwd
    for _ in range(2000):
        sim.step()
    m = sim.metrics()
    assert m["passes_attempted"]["west"] >= 1 and m["passes_attempted"]["east"] == 0
    assert 0 <= m["passes_completed"]["west"] <= m["passes_attempted"]["west"]
    assert set(m) >= {"shots", "possession", "behind_ball_fraction", "ball_at_wall_fraction"}


def _lts(path):
    from fsmlang.loading import load_lts

    return load_lts(path)


def test_match_metrics_are_reported_per_team(tmp_path):
    assert main(["simulate", "soccer", "--steps", "300", "--out", str(tmp_path),
                 "--param", "obstacles=2"]) == 0
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert set(m["shots"]) == set(m["passes_attempted"]) == {"west", "east"}
    assert 0.0 <= m["behind_ball_fraction"]["west"] <= 1.0
    assert 0.0 <= m["ball_at_wall_fraction"] <= 1.0 and m["nan_events"] == 0
