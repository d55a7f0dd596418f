"""The Gymnasium spaces of a TeamCore's observations and actions (one robot's; every robot's alike)."""

from __future__ import annotations

import numpy as np


def observation_space(core):
    """Dict: releasers, state, pose, velocity, senses (and action_mask when actions are states)."""
    from gymnasium import spaces

    v = 2 * core.v_max
    parts = {
        "releasers": spaces.MultiBinary(len(core.releaser_names)),
        "state": spaces.Discrete(len(core.state_names)),
        "pose": spaces.Box(core.low, core.high, dtype=np.float32),
        "velocity": spaces.Box(-v, v, shape=(2,), dtype=np.float32),
        "senses": spaces.Box(-core.reach, core.reach, shape=(len(core.target_names), 2),
                             dtype=np.float32),
    }
    if core.action == "state":
        parts["action_mask"] = spaces.MultiBinary(len(core.state_names))
    return spaces.Dict(parts)


def action_space(core):
    """Discrete over the task's states, or a Box of desired velocities [m/s]."""
    from gymnasium import spaces

    if core.action == "state":
        return spaces.Discrete(len(core.state_names))
    return spaces.Box(-core.v_max, core.v_max, shape=(2,), dtype=np.float32)
