"""Long work (checks, compositions, simulations) in worker processes that can be killed at once.

A thread cannot be stopped and would share the interpreter lock with the server; a process keeps
the event loop free and dies on cancel. Workers fork from a forkserver that has already imported
`fsmlang.studio.analysis`, so a job starts in milliseconds, not the seconds of a cold import.
"""

from __future__ import annotations

import asyncio
import multiprocessing
import traceback
from collections.abc import Awaitable, Callable
from typing import Any

_CONTEXT = None


def _context():
    """The forkserver context, its server preloaded with the analysis modules (made once)."""
    global _CONTEXT
    if _CONTEXT is None:
        ctx = multiprocessing.get_context("forkserver")
        ctx.set_forkserver_preload(["fsmlang.studio.analysis", "fsmlang.check", "fsmlang.sim"])
        _CONTEXT = ctx
    return _CONTEXT


def warm_up() -> None:
    """Start the forkserver now (it imports numpy and the checker, seconds on a busy machine), so
    that the page's first check does not wait for it."""
    import threading

    def start() -> None:
        from multiprocessing import forkserver

        _context()
        forkserver.ensure_running()

    threading.Thread(target=start, name="fsmlang-studio-forkserver", daemon=True).start()


def _entry(name: str, args: tuple, kwargs: dict, conn) -> None:
    """The worker's body: run `analysis.<name>`, sending ("event", x) for each emitted item, then
    ("done", result) or ("error", message); the message of a bug carries its traceback."""
    from ..diagnostics import FsmlangError, UsageError, render
    from . import analysis

    def emit(item: dict) -> None:
        conn.send(("event", item))

    fn = getattr(analysis, name)
    try:
        if name == "simulate":
            kwargs = {**kwargs, "emit": emit}
        conn.send(("done", fn(*args, **kwargs)))
    except FsmlangError as e:
        conn.send(("error", {"message": "\n".join(render(d) for d in e.diagnostics),
                             "diagnostics": [d.to_json() for d in e.diagnostics]}))
    except UsageError as e:
        conn.send(("error", {"message": str(e), "diagnostics": []}))
    except RecursionError:
        conn.send(("error", {"message": "the spec is nested too deeply for fsmlang to analyse",
                             "diagnostics": []}))
    except MemoryError:
        conn.send(("error", {"message": "out of memory: the state space is too big for this "
                                        "machine", "diagnostics": []}))
    except Exception:  # a bug: say so with the traceback, the server stays up
        conn.send(("error", {"message": "internal error (a bug in fsmlang):\n"
                                        + traceback.format_exc(), "diagnostics": []}))
    finally:
        conn.close()


class Job:
    """One piece of work in its own process; `result()` awaits it, `cancel()` kills it."""

    def __init__(self, name: str, *args: Any, on_event: Callable[[dict], Awaitable[None]] | None = None,
                 **kwargs: Any) -> None:
        ctx = _context()
        self.name = name
        self._recv, send = ctx.Pipe(duplex=False)
        self._proc = ctx.Process(target=_entry, args=(name, args, kwargs, send), daemon=True)
        self._on_event = on_event
        self._queue: asyncio.Queue = asyncio.Queue()
        self._loop = asyncio.get_running_loop()
        self._proc.start()
        send.close()  # the child holds the only writing end: EOF means it ended
        self._loop.add_reader(self._recv.fileno(), self._readable)
        self.cancelled = False

    def _readable(self) -> None:
        """Called by the event loop when the pipe has data or hit EOF (never blocks)."""
        try:
            msg = self._recv.recv()
        except (EOFError, OSError):
            msg = ("gone", None)
        if msg[0] in ("done", "error", "gone"):
            self._close_reader()
        self._queue.put_nowait(msg)

    def _close_reader(self) -> None:
        try:
            self._loop.remove_reader(self._recv.fileno())
        except (ValueError, OSError):
            pass

    async def result(self) -> tuple[str, Any]:
        """("done", value), ("error", {message, diagnostics}) or ("cancelled", None)."""
        while True:
            kind, value = await self._queue.get()
            if kind == "event":
                if self._on_event is not None:
                    await self._on_event(value)
                continue
            await asyncio.to_thread(self._proc.join, 5)
            self._recv.close()
            if kind == "gone":
                if self.cancelled:
                    return "cancelled", None
                return "error", {"message": f"the worker stopped (exit code {self._proc.exitcode})",
                                 "diagnostics": []}
            return kind, value

    @property
    def running(self) -> bool:
        """Whether the worker process is still alive."""
        return self._proc.is_alive()

    def cancel(self) -> None:
        """Kill the worker now; `result()` then answers ("cancelled", None)."""
        if self.cancelled:
            return
        self.cancelled = True
        if self._proc.is_alive():
            self._proc.kill()
