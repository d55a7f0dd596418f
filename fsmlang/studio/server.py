"""The studio's ASGI application (Starlette): the page, a JSON API, and one WebSocket per tab.

Every request passes `guards` (the token, the Host and the Origin) and then `requests.validated`
(every field's type and size) before any handler reads it; a refused request is answered 4xx with
its reason (on the WebSocket: an error message, the socket stays open). Quick answers (diagnostics,
formatting) run in a thread; checks, compositions and simulations run in worker processes
(`jobs.Job`), at most `max_workers` at once per server, that a newer request of the same kind, or
the tab's closing, kills.
"""

from __future__ import annotations

import asyncio
import json
import logging
import os
from importlib import resources
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.middleware import Middleware
from starlette.requests import ClientDisconnect, Request
from starlette.responses import FileResponse, JSONResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.websockets import WebSocket, WebSocketDisconnect

from . import analysis
from .animation import StudioAnimator
from .guards import COOKIE, HostGuard, TokenGuard
from .jobs import Job, warm_up
from .requests import MAX_BODY, MAX_SIM_STEPS, MAX_TEXT, SIM_TASKS, parse_json, seq_of, validated
from .workspace import Workspace, WorkspaceError

__all__ = ["COOKIE", "MAX_BODY", "MAX_SIM_STEPS", "MAX_TEXT", "SIM_TASKS", "create_app",
           "uvicorn_config"]

log = logging.getLogger(__name__)
MAX_WORKERS = max(2, os.cpu_count() or 2)  # worker processes at once per server, all tabs together


def static_dir() -> Path:
    """The page's files, shipped inside the package."""
    return Path(str(resources.files("fsmlang.studio").joinpath("static")))


class Run:
    """One requested job: waiting for a worker slot, then running in its process."""

    def __init__(self) -> None:
        self.job: Job | None = None
        self.task: asyncio.Task | None = None
        self.cancelled = False

    def cancel(self) -> None:
        """Kill the worker (its result is then "cancelled"), or stop waiting for a slot."""
        self.cancelled = True
        if self.job is not None:
            self.job.cancel()
        elif self.task is not None:
            self.task.cancel()


class Session:
    """One tab's WebSocket and its requested jobs, at most one of each kind."""

    def __init__(self, ws: WebSocket, hub: Hub) -> None:
        self.ws, self.hub = ws, hub
        self.runs: dict[str, Run] = {}
        self.tasks: set[asyncio.Task] = set()
        self.watching: str | None = None
        self.model_lts: dict | None = None
        self.animator: StudioAnimator | None = None
        self._send_lock = asyncio.Lock()

    @property
    def jobs(self) -> dict[str, Job]:
        """The jobs whose worker has started, by kind."""
        return {k: r.job for k, r in self.runs.items() if r.job is not None}

    async def send(self, message: dict) -> None:
        """Send one JSON message to the tab (dropped quietly when the tab has gone)."""
        async with self._send_lock:
            try:
                await self.ws.send_text(json.dumps(message, default=str))
            except (RuntimeError, WebSocketDisconnect):
                pass  # the tab closed meanwhile

    def start(self, kind: str, name: str, *args: Any, reply: dict, **kwargs: Any) -> None:
        """Run `analysis.<name>` in a worker once one of the server's slots is free, killing this
        session's previous job of `kind`."""
        self.stop(kind)
        run = self.runs[kind] = Run()

        async def on_event(item: dict) -> None:
            await self.send({**reply, "type": f"{kind}_event", "event": item})

        async def go() -> None:
            try:
                async with self.hub.slots:
                    if run.cancelled:
                        return
                    run.job = Job(name, *args, on_event=on_event, **kwargs)
                    status, value = await run.job.result()
            finally:
                if self.runs.get(kind) is run:
                    del self.runs[kind]
            if status == "cancelled":
                return
            if name == "model":  # the LTS a neighbourhood view is cut from, and the animator's
                ok = status == "done" and value.get("ok")
                self.model_lts = value["lts"] if ok else None
                self.animator = StudioAnimator(value["target"], value["lts"]) if ok else None
            await self.send({**reply, "type": kind, "status": status, "result": value})

        run.task = asyncio.create_task(go())
        self.tasks.add(run.task)
        run.task.add_done_callback(self.tasks.discard)

    def stop(self, kind: str | None = None) -> None:
        """Kill this session's job of `kind`, or all of them."""
        for k in [kind] if kind else list(self.runs):
            run = self.runs.pop(k, None)
            if run is not None:
                run.cancel()


