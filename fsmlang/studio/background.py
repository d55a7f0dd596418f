"""The studio served from a background thread: for tests, benchmarks and notebooks."""

from __future__ import annotations

import contextlib
import socket
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path


@dataclass
class Running:
    """A studio being served: its base URL, token and application (`app.state.hub` its tabs)."""

    url: str
    token: str
    app: object

    def page(self, file: str | None = None) -> str:
        """The page's URL with the token (and the file to open)."""
        from urllib.parse import quote

        return f"{self.url}/?token={quote(self.token)}" + (f"&file={quote(file)}" if file else "")


@contextlib.contextmanager
def serving(root: str | Path, token: str = "studio-test-token", **options) -> Iterator[Running]:
    """Serve the studio for `root` on a free loopback port until the block ends (`options`: those
    of `create_app`)."""
    import uvicorn

    from .server import create_app, uvicorn_config

    # proto=IPPROTO_TCP: asyncio sets TCP_NODELAY only on such sockets; without it Nagle's algorithm
    # and delayed ACKs hold every keep-alive response back for 40 ms
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
    app = create_app(root, token, **options)
    server = uvicorn.Server(uvicorn_config(app))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + 30
    while not server.started:
        if time.monotonic() > deadline or not thread.is_alive():
            raise RuntimeError("the studio server did not start")
        time.sleep(0.02)
    try:
        yield Running(f"http://127.0.0.1:{port}", token, app)
    finally:
        for session in list(app.state.hub.sessions):
            session.stop()
        server.should_exit = True
        thread.join(10)
        sock.close()
