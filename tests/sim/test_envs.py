"""The learning interfaces (fsmlang.sim.envs): PettingZoo's and Gymnasium's own checkers on every task
and action kind, what actions do, the rewards, and the example of docs/simulator.md."""

import re
import subprocess
import sys
from pathlib import Path

import gymnasium as gym  # the rl extra, part of the test extra
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test

from fsmlang.diagnostics import UsageError
from fsmlang.sim.envs import ENV_IDS, parallel_env

TASKS = ("foraging", "soccer", "formation")
ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("action", ["state", "velocity"])
@pytest.mark.parametrize("task", TASKS)
def test_pettingzoo_parallel_api(task, action):
    parallel_api_test(parallel_env(task, action=action, max_steps=25), num_cycles=40)


@pytest.mark.parametrize("action", ["state", "velocity"])
@pytest.mark.parametrize("task", TASKS)
def test_gymnasium_check_env_and_make(task, action):
    env = gym.make(ENV_IDS[task], action=action, max_steps=20, render_mode="rgb_array")
    check_env(env.unwrapped)
    obs, _ = env.reset(seed=3)  # through gymnasium.make's own passive checker
    for _ in range(25):
        act = env.action_space.sample(mask=obs["action_mask"]) if action == "state" else \
            env.action_space.sample()
        obs, reward, terminated, truncated, _ = env.step(act)
        assert env.observation_space.contains(obs) and np.isfinite(reward)
        if terminated or truncated:
            break
    assert truncated
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3


def test_a_chosen_state_is_taken_and_a_masked_out_one_left_to_the_spec():
    env = parallel_env("foraging", robots=3, action="state", max_steps=50)
    obs, _ = env.reset(seed=0)
    names = env.core.state_names
    off, wander, deliver = names.index("OFF"), names.index("WANDER"), names.index("DELIVER_RED")
    assert obs["robot_0"]["state"] == off
    assert obs["robot_0"]["action_mask"].tolist() == [int(i in (off, wander)) for i in range(len(names))]
    obs, *_ = env.step({"robot_0": off, "robot_1": deliver})  # stay; not enabled
    assert [obs[f"robot_{i}"]["state"] for i in range(3)] == [off, wander, wander]
    assert all(e["robot"] != 0 for e in env.core.sim.trace)


def test_a_velocity_action_steers_the_robot():
    env = parallel_env("formation", action="velocity", max_steps=100)
    obs, _ = env.reset(seed=0)
    start = obs["robot_0"]["pose"][:2].copy()
    for _ in range(30):
        obs, *_ = env.step({"robot_0": np.array([0.0, -env.core.v_max], np.float32)})
    moved = obs["robot_0"]["pose"][:2] - start
    assert moved[1] < -0.5 and abs(moved[0]) < 0.3 * abs(moved[1])


def test_reset_with_a_seed_repeats_the_world():
    env = parallel_env("soccer", max_steps=10)
    a, _ = env.reset(seed=5)
    b, _ = env.reset(seed=5)
    c, _ = env.reset(seed=6)
    assert all(np.array_equal(a[k]["pose"], b[k]["pose"]) for k in a)
    assert not all(np.array_equal(a[k]["pose"], c[k]["pose"]) for k in a)


def test_rewards_are_each_tasks_own():
    env = parallel_env("foraging", robots=4, max_steps=600)
    env.reset(seed=3)
    total = 0.0
    while env.agents:
        _, rewards, *_ = env.step({})  # no actions: every robot follows its spec
        total += sum(rewards.values())
    assert total == sum(env.core.sim.delivered.values()) > 0
    soccer = parallel_env("soccer", max_steps=10)
    soccer.reset(seed=0)
    soccer.core.sim.goals[0] += 1  # as if west had just scored
    _, rewards, *_ = soccer.step({})
    assert [rewards[f"robot_{i}"] for i in (0, 4, 5, 9)] == [1.0, 1.0, -1.0, -1.0]
    form = parallel_env("formation", max_steps=10)
    form.reset(seed=0)
    _, rewards, *_ = form.step({})
    assert [rewards[f"robot_{i}"] for i in range(4)] == pytest.approx(-form.core.sim.errors)


def test_bad_arguments_are_usage_errors():
    with pytest.raises(UsageError, match="action must be one of state, velocity"):
        parallel_env("foraging", action="torque")
    with pytest.raises(UsageError, match=r"learner must be a robot index in 0\.\.3"):
        gym.make(ENV_IDS["formation"], learner=7)
    with pytest.raises(UsageError, match="unknown task"):
        parallel_env("hockey")


def test_the_cli_and_the_simulator_do_not_import_gymnasium():
    code = ("import sys, fsmlang.cli; from fsmlang.sim import make_task; make_task('foraging').step(); "
            "print(sorted(m for m in ('gymnasium', 'pettingzoo') if m in sys.modules))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"


def test_the_docs_learning_example_runs(capsys):
    text = (ROOT / "docs" / "simulator.md").read_text()
    section = text.split("## Learning", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.DOTALL)
    assert len(blocks) == 2
    for block in blocks:
        exec(compile(block, "docs/simulator.md", "exec"), {})
    lines = capsys.readouterr().out.splitlines()
    assert [line.split(":")[0] for line in lines] == ["episode 0", "episode 1", "episode 2",
                                                       "random soccer"]


@pytest.mark.parametrize("task", TASKS)
def test_every_masked_choice_is_the_next_state(task):
    env = parallel_env(task, action="state", max_steps=60)
    obs, _ = env.reset(seed=2)
    rng = np.random.default_rng(0)
    moves = 0
    while env.agents:
        actions = {a: int(rng.choice(np.flatnonzero(obs[a]["action_mask"]))) for a in env.agents}
        before = {a: int(obs[a]["state"]) for a in env.agents}
        obs, *_ = env.step(actions)
        assert all(int(obs[a]["state"]) == actions[a] for a in actions)
        assert all(obs[a]["action_mask"][actions[a]] == 1 for a in actions)  # staying stays allowed
        moves += sum(actions[a] != before[a] for a in actions)
    assert moves > 0
    labels = set(env.core.releaser_names) | {"reset"}  # soccer's restarts send players to OFF
    assert all(e["action"] in labels for e in env.core.sim.trace if "action" in e)
