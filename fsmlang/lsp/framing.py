"""LSP's base protocol (`Content-Length` headers, then a JSON body) read so that no input stops it.

pygls's own loop (`pygls.io_.run_async`) never answers again after one framing error: a bad or
missing length leaves the body to be read as the next header line, and so on forever; a length of
10^11 is allocated at once. `run_framed` replaces it at pygls's public seam (`start_io`): after a
bad header or a body that is not JSON it logs why, answers a JSON-RPC parse error where a body was
framed (JSON-RPC 2.0 §5.1, id null), and resynchronises on the next `Content-Length` header found
in the stream, even one glued to the end of a broken body. Memory is bounded: a length past
`MAX_MESSAGE` is refused without reading it whole, and garbage is scanned, never accumulated.
"""

from __future__ import annotations

import json
import logging
import re
import threading
from collections.abc import Awaitable, Callable
from typing import Any

log = logging.getLogger(__name__)

MAX_MESSAGE = 256 * 2 ** 20  # [bytes] the longest body read (a 7 MB spec is about 8 MB of JSON)
MAX_HEADER = 8192  # [bytes] of one header block
CHUNK = 1 << 16  # [bytes] read at a time
_HEADER = re.compile(rb"content-length[ \t]*:", re.IGNORECASE)
_END = re.compile(rb"\r?\n\r?\n")
PARSE_ERROR, INVALID_REQUEST = -32700, -32600


class FrameReader:
    """The bodies of the LSP messages in a byte stream; `next()` returns one body, a string saying
    why the stream was not a message there (then it has skipped past it), or None at the end."""

    def __init__(self, read_some: Callable[[], Awaitable[bytes]], max_message: int = MAX_MESSAGE):
        self._read_some = read_some
        self.max_message = max_message
        self._buf = bytearray()
        self._eof = False

    async def _fill(self) -> bool:
        """Append the next bytes of the stream; False at its end."""
        if self._eof:
            return False
        data = await self._read_some()
        if not data:
            self._eof = True
            return False
        self._buf += data
        return True

    def unread(self, data: bytes) -> None:
        """Put bytes back at the front of the stream (the next message glued to a broken body)."""
        self._buf[:0] = data

    async def next(self) -> bytes | str | None:
        """The next body, a reason (str) for skipped bytes, or None when the stream has ended."""
        skipped = 0
        while True:  # find a header
            m = _HEADER.search(self._buf)
            if m is not None:
                break
            keep = min(len(self._buf), len(b"content-length") + 2)  # a header cut in two
            skipped += len(self._buf) - keep
            del self._buf[:len(self._buf) - keep]
            if not await self._fill():
                left = skipped + len(self._buf.strip())
                self._buf.clear()
                return f"{left} bytes at the end are not a message" if left else None
        start = m.start()
        garbage = bytes(self._buf[:start])
        skipped += len(_other_headers(garbage))
        while True:  # the header block's end
            end = _END.search(self._buf, m.end())
            if end is not None and end.start() - start <= MAX_HEADER:
                break
            if len(self._buf) - start > MAX_HEADER or not await self._fill():
                del self._buf[:m.end()]
                return "a header block without its end (an empty line)"
        header = bytes(self._buf[start:end.start()])
        del self._buf[:end.end()]
        value = header[m.end() - start:].split(b"\n", 1)[0].strip()
        if not value.isdigit():
            return f"Content-Length {value[:40]!r} is not a number of bytes"
        length = int(value)
        if length > self.max_message:
            return f"Content-Length {length:,} is past the limit of {self.max_message:,} bytes"
        while len(self._buf) < length:
            if not await self._fill():
                return f"the stream ended {length - len(self._buf):,} bytes short of a message"
        body = bytes(self._buf[:length])
        del self._buf[:length]
        if skipped:
            log.warning("fsmlang lsp: skipped %d bytes that were not a message", skipped)
        return body


