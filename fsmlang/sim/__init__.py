"""The 2-D potential-field multi-robot simulator: Ge & Cui fields, motor schemas, three tasks.

    >>> from fsmlang.sim import run_simulation
    >>> run_simulation("formation", steps=100)["steps"]      # doctest: +SKIP
    100
"""

from .env import SimEnv, make_task
from .run import run_simulation

__all__ = ["SimEnv", "make_task", "run_simulation"]
