"""The studio's gatekeeping ASGI middleware: the access token, and the Host and Origin checks.

Every request carries the access token (in the URL's `token`, a cookie set from it, or the
`X-Studio-Token` header), as Jupyter's server asks. Against DNS rebinding (a page on evil.example
whose name is made to point at 127.0.0.1) only the loopback names and the bound host are accepted
in `Host`; against cross-site requests a state-changing request or a WebSocket that carries an
`Origin` must come from the studio's own origin (a client that sends none is not a browser).
"""

from __future__ import annotations

import hmac
import ipaddress
from urllib.parse import parse_qs, urlsplit

from starlette.responses import PlainTextResponse
from starlette.types import ASGIApp, Receive, Scope, Send

COOKIE = "fsmlang_studio_token"
LOOPBACK_NAMES = frozenset({"localhost", "localhost.localdomain", "ip6-localhost"})
WILDCARD_HOSTS = frozenset({"", "0.0.0.0", "::"})  # bound to every address: any Host may be used
SAFE_METHODS = frozenset({"GET", "HEAD", "OPTIONS"})  # requests that change nothing


def _header(scope: Scope, name: bytes) -> str | None:
    """The first value of a request header, or None."""
    for key, value in scope.get("headers", []):
        if key == name:
            return value.decode("latin-1")
    return None


def host_name(host_header: str) -> str:
    """The host part of a `Host` header value (no port, no IPv6 brackets), lower case."""
    host = host_header.strip().lower()
    if host.startswith("["):
        return host[1:host.find("]")] if "]" in host else host[1:]
    return host.rsplit(":", 1)[0] if host.count(":") == 1 else host


def is_loopback(name: str) -> bool:
    """Whether a host name or address names this machine's loopback interface."""
    if name in LOOPBACK_NAMES or name.endswith(".localhost"):
        return True
    try:
        return ipaddress.ip_address(name).is_loopback
    except ValueError:
        return False


class TokenGuard:
    """ASGI middleware: a request without the right token gets 403 (a WebSocket is closed)."""

    def __init__(self, app: ASGIApp, token: str) -> None:
        self.app, self.token = app, token

    def _token_of(self, scope: Scope) -> str:
        """The token a request carries: the URL's `token`, else the header or the cookie ('' if none)."""
        query = parse_qs(scope.get("query_string", b"").decode("latin-1"))
        if query.get("token"):
            return query["token"][0]
        header = _header(scope, b"x-studio-token")
        if header is not None:
            return header
        for part in (_header(scope, b"cookie") or "").split(";"):
            key, _, val = part.strip().partition("=")
            if key == COOKIE:
                return val
        return ""

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        if hmac.compare_digest(self._token_of(scope).encode("utf-8", "replace"),
                               self.token.encode()):
            await self.app(scope, receive, send)
            return
        await refuse(scope, receive, send, "fsmlang studio: open the URL with its token (printed "
                                           "when the studio started)")


class HostGuard:
    """ASGI middleware: 403 for a `Host` that is neither loopback nor the bound host, and for a
    state-changing request or WebSocket whose `Origin` is not the studio's own."""

    def __init__(self, app: ASGIApp, bound_host: str = "127.0.0.1") -> None:
        self.app = app
        self.bound = host_name(bound_host) if bound_host not in WILDCARD_HOSTS else None
        self.any_host = bound_host in WILDCARD_HOSTS

    def host_allowed(self, host: str | None) -> bool:
        """Whether a request naming `host` (its Host header) may be served."""
        if host is None:
            return False
        name = host_name(host)
        return self.any_host or is_loopback(name) or name == self.bound

    def origin_allowed(self, scope: Scope, host: str) -> bool:
        """Whether the request's Origin (if any) is this studio's own scheme, host and port."""
        origin = _header(scope, b"origin")
        if origin is None:
            return True  # not sent by a browser: the token alone decides
        parts = urlsplit(origin.strip())
        want = "https" if scope.get("scheme") in ("https", "wss") else "http"
        return parts.scheme == want and parts.netloc.lower() == host.strip().lower()

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        host = _header(scope, b"host")
        if not self.host_allowed(host):
            await refuse(scope, receive, send, f"fsmlang studio: the host {host!r} is not served "
                                               "here; open the URL the studio printed")
            return
        changes = scope["type"] == "websocket" or scope.get("method", "GET") not in SAFE_METHODS
        if changes and not self.origin_allowed(scope, host):
            await refuse(scope, receive, send, "fsmlang studio: a request from another site's page "
                                               "is refused")
            return
        await self.app(scope, receive, send)


async def refuse(scope: Scope, receive: Receive, send: Send, message: str) -> None:
    """Answer 403 with `message`; a WebSocket is closed before it opens (the client sees 403)."""
    if scope["type"] == "websocket":
        await send({"type": "websocket.close", "code": 4403})
        return
    await PlainTextResponse(message, status_code=403)(scope, receive, send)
