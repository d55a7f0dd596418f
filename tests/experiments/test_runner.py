"""One run: the same world as fsmlang.sim for a seed, heterogeneous foraging teams, metric rows."""

from pathlib import Path

import numpy as np
import pytest

import fsmlang
from fsmlang.diagnostics import UsageError
from fsmlang.experiments.grid import Run, parse_team, spec_team
from fsmlang.experiments.runner import flatten_metrics, run_one
from fsmlang.sim import run_simulation
from fsmlang.sim.tasks.foraging import Foraging

SPECS = Path(__file__).resolve().parents[2] / "specs"
RED, BLUE = str(SPECS / "spec_for_red.fsp"), str(SPECS / "spec_for_blue.fsp")
HOM = str(SPECS / "hom_for.fsp")


def test_a_row_reproduces_run_simulation_for_the_same_seed():
    row = run_one(Run("foraging", spec_team(HOM), 3, 5, 600, ()))
    m = run_simulation("foraging", spec=HOM, robots=3, steps=600, seed=5)
    assert row["delivered_red"] == m["delivered"]["red"]
    assert row["delivered_blue"] == m["delivered"]["blue"]
    assert row["delivered"] == m["delivered"]["red"] + m["delivered"]["blue"]
    assert row["state_visits_WANDER"] == m["state_visits"]["WANDER"]
    assert row["caste_entropy"] == 0.0 and row["social_entropy"] >= 0.0
    assert row["team"] == "HOM_FOR:3" and row["robots"] == "3" and row["seed"] == "5"
    assert run_one(Run("foraging", spec_team(HOM), 3, 5, 600, ())) == row


def test_specialised_team_collects_each_colour_with_its_own_robots():
    team = parse_team(f"{RED}:1,{BLUE}:1")
    row = run_one(Run("foraging", team, 4, 1, 1500, ()))
    assert row["team"] == "RED_FOR:2,BLUE_FOR:2"
    assert row["caste_entropy"] == pytest.approx(1.0)
    assert row["delivered_red"] > 0 and row["delivered_blue"] > 0
    assert row["social_entropy"] > 0


def test_a_red_only_team_never_delivers_blue():
    lts = fsmlang.compile_lts(RED)
    sim = Foraging(None, 3, np.random.default_rng(2), team=[(lts, 3)])
    for _ in range(1500):
        sim.step()
    m = sim.metrics()
    assert m["delivered"]["blue"] == 0 and m["delivered"]["red"] > 0
    assert set(m["state_visits"]) == {"OFF", "WANDER", "ACQUIRE_RED", "DELIVER_RED"}


def test_team_groups_cover_the_robots_in_order():
    red, blue = fsmlang.compile_lts(RED), fsmlang.compile_lts(BLUE)
    sim = Foraging(None, 5, np.random.default_rng(0), team=[(red, 2), (blue, 3)])
    assert [g.rows.tolist() for g in sim.groups] == [[0, 1], [2, 3, 4]]
    assert [g.lts.name for g in sim.groups] == ["RED_FOR", "BLUE_FOR"]


@pytest.mark.parametrize("kwargs, message", [
    ({"team": [(None, 2)], "n_robots": 3}, "add up to the 3 robots"),
    ({"team": [(None, -1)], "n_robots": -1}, ">= 0"),
])
def test_bad_team_split(kwargs, message):
    lts = fsmlang.compile_lts(RED)
    team = [(lts, k) for _, k in kwargs["team"]]
    with pytest.raises(UsageError, match=message):
        Foraging(None, kwargs["n_robots"], np.random.default_rng(0), team=team)


def test_a_subset_spec_with_a_misspelt_state_is_refused():
    from fsmlang.model.lts import lts_from_labelled

    bad = lts_from_labelled("RED_FOR", ["OFF", "WANDR"], [(0, "on", 1), (1, "off", 0)])
    with pytest.raises(UsageError, match="state 'WANDR' of RED_FOR has no foraging binding"):
        Foraging(None, 2, np.random.default_rng(0), team=[(bad, 2)])


def test_formation_parameters_reach_the_world_and_are_not_repeated_as_metrics():
    row = run_one(Run("formation", spec_team(None), 3, 0, 20, (("shape", "line"),)))
    assert row["shape"] == "line"
    assert list(row).count("shape") == 1 and "percent_out_of_formation" in row


def test_every_task_takes_a_mixed_team_and_checks_each_member():
    with pytest.raises(UsageError, match="does not match the formation task"):
        run_one(Run("formation", parse_team(f"{RED}:1,{BLUE}:1"), 2, 0, 5, ()))
    keeper, passer = SPECS / "soccer_goalkeeper.fsp", SPECS / "soccer_passer.fsp"
    row = run_one(Run("soccer", parse_team(f"{keeper}:1,{passer}:4"), 10, 0, 20, ()))
    assert row["team"] == "GOALKEEPER:1,PASSER:4" and row["caste_entropy"] > 0
    assert row["social_entropy"] > 0  # a keeper and a passer choose differently


def test_flatten_metrics():
    flat = flatten_metrics({"delivered": {"red": 3, "blue": 4}, "possession": {"w": 0.5, "e": 0.2},
                            "nested": {"a": {"x": 1}}, "none": None, "n": np.int64(2)})
    assert flat == {"delivered_red": 3, "delivered_blue": 4, "delivered": 7, "possession_w": 0.5,
                    "possession_e": 0.2, "nested_a_x": 1, "nested_a": 1, "none": None, "n": 2}
