"""Where the runs execute: a Dask cluster (a LocalCluster of processes, or one at an address), or this
process. Each executor yields (index, row) as runs finish, in completion order.
"""

from __future__ import annotations

import logging
import os
import sys
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager

from ..diagnostics import UsageError
from .grid import Run
from .runner import run_one

DEFAULT_WORKERS = 2  # the machine this is tuned for has two cores
CONNECT_TIMEOUT = 10.0  # [s] to reach a scheduler given by address

Executor = Callable[[Sequence[Run]], Iterator[tuple[int, dict]]]


def in_process(runs: Sequence[Run]) -> Iterator[tuple[int, dict]]:
    """Run every run here, one after another (no Dask): for debugging and small checks."""
    for i, run in enumerate(runs):
        yield i, run_one(run)


@contextmanager
def dask_client(scheduler: str | None = None, workers: int = DEFAULT_WORKERS,
                connect_timeout: float = CONNECT_TIMEOUT):
    """A distributed.Client: on the scheduler at `scheduler`, else on a new LocalCluster of processes.

    An unreachable or malformed address is a UsageError naming it.
    """
    try:
        from distributed import Client, LocalCluster
    except ImportError:  # pragma: no cover - dask is a declared dependency
        raise UsageError("sweep needs dask[distributed]: pip install 'dask[distributed]'") from None
    cluster = None
    try:
        if scheduler is not None:
            try:
                client = Client(scheduler, timeout=connect_timeout)
            except (OSError, TimeoutError, ValueError, TypeError) as e:
                reason = str(e).splitlines()[0] if str(e) else type(e).__name__
                raise UsageError(f"cannot reach the Dask scheduler at {scheduler!r}: {reason}") from None
        else:
            n = max(1, min(int(workers), os.cpu_count() or 1))
            try:
                cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=logging.ERROR)
                client = Client(cluster)
            except Exception as e:  # noqa: BLE001 - the machine's failure, not fsmlang's: exit 4
                from ..diagnostics import EnvironmentFailure

                reason = str(e).splitlines()[0] if str(e) else type(e).__name__
                raise EnvironmentFailure(f"the local Dask cluster of {n} workers did not start "
                                         f"({type(e).__name__}: {reason}); try --workers 0 to run "
                                         "in this process") from None
        try:
            yield client
        finally:
            client.close()
    finally:
        if cluster is not None:
            cluster.close()


def dask_executor(scheduler: str | None = None, workers: int = DEFAULT_WORKERS,
                  connect_timeout: float = CONNECT_TIMEOUT) -> Executor:
    """An executor that submits each run to Dask and yields rows as the futures complete."""

    def execute(runs: Sequence[Run]) -> Iterator[tuple[int, dict]]:
        if not runs:
            return
        from distributed import as_completed

        with dask_client(scheduler, workers, connect_timeout) as client:
            futures = {client.submit(run_one, run, pure=False): i for i, run in enumerate(runs)}
            for future in as_completed(futures):
                yield futures[future], future.result()

    return execute


class ProgressBar:
    """A one-line 'sweep [####----] 3/8 runs' bar on stderr, when asked or stderr is a terminal."""

    def __init__(self, total: int, enabled: bool | None = None) -> None:
        self.total = max(1, total)
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self.done = 0

    def advance(self) -> None:
        """One more run finished."""
        self.done += 1
        if self.enabled:
            filled = 25 * self.done // self.total
            sys.stderr.write(f"\rsweep [{'#' * filled}{'-' * (25 - filled)}] "
                             f"{self.done}/{self.total} runs")
            sys.stderr.flush()

    def close(self) -> None:
        """End the bar's line."""
        if self.enabled and self.done:
            sys.stderr.write("\n")
            sys.stderr.flush()
