"""Learning interfaces to the three tasks: PettingZoo (one agent per robot) and Gymnasium (one learner).

    from fsmlang.sim.envs import parallel_env
    env = parallel_env("foraging", robots=4, action="state")      # PettingZoo ParallelEnv
    import gymnasium as gym, fsmlang.sim.envs                       # registers the ids below
    env = gym.make("fsmlang/Foraging-v0", max_steps=500)

Needs the `rl` extra (pip install 'fsmlang[rl]'); nothing else in fsmlang imports this package, so
the CLI never loads gymnasium or pettingzoo.
"""

from __future__ import annotations

try:
    import gymnasium  # noqa: F401  (the spaces and the registry)
except ImportError as e:  # pragma: no cover - the rl extra is in the test extra
    raise ImportError("fsmlang.sim.envs needs gymnasium and pettingzoo: pip install 'fsmlang[rl]'") from e

from .single import ENV_IDS, TaskEnv, register_envs

__all__ = ["ENV_IDS", "TaskEnv", "parallel_env", "register_envs"]


def parallel_env(task: str, **params):
    """The PettingZoo ParallelEnv of `task`: `action` ("state" or "velocity"), `max_steps`,
    `render_mode` ("rgb_array") and make_task's arguments (robots, spec, team, kinematics, ...)."""
    try:
        from .parallel import TaskParallelEnv
    except ImportError as e:  # pragma: no cover
        raise ImportError("parallel_env needs pettingzoo: pip install 'fsmlang[rl]'") from e
    return TaskParallelEnv(task, **params)


register_envs()
