"""The studio's ASGI application (Starlette): the page, a JSON API, and one WebSocket per tab.

Every request carries the access token (in the URL's `token`, a cookie set from it, or the
`X-Studio-Token` header), as Jupyter's server asks. Quick answers (diagnostics, formatting) run in a
thread; checks, compositions and simulations run in worker processes (`jobs.Job`) that a newer
request of the same kind, or the tab's closing, kills.
"""

from __future__ import annotations

import asyncio
import hmac
import json
from importlib import resources
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.middleware import Middleware
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, PlainTextResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.types import ASGIApp, Receive, Scope, Send
from starlette.websockets import WebSocket, WebSocketDisconnect

from . import analysis
from .animation import StudioAnimator
from .jobs import Job, warm_up
from .workspace import Workspace, WorkspaceError

COOKIE = "fsmlang_studio_token"
SIM_TASKS = ("foraging", "soccer", "formation")
MAX_SIM_STEPS = 20_000
MAX_TEXT = 4 * 1024 * 1024  # [characters] of a spec sent by the page


def static_dir() -> Path:
    """The page's files, shipped inside the package."""
    return Path(str(resources.files("fsmlang.studio").joinpath("static")))


class TokenGuard:
    """ASGI middleware: a request without the right token gets 403 (a WebSocket is closed)."""

    def __init__(self, app: ASGIApp, token: str) -> None:
        self.app, self.token = app, token

    def _token_of(self, scope: Scope) -> str:
        """The token a request carries: the URL's `token`, else the header or the cookie ('' if none)."""
        from urllib.parse import parse_qs

        query = parse_qs(scope.get("query_string", b"").decode("latin-1"))
        if query.get("token"):
            return query["token"][0]
        for name, value in scope.get("headers", []):
            if name == b"x-studio-token":
                return value.decode("latin-1")
            if name == b"cookie":
                for part in value.decode("latin-1").split(";"):
                    key, _, val = part.strip().partition("=")
                    if key == COOKIE:
                        return val
        return ""

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        if hmac.compare_digest(self._token_of(scope).encode(), self.token.encode()):
            await self.app(scope, receive, send)
            return
        if scope["type"] == "websocket":
            await send({"type": "websocket.close", "code": 4403})
            return
        response = PlainTextResponse("fsmlang studio: open the URL with its token (printed when "
                                     "the studio started)", status_code=403)
        await response(scope, receive, send)


class Session:
    """One tab's WebSocket and its running jobs, at most one of each kind."""

    def __init__(self, ws: WebSocket, hub: Hub) -> None:
        self.ws, self.hub = ws, hub
        self.jobs: dict[str, Job] = {}
        self.tasks: set[asyncio.Task] = set()
        self.watching: str | None = None
        self.model_lts: dict | None = None
        self.animator: StudioAnimator | None = None
        self._send_lock = asyncio.Lock()

    async def send(self, message: dict) -> None:
        """Send one JSON message to the tab (dropped quietly when the tab has gone)."""
        async with self._send_lock:
            try:
                await self.ws.send_text(json.dumps(message, default=str))
            except (RuntimeError, WebSocketDisconnect):
                pass  # the tab closed meanwhile

    def start(self, kind: str, name: str, *args: Any, reply: dict, **kwargs: Any) -> None:
        """Run `analysis.<name>` in a worker, killing this session's previous job of `kind`."""
        old = self.jobs.pop(kind, None)
        if old is not None:
            old.cancel()

        async def on_event(item: dict) -> None:
            await self.send({**reply, "type": f"{kind}_event", "event": item})

        job = Job(name, *args, on_event=on_event, **kwargs)
        self.jobs[kind] = job

        async def wait() -> None:
            status, value = await job.result()
            if self.jobs.get(kind) is job:
                del self.jobs[kind]
            if status == "cancelled":
                return
            if name == "model":  # the LTS a neighbourhood view is cut from, and the animator's
                ok = status == "done" and value.get("ok")
                self.model_lts = value["lts"] if ok else None
                self.animator = StudioAnimator(value["target"], value["lts"]) if ok else None
            await self.send({**reply, "type": kind, "status": status, "result": value})

        task = asyncio.create_task(wait())
        self.tasks.add(task)
        task.add_done_callback(self.tasks.discard)

    def stop(self, kind: str | None = None) -> None:
        """Kill this session's job of `kind`, or all of them."""
        for k in [kind] if kind else list(self.jobs):
            job = self.jobs.pop(k, None)
            if job is not None:
                job.cancel()


class Hub:
    """The sessions, so that a save reaches the other tabs showing the same file."""

    def __init__(self) -> None:
        self.sessions: set[Session] = set()

    async def saved(self, path: str, version: str, by: str | None) -> None:
        """Tell every tab showing `path` that it was saved (by the tab whose session id is `by`)."""
        for s in list(self.sessions):
            if s.watching == path:
                await s.send({"type": "file_changed", "path": path, "version": version, "by": by})


def _text_of(body: dict) -> str:
    """The spec text of a request, refused when missing or too big."""
    text = body.get("text")
    if not isinstance(text, str):
        raise WorkspaceError("the request has no spec text")
    if len(text) > MAX_TEXT:
        raise WorkspaceError(f"a spec of {len(text):,} characters is too big")
    return text


async def _json_body(request: Request) -> dict:
    """The request's JSON object, or WorkspaceError (400) saying why not."""
    try:
        body = await request.json()
    except (json.JSONDecodeError, UnicodeDecodeError):
        raise WorkspaceError("the request body is not JSON") from None
    if not isinstance(body, dict):
        raise WorkspaceError("the request body must be a JSON object")
    return body