class Hub:
    """The sessions, so that a save reaches the other tabs showing the same file, and the worker
    slots they share."""

    def __init__(self, max_workers: int = MAX_WORKERS) -> None:
        self.sessions: set[Session] = set()
        self.max_workers = max_workers
        self.slots = asyncio.Semaphore(max_workers)

    def workers(self) -> int:
        """How many worker processes are alive now, all tabs together."""
        return sum(job.running for s in self.sessions for job in s.jobs.values())

    async def saved(self, path: str, version: str, by: str | None) -> None:
        """Tell every tab showing `path` that it was saved (by the tab whose session id is `by`)."""
        for s in list(self.sessions):
            if s.watching == path:
                await s.send({"type": "file_changed", "path": path, "version": version, "by": by})


async def _body(request: Request, kind: str) -> dict:
    """The validated fields of a request's JSON body, read no further than MAX_BODY bytes (the
    declared Content-Length first, then the bytes as they arrive)."""
    declared = request.headers.get("content-length", "")
    if declared.isdigit() and int(declared) > MAX_BODY:
        raise WorkspaceError(f"a request of {int(declared):,} bytes is too big (at most "
                             f"{MAX_BODY:,})", 413)
    chunks, total = [], 0
    try:
        async for chunk in request.stream():
            total += len(chunk)
            if total > MAX_BODY:
                raise WorkspaceError(f"a request of more than {MAX_BODY:,} bytes is too big", 413)
            chunks.append(chunk)
    except ClientDisconnect:
        raise WorkspaceError("the request ended before its body") from None
    return validated(kind, parse_json(b"".join(chunks)))


async def _quick(fn, *args: Any) -> Any:
    """`fn(*args)` in a thread; a spec too deep or too big for the analysis is a 422 answer."""
    try:
        return await asyncio.to_thread(fn, *args)
    except RecursionError:
        raise WorkspaceError("the spec is nested too deeply for fsmlang to analyse", 422) from None
    except MemoryError:
        raise WorkspaceError("the spec is too big to analyse in this machine's memory", 422) from None


def uvicorn_config(app: Starlette, **kwargs: Any):
    """uvicorn's configuration for the studio: WebSocket messages capped at MAX_BODY."""
    import uvicorn

    return uvicorn.Config(app, log_level="warning", ws="websockets-sansio", lifespan="off",
                          ws_max_size=MAX_BODY, **kwargs)


def create_app(root: str | Path, token: str, host: str = "127.0.0.1",
               max_workers: int = MAX_WORKERS) -> Starlette:
    """The studio for the spec files under `root`, guarded by `token`, served on `host`."""
    workspace = Workspace(root)
    warm_up()
    hub = Hub(max_workers)
    static = static_dir()

    async def refused(request: Request, exc: Exception) -> Response:
        assert isinstance(exc, WorkspaceError)
        return JSONResponse({"error": str(exc)}, status_code=exc.status)

    async def bug(request: Request, exc: Exception) -> Response:
        log.error("studio: internal error on %s", request.url.path, exc_info=exc)
        return JSONResponse({"error": f"internal error (a bug in fsmlang): "
                                      f"{type(exc).__name__}: {str(exc)[:500]}"}, status_code=500)

    # every route sits behind the guards; a WorkspaceError anywhere is a JSON answer with its status
    routes = [*_page_routes(static, token), *_file_routes(workspace, hub), *_analysis_routes(),
              WebSocketRoute("/ws", _socket_endpoint(hub))]
    app = Starlette(routes=routes, middleware=[Middleware(HostGuard, bound_host=host),
                                               Middleware(TokenGuard, token=token)],
                    exception_handlers={WorkspaceError: refused, Exception: bug})
    app.state.hub = hub  # the open tabs and their jobs (tests look at them)
    return app


def _page_routes(static: Path, token: str) -> list:
    """The page (which sets the token cookie) and its static files."""
    async def index(request: Request) -> Response:
        response = FileResponse(static / "index.html", headers={"Cache-Control": "no-store"})
        response.set_cookie(COOKIE, token, httponly=True, samesite="strict")
        return response

    return [Route("/", index), Mount("/static", StaticFiles(directory=static), name="static")]


def _file_routes(workspace: Workspace, hub: Hub) -> list:
    """The workspace's files: the list, reading one, and saving one (409 with the disk's text when
    it changed since the page read it; the other tabs are told of a save)."""
    async def files(request: Request) -> Response:
        return JSONResponse({"root": workspace.root.name, "files": workspace.files(),
                             "initial": workspace.initial})

    async def read_file(request: Request) -> Response:
        path = request.query_params.get("path", "")
        text, version = workspace.read(path)
        return JSONResponse({"path": path, "text": text, "version": version})

    async def write_file(request: Request) -> Response:
        body = await _body(request, "save")
        saved = workspace.write(body["path"], body["text"], body["base"], body["force"])
        if not saved.ok:
            return JSONResponse({"ok": False, "version": saved.version, "text": saved.text},
                                status_code=409)
        await hub.saved(body["path"], saved.version, body["session"])
        return JSONResponse({"ok": True, "version": saved.version})

    return [Route("/api/files", files),
            Route("/api/file", read_file, methods=["GET"]),
            Route("/api/file", write_file, methods=["PUT"])]


