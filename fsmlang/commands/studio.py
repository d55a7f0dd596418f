"""`fsmlang studio [PATH]`: the local web studio (edit, check, draw, animate, simulate) for PATH's specs.

Binds to 127.0.0.1 with a fresh random token in the URL, as Jupyter does; another --host needs an
explicit --token, since anyone who can reach the port could otherwise read and write the specs.
"""

from __future__ import annotations

import argparse
import sys

LOOPBACK = ("127.0.0.1", "localhost", "::1")


def register(parser: argparse.ArgumentParser) -> None:
    """The verb's arguments."""
    parser.add_argument("path", metavar="PATH", nargs="?", default=".",
                        help="a spec file or a folder of specs (default: the current folder)")
    parser.add_argument("--host", default="127.0.0.1",
                        help="address to listen on (default 127.0.0.1; others need --token)")
    parser.add_argument("--port", type=int, default=0,
                        help="port to listen on (default: a free one)")
    parser.add_argument("--token", help="the access token (default: a random one)")
    parser.add_argument("--no-browser", action="store_true", help="do not open a browser")


def studio_url(host: str, port: int, token: str, initial: str | None = None) -> str:
    """The URL a person opens: the page with its token (and the file to show first)."""
    from urllib.parse import quote

    shown = f"[{host}]" if ":" in host else host
    url = f"http://{shown}:{port}/?token={quote(token)}"
    return url + (f"&file={quote(initial)}" if initial else "")


def run(args: argparse.Namespace) -> int:
    """Serve the studio until interrupted; exit 0, or 2 on a bad PATH, host or port."""
    import secrets
    import socket

    from ..diagnostics import UsageError
    from ..studio.workspace import Workspace, WorkspaceError

    if args.host not in LOOPBACK and not args.token:
        raise UsageError(f"--host {args.host} lets other machines in: give an explicit --token")
    if args.token is not None and len(args.token) < 8:
        raise UsageError("--token must have at least 8 characters")
    if not 0 <= args.port <= 65535:
        raise UsageError(f"--port must be from 0 to 65535, got {args.port}")
    try:
        workspace = Workspace(args.path)
    except WorkspaceError as e:
        raise UsageError(str(e)) from None
    token = args.token or secrets.token_urlsafe(24)
    family = socket.AF_INET6 if ":" in args.host else socket.AF_INET
    # proto=IPPROTO_TCP: asyncio sets TCP_NODELAY only on such sockets; without it Nagle's algorithm
    # and delayed ACKs hold every keep-alive response back for 40 ms
    sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((args.host, args.port))
    except OSError as e:
        sock.close()
        raise UsageError(f"cannot listen on {args.host}:{args.port}: {e.strerror or e}") from None
    sock.listen(128)  # connections wait in the backlog until uvicorn accepts them: the URL works now
    port = sock.getsockname()[1]
    url = studio_url(args.host, port, token, workspace.initial)
    print(f"fsmlang studio: serving {workspace.root}\n    {url}\n(Ctrl-C to stop)", file=sys.stderr,
          flush=True)
    if not args.no_browser:
        import webbrowser

        webbrowser.open(url)
    serve(workspace.root if workspace.initial is None else workspace.root / workspace.initial,
          token, sock, args.host)
    return 0


def serve(root, token: str, sock, host: str = "127.0.0.1") -> None:
    """Run uvicorn on the already-bound socket until interrupted."""
    import uvicorn

    from ..studio.server import create_app, uvicorn_config

    config = uvicorn_config(create_app(root, token, host))
    try:
        uvicorn.Server(config).run(sockets=[sock])
    except KeyboardInterrupt:  # uvicorn shut down cleanly, then passes Ctrl-C on: that is the way out
        pass
    print("fsmlang studio: stopped", file=sys.stderr)
