"""The memory and time budgets (`--max-memory`, `--time-limit`): state spaces stop with a positioned
message before the one is spent or past the other.

The memory budget is checked against the process's resident memory (Linux /proc/self/statm), plus
what the next step is about to allocate, so the figure a user gives is the figure the process stays
under. The time limit is a wall-clock deadline looked at in the same places (and between the BDD
engine's steps), so a search a CI job cannot wait for ends with a message instead of being killed.
"""

from __future__ import annotations

import os
import time

from ..diagnostics import Span, StateExplosionError, error

GiB = 2 ** 30
DEFAULT_CAP = 4 * GiB  # [bytes] the default budget is a quarter of the RAM, at most this
_state: dict[str, int | None] = {"max_memory": None}
_clock: dict[str, float | None] = {"limit": None, "deadline": None}  # [s] the limit, its monotonic end


def total_memory() -> int | None:
    """Bytes of physical memory, or None when the OS does not say."""
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def default_max_memory() -> int:
    """A quarter of this machine's RAM, at most 4 GiB (4 GiB when the RAM is unknown)."""
    total = total_memory()
    return DEFAULT_CAP if total is None else min(DEFAULT_CAP, total // 4)


def max_memory() -> int:
    """The budget in force, in bytes."""
    return _state["max_memory"] or default_max_memory()


def set_max_memory(n: int | None) -> None:
    """Set the budget for later searches (None restores the default)."""
    _state["max_memory"] = None if n is None else int(n)


def set_time_limit(seconds: float | None) -> None:
    """Stop later state-space work `seconds` from now (None: no time limit)."""
    _clock["limit"] = seconds
    _clock["deadline"] = None if seconds is None else time.monotonic() + seconds


def time_limit() -> float | None:
    """The time limit in force, in seconds (None when there is none)."""
    return _clock["limit"]


def check_time(name: str, span: Span | None, progress: str) -> None:
    """Raise the positioned error when the time limit has passed."""
    deadline = _clock["deadline"]
    if deadline is None or time.monotonic() <= deadline:
        return
    raise StateExplosionError([error(
        "state_explosion",
        f"{name}: stopped at the time limit of {_clock['limit']:g} s ({progress})", span or Span.unknown(),
        hint="raise --time-limit, or compose smaller parts and hide or minimise them")])


def resident() -> int:
    """Resident memory of this process now, in bytes (0 where it cannot be read)."""
    try:
        with open("/proc/self/statm", encoding="ascii") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        import resource

        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def check(name: str, span: Span | None, progress: str, extra: int = 0) -> None:
    """Raise the positioned state-explosion error when resident memory plus `extra` passes the budget,
    or the time limit has passed."""
    check_time(name, span, progress)
    limit = max_memory()
    used = resident()
    if used + extra <= limit:
        return
    from ..fileio import size_text

    raise StateExplosionError([error(
        "state_explosion",
        f"{name}: the state space needs more than the memory budget of {size_text(limit)} "
        f"({progress})", span or Span.unknown(),
        hint="raise --max-memory, or compose smaller parts and hide or minimise them")])


__all__ = ["check", "check_time", "default_max_memory", "max_memory", "resident", "set_max_memory",
           "set_time_limit", "time_limit"]