def _other_headers(data: bytes) -> bytes:
    """`data` without the header lines (`Name: value`) and blank lines a message may start with."""
    return re.sub(rb"(?m)^[A-Za-z][A-Za-z0-9-]*[ \t]*:[^\r\n]*\r?$\n?|^\r?\n", b"", data).strip()


def decode(body: bytes, reader: FrameReader) -> tuple[Any, str | None]:
    """(the JSON value of a body, None), or (None, why it is not JSON).

    A body whose length was declared too long holds the start of the next message (whole, or the
    first bytes of its header): that is put back, and the JSON before it read. A length declared
    longer than all the bytes that follow waits for them, as the protocol says it must.
    """
    try:
        return json.loads(body), None
    except RecursionError:
        return None, "the message is nested too deeply"
    except ValueError as e:  # JSONDecodeError, bad UTF-8, a number of 5000 digits
        why = str(e)[:200]
    glued = _HEADER.search(body)
    if glued is not None:
        reader.unread(body[glued.start():])
        try:
            return json.loads(body[:glued.start()]), None
        except (ValueError, RecursionError):
            pass
    else:  # the body may end in the first bytes of the next header: put them back too
        reader.unread(body[len(body) - _header_prefix(body):])
    return None, why


def _header_prefix(body: bytes) -> int:
    """The length of the longest end of `body` that starts a `Content-Length:` header."""
    name = b"content-length:"
    tail = body[-len(name):].lower()
    return next((k for k in range(len(tail), 0, -1) if name.startswith(tail[-k:])), 0)


def _notification_as_request(value: dict) -> bool:
    """Whether a message with an id names an LSP notification (which pygls would never answer)."""
    from lsprotocol.types import METHOD_TO_TYPES

    method, rid = value.get("method"), value.get("id")
    if not isinstance(method, str) or rid is None or isinstance(rid, bool) or \
            not isinstance(rid, (int, str)):
        return False
    types = METHOD_TO_TYPES.get(method)
    return (types is not None and types[1] is None) or method == "exit"


async def run_framed(stop_event: threading.Event, reader: FrameReader, protocol,
                     error_handler: Callable[[Exception, type], Any] | None = None) -> None:
    """pygls's message loop, reading with `reader`: every message handled, every error answered or
    logged, and the loop goes on until the stream ends or the server stops."""
    from lsprotocol.types import ResponseError
    from pygls.exceptions import JsonRpcException
    from pygls.protocol import JsonRPCProtocol

    while not stop_event.is_set():
        body = await reader.next()
        if body is None:
            break
        if isinstance(body, str):
            log.warning("fsmlang lsp: framing error: %s; reading on from the next header", body)
            continue
        value, why = decode(body, reader)
        if why is not None or not isinstance(value, dict):
            code = PARSE_ERROR if why is not None else INVALID_REQUEST
            message = f"parse error: {why}" if why is not None else \
                "invalid request: a message must be a JSON object"
            log.warning("fsmlang lsp: %s", message)
            protocol._send_response(None, error=ResponseError(code=code, message=message))
            continue
        if _notification_as_request(value):  # JSON-RPC: every request gets its answer
            protocol._send_response(value["id"], error=ResponseError(
                code=INVALID_REQUEST, message=f"{value['method']} is a notification, not a request"))
            continue
        try:
            message = protocol.structure_message(value)
            if not hasattr(message, "jsonrpc"):  # a dict pygls could not read as a message
                if "id" in value and value.get("id") is not None and "method" in value:
                    protocol._send_response(value["id"], error=ResponseError(
                        code=INVALID_REQUEST, message="invalid request"))
                log.warning("fsmlang lsp: not a JSON-RPC %s message: ignored", JsonRPCProtocol.VERSION)
                continue
            protocol.handle_message(message)
        except Exception as exc:  # noqa: BLE001 - one bad message never stops the session
            log.exception("fsmlang lsp: unable to handle a message")
            if error_handler is not None:
                error_handler(exc, JsonRpcException)
