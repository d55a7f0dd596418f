"""The 2-D potential-field multi-robot simulator: Ge & Cui fields, motor schemas, three tasks.

    >>> from fsmlang.sim import run_simulation
    >>> run_simulation("formation", steps=100)["steps"]      # doctest: +SKIP
    100

The names below are imported on first use, so the task registry (sim.tasks.registry) stays cheap.
"""

from __future__ import annotations

__all__ = ["SimEnv", "make_task", "run_simulation"]

_LAZY = {"SimEnv": "fsmlang.sim.env", "make_task": "fsmlang.sim.env", "run_simulation": "fsmlang.sim.run"}


def __getattr__(name: str):
    """Lazily imported parts of the simulator's API."""
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'fsmlang.sim' has no attribute '{name}'")
