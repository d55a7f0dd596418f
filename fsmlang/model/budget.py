"""The memory and time budgets of the record in force (fsmlang.limits), for the model's leaves: state
spaces stop with a positioned message before the one is spent or past the other."""

from __future__ import annotations

from ..diagnostics import Span
from ..limits import active, default_max_memory, resident, total_memory


def max_memory() -> int:
    """The memory budget in force, in bytes."""
    return active().memory()


def time_limit() -> float | None:
    """The time limit in force, in seconds (None when there is none)."""
    return active().time_limit


def check_time(name: str, span: Span | None, progress: str) -> None:
    """Raise the positioned error when the time limit in force has passed."""
    active().check_time(name, span, progress)


def check(name: str, span: Span | None, progress: str, extra: int = 0) -> None:
    """Raise the positioned error when resident memory plus `extra` passes the budget in force, or
    its time limit has passed."""
    active().check(name, span, progress, extra)


__all__ = ["check", "check_time", "default_max_memory", "max_memory", "resident", "time_limit",
           "total_memory"]