def _int_in(value, name: str, low: int, high: int, default: int) -> int:
    """An integer parameter from the page, within [low, high]; `default` when not given."""
    if value is None or value == "":
        return default
    if isinstance(value, bool) or not isinstance(value, (int, str)):
        raise WorkspaceError(f"{name} must be an integer from {low} to {high}")
    try:
        number = int(value)
    except ValueError:
        raise WorkspaceError(f"{name} must be an integer from {low} to {high}") from None
    if not low <= number <= high:
        raise WorkspaceError(f"{name} must be an integer from {low} to {high}, got {number}")
    return number


def create_app(root: str | Path, token: str) -> Starlette:
    """The studio for the spec files under `root`, guarded by `token`."""
    workspace = Workspace(root)
    warm_up()
    hub = Hub()
    static = static_dir()

    async def on_error(request: Request, exc: Exception) -> Response:
        assert isinstance(exc, WorkspaceError)
        return JSONResponse({"error": str(exc)}, status_code=exc.status)

    # every route sits behind TokenGuard; a WorkspaceError anywhere is a JSON answer with its status
    routes = [*_page_routes(static, token), *_file_routes(workspace, hub), *_analysis_routes(),
              WebSocketRoute("/ws", _socket_endpoint(hub))]
    app = Starlette(routes=routes, middleware=[Middleware(TokenGuard, token=token)],
                    exception_handlers={WorkspaceError: on_error})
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
        text, version = workspace.read(request.query_params.get("path", ""))
        return JSONResponse({"path": request.query_params["path"], "text": text, "version": version})

    async def write_file(request: Request) -> Response:
        body = await _json_body(request)
        path = body.get("path")
        if not isinstance(path, str):
            raise WorkspaceError("the request names no file")
        saved = workspace.write(path, _text_of(body), body.get("base"), bool(body.get("force")))
        if not saved.ok:
            return JSONResponse({"ok": False, "version": saved.version, "text": saved.text},
                                status_code=409)
        await hub.saved(path, saved.version, body.get("session"))
        return JSONResponse({"ok": True, "version": saved.version})

    return [Route("/api/files", files),
            Route("/api/file", read_file, methods=["GET"]),
            Route("/api/file", write_file, methods=["PUT"])]


def _analysis_routes() -> list:
    """The quick answers on a posted spec text: diagnostics, formatting, the syntax tables, and the
    generated controller module (422 with the rendered messages when the spec is refused)."""
    async def diagnostics(request: Request) -> Response:
        text = _text_of(await _json_body(request))
        return JSONResponse(await asyncio.to_thread(analysis.diagnose, text))

    async def format_text(request: Request) -> Response:
        text = _text_of(await _json_body(request))
        return JSONResponse(await asyncio.to_thread(analysis.format_text, text))

    async def syntax(request: Request) -> Response:
        return JSONResponse(analysis.syntax())

    async def controller(request: Request) -> Response:
        from ..diagnostics import FsmlangError, UsageError, render

        body = await _json_body(request)
        text = _text_of(body)
        try:
            name, code = await asyncio.to_thread(
                analysis.controller_module, text, body.get("target") or None,
                str(body.get("path") or "<studio>"))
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
                try:
                    message = json.loads(await ws.receive_text())
                except json.JSONDecodeError:
                    await session.send({"type": "error", "message": "not JSON"})
                    continue
                if isinstance(message, dict):
                    await _dispatch(session, message)
        except WebSocketDisconnect:
            pass
        finally:  # a closed tab stops its work
            hub.sessions.discard(session)
            session.stop()

    return socket


async def _dispatch(session: Session, m: dict) -> None:
    """One WebSocket request: run it, or say why it is refused."""
    kind = m.get("type")
    reply = {"seq": m.get("seq")}
    try:
        if kind == "diagnose":
            result = await asyncio.to_thread(analysis.diagnose, _text_of(m))
            await session.send({**reply, "type": "diagnose", "result": result})
        elif kind == "check":
            session.start("check", "check", _text_of(m), reply=reply)
        elif kind == "model":
            session.start("model", "model", _text_of(m), m.get("target") or None, reply=reply)
        elif kind == "minimised":
            session.start("minimised", "minimised_dot", _text_of(m), str(m.get("target")),
                          reply=reply)
        elif kind == "neighbourhood":
            if session.model_lts is None:
                raise WorkspaceError("no model is loaded yet")
            focus = [int(s) for s in m.get("focus") or [] if isinstance(s, int)]
            result = await asyncio.to_thread(analysis.neighbourhood_dot, session.model_lts, focus)
            await session.send({**reply, "type": "neighbourhood", "result": result})
        elif kind == "animate":
            if session.animator is None:
                raise WorkspaceError("no model is loaded yet")
            result = session.animator.do(str(m.get("op")), m.get("choice"), m.get("actions"))
            await session.send({**reply, "type": "animate", "result": result})
        elif kind == "simulate":
            task = m.get("task")
            if task not in SIM_TASKS:
                raise WorkspaceError(f"unknown task {task!r}; choose one of {', '.join(SIM_TASKS)}")
            steps = _int_in(m.get("steps"), "steps", 1, MAX_SIM_STEPS, 1500)
            seed = _int_in(m.get("seed"), "seed", 0, 2**31 - 1, 0)
            robots = None if task == "soccer" else _int_in(m.get("robots"), "robots", 1, 200, 4)
            text = _text_of(m) if m.get("use_spec", True) else None
            session.start("sim", "simulate", task, text, robots, steps, seed, reply=reply)
        elif kind == "stop":
            session.stop(m.get("what") or None)
        elif kind == "watch":
            session.watching = m.get("path") if isinstance(m.get("path"), str) else None
        else:
            raise WorkspaceError(f"unknown request {kind!r}")
    except WorkspaceError as e:
        await session.send({**reply, "type": "error", "request": kind, "message": str(e)})
