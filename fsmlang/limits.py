"""The one record of a run's resource limits (`--max-states`, `--max-memory`, `--time-limit`,
`--max-nodes`): filled once where a verb or API call starts, passed down unchanged to every search.

A search stops with a positioned StateExplosionError (exit 2) before the memory budget is spent or
past the deadline. The memory budget is checked against the process's resident memory (Linux
/proc/self/statm) plus what the next step is about to allocate, so the figure a user gives is the
figure the process stays under. The time limit is a wall-clock deadline (time.monotonic) fixed when
the record is made, so every phase after it (elaboration, composition, search, LTL, BDDs, synthesis,
minimisation, drawing) spends from the same clock.

Searches take the record as an argument; the leaves of elaboration, deep inside the semantics,
read the record in force (`active()`, set by `within`, as `decimal.localcontext` sets a context).
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, replace

from .diagnostics import Span, StateExplosionError, error

__all__ = ["DEFAULT_MAX_STATES", "Limits", "active", "default_max_memory", "resident", "within"]

DEFAULT_MAX_STATES = 50_000_000  # about 2.5 GiB of tables at the worst: safe on a 24 GiB machine
GiB = 2 ** 30
DEFAULT_CAP = 4 * GiB  # [bytes] the default memory budget is a quarter of the RAM, at most this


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


def resident() -> int:
    """Resident memory of this process now, in bytes (0 where it cannot be read)."""
    try:
        with open("/proc/self/statm", encoding="ascii") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        import resource

        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


@dataclass(frozen=True)
class Limits:
    """A run's resource limits. `deadline` is the time.monotonic() at which work stops (None: no
    time limit); make a record with `Limits.starting_now` so the deadline is the limit from now."""

    max_states: int = DEFAULT_MAX_STATES  # [states] of one explored state space
    max_memory: int | None = None         # [bytes] resident memory (None: default_max_memory())
    time_limit: float | None = None       # [s] the limit a user gave, for messages
    deadline: float | None = None         # [time.monotonic() s] when work stops
    max_nodes: int | None = None          # [BDD nodes] the symbolic engine's bound (None: memory)
    states_given: bool = False            # max_states was asked for (it then bounds elaboration too)

    @classmethod
    def starting_now(cls, *, max_states: int | None = None, max_memory: int | None = None,
                     time_limit: float | None = None, max_nodes: int | None = None) -> Limits:
        """The record for a run starting now; None leaves a limit at its default."""
        return cls(max_states=DEFAULT_MAX_STATES if max_states is None else int(max_states),
                   max_memory=None if max_memory is None else int(max_memory),
                   time_limit=time_limit,
                   deadline=None if time_limit is None else time.monotonic() + time_limit,
                   max_nodes=max_nodes, states_given=max_states is not None)

    def with_states(self, max_states: int | None) -> Limits:
        """This record with another state bound (None: this one's), the same clock and memory."""
        if max_states is None:
            return self
        return replace(self, max_states=int(max_states), states_given=True)

    def key(self) -> tuple:
        """What a cached result depends on (a result made under one bound may pass another)."""
        return (self.max_states, self.states_given, self.max_memory, self.max_nodes)

    def memory(self) -> int:
        """The memory budget in force, in bytes."""
        return self.max_memory or default_max_memory()

    def seconds_left(self) -> float | None:
        """Seconds until the deadline (negative past it; None without a time limit)."""
        return None if self.deadline is None else self.deadline - time.monotonic()

    def check_time(self, name: str, span: Span | None, progress: str) -> None:
        """Raise the positioned error when the deadline has passed."""
        if self.deadline is None or time.monotonic() <= self.deadline:
            return
        raise self.out_of_time(name, span, progress)

    def out_of_time(self, name: str, span: Span | None, progress: str) -> StateExplosionError:
        """The positioned error of work stopped at the time limit."""
        return StateExplosionError([error(
            "state_explosion",
            f"{name}: stopped at the time limit of {self.time_limit:g} s ({progress})",
            span or Span.unknown(),
            hint="raise --time-limit, or compose smaller parts and hide or minimise them")])

    def check(self, name: str, span: Span | None, progress: str, extra: int = 0) -> None:
        """Raise the positioned error past the deadline, or when resident memory plus `extra` (bytes
        about to be allocated) passes the memory budget."""
        self.check_time(name, span, progress)
        limit = self.memory()
        if resident() + extra <= limit:
            return
        from .fileio import size_text

        raise StateExplosionError([error(
            "state_explosion",
            f"{name}: the state space needs more than the memory budget of {size_text(limit)} "
            f"({progress})", span or Span.unknown(),
            hint="raise --max-memory, or compose smaller parts and hide or minimise them")])

    def check_states(self, name: str, span: Span | None, states: int, progress: str) -> None:
        """Raise the positioned error when `states` passes max_states."""
        if states <= self.max_states:
            return
        raise StateExplosionError([error(
            "state_explosion", f"{name}: more than {self.max_states:,} states ({progress})",
            span or Span.unknown(),
            hint="raise --max-states, or compose smaller parts and hide or minimise them")])


_DEFAULTS = Limits()  # (frozen: shared safely)
_ACTIVE: ContextVar[Limits] = ContextVar("fsmlang_limits", default=_DEFAULTS)


def active() -> Limits:
    """The record in force (the defaults, no time limit, outside any `within`)."""
    return _ACTIVE.get()


@contextmanager
def within(limits: Limits) -> Iterator[Limits]:
    """`limits` in force for the block, then the previous record again."""
    token = _ACTIVE.set(limits)
    try:
        yield limits
    finally:
        _ACTIVE.reset(token)
