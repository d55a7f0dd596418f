"""The three tasks end to end with the real TeamController and the paper's assemblages."""

import json

import numpy as np
import pytest

from fsmlang.diagnostics import UsageError
from fsmlang.model.lts import lts_from_labelled
from fsmlang.sim import SimEnv, run_simulation
from fsmlang.sim.tasks.foraging import default_lts
from fsmlang.sim.tasks.formation import slot_offsets


def test_foraging_delivers_both_colours_and_visits_every_state():
    m = run_simulation("foraging", robots=4, steps=3000, seed=3)
    assert m["delivered"]["red"] > 0 and m["delivered"]["blue"] > 0
    assert set(m["state_visits"]) == set(default_lts().state_names)
    assert all(v > 0 for v in m["state_visits"].values())
    assert m["nan_events"] == 0 and m["steps"] == 3000 and m["seed"] == 3


def test_same_seed_same_files_other_seed_other_run(tmp_path):
    a, b, c = tmp_path / "a", tmp_path / "b", tmp_path / "c"
    run_simulation("foraging", robots=5, steps=800, seed=7, out_dir=a)
    run_simulation("foraging", robots=5, steps=800, seed=7, out_dir=b)
    run_simulation("foraging", robots=5, steps=800, seed=8, out_dir=c)
    assert (a / "metrics.json").read_bytes() == (b / "metrics.json").read_bytes()
    assert (a / "trace.jsonl").read_bytes() == (b / "trace.jsonl").read_bytes()
    assert (a / "trace.jsonl").read_bytes() != (c / "trace.jsonl").read_bytes()
    first = json.loads((a / "trace.jsonl").read_text().splitlines()[0])
    assert first == {"step": 0, "robot": 0, "from": "OFF", "to": "WANDER", "action": "on"}
    assert not [p for p in a.iterdir() if p.name.startswith(".")]  # no temp files left


def test_off_switches_robots_off_and_they_stay_off():
    # sparse: robots are back in WANDER
    env = SimEnv("foraging", robots=3, seed=1, attractors_per_colour_per_robot=2.5)
    env.reset()
    for _ in range(5):
        env.step()
    env.sim.switch_off()
    off_counts = []
    for _ in range(300):
        obs, _, _, _ = env.step()
        off_counts.append(obs["states"].count("OFF"))
    assert off_counts[-1] >= 1 and off_counts == sorted(off_counts)  # on is false: none restarts


def test_soccer_match_counts_kicks_and_goals():
    m = run_simulation("soccer", steps=4000, seed=0)
    assert sum(m["kicks"].values()) > 0
    assert sum(m["goals"].values()) > 0
    assert set(m["seconds_outside_sectors"]) == {"west", "east"}
    assert 0.0 <= m["possession"]["west"] + m["possession"]["east"] <= 1.0


def test_wedge_of_four_keeps_its_slots():
    m = run_simulation("formation", robots=4, steps=1500, seed=0, shape="wedge")
    assert m["formed_after_s"] is not None
    assert m["mean_position_error"] < 0.1 * m["spacing"]  # a quarter spacing is the limit


@pytest.mark.parametrize("shape", ["line", "column", "diamond", "wedge"])
def test_slot_offsets_are_spaced(shape):
    off = slot_offsets(shape, 4, 1.0)
    d = np.linalg.norm(off[:, None] - off[None], axis=2)
    nearest = np.sort(d, axis=1)[:, 1]
    assert nearest == pytest.approx(np.ones(4))
    assert np.all(off[0] == 0.0)


def test_gym_like_api():
    env = SimEnv("formation", seed=2, max_steps=3)
    obs = env.reset()
    assert obs["positions"].shape == (4, 2) and obs["states"] == ["OFF"] * 4
    done = False
    while not done:
        obs, reward, done, info = env.step()
    assert obs["step"] == 3 and np.isfinite(reward) and "mean_position_error" in info["metrics"]
    rgb = env.render()
    assert rgb.ndim == 3 and rgb.shape[2] == 3


@pytest.mark.parametrize("kwargs, message", [
    ({"task": "fooraging"}, "did you mean 'foraging'"),
    ({"task": "foraging", "robots": 0}, "robots must be an integer >= 1"),
    ({"task": "foraging", "robots": -3}, "robots must be an integer >= 1"),
    ({"task": "foraging", "steps": float("nan")}, "steps must be a finite number"),
    ({"task": "soccer", "robots": 6}, "two teams of five"),
    ({"task": "formation", "shape": "circle"}, "unknown formation shape"),
    ({"task": "foraging", "render_path": "x.bmp"}, "needs a .gif, .mp4 or .png"),
    ({"task": "foraging", "params": {"policy": "greedy"}}, "'spec-order' or 'fair'"),
    ({"task": "foraging", "params": {"fov": 400.0}}, r"fov must be in \(0, 360\]"),
    ({"task": "foraging", "params": {"kinematics": "legs"}}, "kinematics must be"),
    ({"task": "formation", "params": {"attractors": 3.0}}, "formation has no parameter 'attractors'"),
    ({"task": "foraging", "spec": "/no/such/file.fsp"}, "does not exist"),
])
def test_bad_arguments_are_usage_errors(kwargs, message):
    with pytest.raises(UsageError, match=message):
        run_simulation(**{"steps": 1, **kwargs})


def test_spec_that_does_not_fit_the_bindings_is_rejected_with_what_is_off():
    lts = lts_from_labelled("HOM_FOR", ["OFF", "WANDER", "DANCE"],
                            [(0, "on", 1), (1, "red_visible", 2), (2, "music", 1)])
    with pytest.raises(UsageError) as e:
        run_simulation("foraging", spec=lts, steps=1)
    text = str(e.value)
    assert "state 'DANCE' of HOM_FOR has no foraging binding" in text
    assert "releaser 'music'" in text and "ACQUIRE_RED" in text


def test_tree_and_dense_attractor_searches_agree(monkeypatch):
    from fsmlang.sim.tasks import foraging

    sim = foraging.Foraging(None, 200, np.random.default_rng(0))  # 500 attractors a colour: tree
    for _ in range(30):
        sim.step()
    for c in foraging.COLOURS:
        idx, dist = sim._nearest_free(c)
        monkeypatch.setattr(foraging, "DENSE_QUERY_MAX", 10**12)
        idx_dense, dist_dense = sim._nearest_free(c)
        monkeypatch.undo()
        seen = dist <= foraging.SENSOR_RANGE
        assert np.array_equal(seen, dist_dense <= foraging.SENSOR_RANGE)
        assert np.array_equal(idx[seen], idx_dense[seen])


def test_foragings_default_team_is_read_from_the_shipped_spec_file(tmp_path, monkeypatch):
    from fsmlang.sim import make_task
    from fsmlang.sim.tasks import registry

    assert make_task("foraging").groups[0].lts.name == "HOM_FOR"
    text = (registry.SHIPPED_SPECS / "hom_for.fsp").read_text()
    (tmp_path / "hom_for.fsp").write_text(text.replace("HOM_FOR ", "EDITED_FOR ", 1))
    monkeypatch.setattr(registry, "SHIPPED_SPECS", tmp_path)
    assert make_task("foraging").groups[0].lts.name == "EDITED_FOR"  # the file, not a copy in code