def _analysis_routes() -> list:
    """The quick answers on a posted spec text: diagnostics, formatting, the syntax tables, and the
    generated controller module (422 with the rendered messages when the spec is refused)."""
    async def diagnostics(request: Request) -> Response:
        body = await _body(request, "diagnostics")
        return JSONResponse(await _quick(analysis.diagnose, body["text"]))

    async def format_text(request: Request) -> Response:
        body = await _body(request, "format")
        return JSONResponse(await _quick(analysis.format_text, body["text"]))

    async def syntax(request: Request) -> Response:
        return JSONResponse(analysis.syntax())

    async def controller(request: Request) -> Response:
        from ..diagnostics import FsmlangError, UsageError, render

        body = await _body(request, "controller")
        try:
            name, code = await _quick(analysis.controller_module, body["text"], body["target"],
                                      body["path"] or "<studio>")
        except FsmlangError as e:
            return JSONResponse({"error": "\n".join(render(d) for d in e.diagnostics)}, 422)
        except UsageError as e:
            return JSONResponse({"error": str(e)}, 422)
        return Response(code, media_type="text/x-python",
                        headers={"Content-Disposition": f'attachment; filename="{name}"'})

    return [Route("/api/diagnostics", diagnostics, methods=["POST"]),
            Route("/api/format", format_text, methods=["POST"]),
            Route("/api/syntax", syntax),
            Route("/api/controller", controller, methods=["POST"])]


def _socket_endpoint(hub: Hub):
    """The WebSocket of one tab: its requests dispatched in turn, its work stopped when it closes."""
    async def socket(ws: WebSocket) -> None:
        await ws.accept()
        session = Session(ws, hub)
        hub.sessions.add(session)
        try:
            while True:
                message = await ws.receive()
                if message["type"] == "websocket.disconnect":
                    break
                if message.get("text") is None:
                    await session.send({"type": "error", "message": "send JSON text, not binary"})
                    continue
                try:
                    request = parse_json(message["text"])
                except WorkspaceError as e:
                    await session.send({"type": "error", "message": str(e)})
                    continue
                await _dispatch(session, request)
        except WebSocketDisconnect:
            pass
        finally:  # a closed tab stops its work
            hub.sessions.discard(session)
            session.stop()

    return socket


async def _dispatch(session: Session, m: Any) -> None:
    """One WebSocket request: run it, or say why it is refused (the socket stays open either way)."""
    kind = m.get("type") if isinstance(m, dict) else None
    reply = {"seq": seq_of(m)}
    shown = kind if isinstance(kind, str) and len(kind) <= 100 else None
    try:
        r = validated(kind, m)
        if kind == "diagnose":
            result = await _quick(analysis.diagnose, r["text"])
            await session.send({**reply, "type": "diagnose", "result": result})
        elif kind == "check":
            session.start("check", "check", r["text"], reply=reply)
        elif kind == "model":
            session.start("model", "model", r["text"], r["target"], reply=reply)
        elif kind == "minimised":
            session.start("minimised", "minimised_dot", r["text"], r["target"], reply=reply)
        elif kind == "neighbourhood":
            if session.model_lts is None:
                raise WorkspaceError("no model is loaded yet")
            result = await _quick(analysis.neighbourhood_dot, session.model_lts, r["focus"] or [])
            await session.send({**reply, "type": "neighbourhood", "result": result})
        elif kind == "animate":
            if session.animator is None:
                raise WorkspaceError("no model is loaded yet")
            result = session.animator.do(r["op"], r["choice"], r["actions"])
            await session.send({**reply, "type": "animate", "result": result})
        elif kind == "simulate":
            if r["use_spec"] and r["text"] is None:
                raise WorkspaceError("the request has no spec text")
            robots = None if r["task"] == "soccer" else r["robots"]
            session.start("sim", "simulate", r["task"], r["text"] if r["use_spec"] else None,
                          robots, r["steps"], r["seed"], reply=reply)
        elif kind == "stop":
            session.stop(r["what"])
        elif kind == "watch":
            session.watching = r["path"]
    except WorkspaceError as e:
        await session.send({**reply, "type": "error", "request": shown, "message": str(e)})
    except Exception as e:  # a bug: said on the socket and logged, the tab's socket stays open
        log.error("studio: internal error on a %s request", shown, exc_info=e)
        await session.send({**reply, "type": "error", "request": shown,
                            "message": f"internal error (a bug in fsmlang): {type(e).__name__}: "
                                       f"{str(e)[:500]}"})
