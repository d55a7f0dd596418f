"""The sweep grid: option parsing, team splitting, expansion order."""

from pathlib import Path

import pytest

from fsmlang.diagnostics import UsageError
from fsmlang.experiments.grid import (
    expand_grid,
    format_value,
    parse_int_list,
    parse_params,
    parse_team,
    spec_team,
)

SPECS = Path(__file__).resolve().parents[2] / "specs"
RED, BLUE = str(SPECS / "spec_for_red.fsp"), str(SPECS / "spec_for_blue.fsp")


def test_int_list():
    assert parse_int_list("--robots", "2, 4,8") == (2, 4, 8)


@pytest.mark.parametrize("text, message", [
    ("2,x", "'x' is not an integer"), ("0,2", "must be >= 1"), ("2,2", "given twice"),
    ("", "'' is not an integer"), ("2,,4", "'' is not an integer"),
])
def test_bad_int_lists(text, message):
    with pytest.raises(UsageError, match=message):
        parse_int_list("--robots", text)


def test_params_are_parsed_and_checked():
    assert parse_params("foraging", ["v_max=0.4,0.5", "eta=0.02"]) == (
        ("v_max", (0.4, 0.5)), ("eta", (0.02,)))
    assert parse_params("formation", ["shape=line,wedge"]) == (("shape", ("line", "wedge")),)


@pytest.mark.parametrize("task, texts, message", [
    ("foraging", ["speed=1"], "no parameter 'speed'"),
    ("foraging", ["v_max"], "NAME=V1,V2"),
    ("foraging", ["v_max=fast"], "not a number"),
    ("foraging", ["v_max=-1"], "positive"),
    ("foraging", ["v_max=nan"], "positive finite"),
    ("foraging", ["v_max=1", "v_max=2"], "given twice"),
    ("foraging", ["v_max=1,1"], "given twice"),
    ("formation", ["shape=wedg"], "did you mean 'wedge'"),
    ("soccer", ["v_max=1"], "it has: opponent, kinematics"),
    ("foraging", ["policy=greedy"], "not one of spec-order, fair"),
    ("foraging", ["obstacles=1.5"], "not a whole number"),
])
def test_bad_params(task, texts, message):
    with pytest.raises(UsageError, match=message):
        parse_params(task, texts)


def test_team_shares_scale_to_each_size():
    team = parse_team(f"{RED}:1,{BLUE}:1")
    assert [m.lts.name for m in team.members] == ["RED_FOR", "BLUE_FOR"]
    assert team.counts_for(2) == (1, 1) and team.counts_for(8) == (4, 4)
    assert parse_team(f"{RED}:1,{BLUE}:3").counts_for(8) == (2, 6)
    with pytest.raises(UsageError, match="cannot be split"):
        team.counts_for(3)


@pytest.mark.parametrize("text, message", [
    (f"{RED}", "SPEC:COUNT"), (f"{RED}:0", ">= 1"), (f"{RED}:two", ">= 1"),
    (f"{RED}:1,{RED}:1", "twice"), ("/no/such.fsp:1", "does not exist"),
])
def test_bad_teams(text, message):
    with pytest.raises(UsageError, match=message):
        parse_team(text)


def test_grid_order_is_team_params_size_seed():
    teams = [spec_team(None), parse_team(f"{RED}:1,{BLUE}:1")]
    runs = expand_grid("foraging", teams, (4, 2), 2, 10, (("v_max", (0.5, 0.4)),))
    keys = [(r.team.specs, dict(r.params)["v_max"], r.robots, r.seed) for r in runs]
    assert [n for n, _ in runs[0].params] == ["radius", "v_max", "a_max", "eta", "rho_0",
                                              "attractors_per_colour_per_robot", "give_up",
                                              "kinematics", "sensor_noise",
                                              "noise_tau", "sensor_bias", "miss_prob", "false_rate",
                                              "sensor_range", "fov", "policy", "obstacles"]
    assert dict(runs[0].params)["rho_0"] == 0.5  # unswept parameters carry the default
    assert len(keys) == 16
    assert keys[:5] == [("default", 0.5, 4, 0), ("default", 0.5, 4, 1), ("default", 0.5, 2, 0),
                        ("default", 0.5, 2, 1), ("default", 0.4, 4, 0)]
    assert keys[8][0].endswith("spec_for_red.fsp:1," + Path(BLUE).as_posix() + ":1")
    assert runs[8].counts() == (2, 2)


def test_a_size_the_team_cannot_take_fails_before_any_run():
    with pytest.raises(UsageError, match="--robots 5"):
        expand_grid("foraging", [parse_team(f"{RED}:1,{BLUE}:1")], (4, 5), 1, 10, ())


def test_default_sizes():
    assert [r.robots for r in expand_grid("soccer", [spec_team(None)], None, 1, 5, ())] == [10]
    assert [r.robots for r in expand_grid("foraging", [parse_team(f"{RED}:1,{BLUE}:2")], None,
                                          1, 5, ())] == [3]


@pytest.mark.parametrize("value, text", [
    (3, "3"), (0.1 + 0.2, "0.3"), (2.0, "2"), (None, ""), (True, "True"), ("wedge", "wedge")])
def test_canonical_text(value, text):
    assert format_value(value) == text
