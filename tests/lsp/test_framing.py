"""Issue 28 §6: the language server recovers from any framing error, refuses an oversized length
without reading it, answers a JSON-RPC parse error for a framed body that is not JSON, and ignores
ill-typed settings with a warning."""

from __future__ import annotations

import asyncio
import json

import pytest

from fsmlang.lsp.framing import FrameReader, decode
from fsmlang.lsp.server import Settings

from .client import LspClient

PING = {"jsonrpc": "2.0", "id": 99, "method": "textDocument/documentSymbol",
        "params": {"textDocument": {"uri": "file:///nowhere/x.fsp"}}}


def frame(message: dict | bytes, length: int | None = None) -> bytes:
    body = message if isinstance(message, bytes) else json.dumps(message).encode()
    return b"Content-Length: %d\r\n\r\n" % (len(body) if length is None else length) + body


BODY = json.dumps({"jsonrpc": "2.0", "method": "$/noSuchNotification", "params": {}}).encode()
BROKEN = {  # what the stream holds before a good message; whether a parse error is answered
    "a length that is not a number": (b"Content-Length: abc\r\n\r\n" + BODY, False),
    "a negative length": (b"Content-Length: -5\r\n\r\n" + BODY, False),
    "a length too short": (frame(BODY, len(BODY) - 7), True),
    "random bytes": (bytes(range(256)) * 3 + b"\r\n\r\n\xff\xfe", False),
    "a body without its header": (BODY, False),
    "an empty body": (b"Content-Length: 0\r\n\r\n", True),
    "a header without its end": (b"Content-Length: 12\r\n" + b"X-Junk: y\r\n" * 1000, False),
    "an oversized length": (b"Content-Length: 100000000000\r\n\r\n" + BODY, False),
    "a body that is not an object": (frame(b"[1, 2, 3]"), True),
    "a body nested 100000 deep": (frame(b"[" * 100_000 + b"]" * 100_000), True),
    "bad UTF-8": (frame(b'{"jsonrpc": "2.0", "method": "\xff"}'), True),
    "a request with no jsonrpc": (frame({"id": 5, "method": "initialize"}), False),
}


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    """One server for the whole module: each case must leave it answering the next."""
    c = LspClient(cwd=tmp_path_factory.mktemp("lsp"))
    c.initialize()
    yield c
    assert c.close() == 0


def _answer(c: LspClient, rid) -> dict:
    return c._until(lambda m: m.get("id") == rid and "method" not in m, 60)


@pytest.mark.parametrize("case", list(BROKEN))
def test_the_server_answers_again_after_a_framing_error(client, case):
    raw, parse_error = BROKEN[case]
    client.proc.stdin.write(raw + frame(PING))
    client.proc.stdin.flush()
    if parse_error:
        error = _answer(client, None)["error"]
        assert error["code"] in (-32700, -32600) and error["message"]
    assert _answer(client, 99)["result"] == []  # an unknown document: no symbols, but an answer


def test_a_length_too_long_still_reads_the_message_and_the_next(client):
    first = dict(PING, id=41)
    client.proc.stdin.write(frame(first, len(json.dumps(first)) + 30) + frame(dict(PING, id=42)))
    client.proc.stdin.flush()
    assert _answer(client, 41)["result"] == [] and _answer(client, 42)["result"] == []


@pytest.mark.parametrize("options, key", [
    ({"maxStates": float("nan")}, "maxStates"), ({"maxStates": "lots"}, "maxStates"),
    ({"maxStates": 0}, "maxStates"), ({"staticDelay": float("inf")}, "staticDelay"),
    ({"exploreDelay": -1}, "exploreDelay"), ({"explore": "yes"}, "explore"),
    ({"fsmlang": {"maxStates": [1]}}, "maxStates")])
def test_an_ill_typed_option_is_ignored_with_a_warning(tmp_path, options, key):
    c = LspClient(cwd=tmp_path)
    try:
        result = c.initialize(options=options)
        assert "capabilities" in result
        note = c.wait_notification("window/logMessage", lambda p: key in p["message"], 30)
        assert note["type"] == 2 and f"ignored the setting {key}" in note["message"]
    finally:
        assert c.close() == 0


def test_settings_keep_their_values_past_a_bad_one():
    s = Settings()
    warnings = s.update({"maxStates": float("nan"), "staticDelay": 0.5, "explore": False})
    assert (s.max_states, s.static_delay, s.explore) == (100_000, 0.5, False)
    assert len(warnings) == 1 and "maxStates" in warnings[0]
    assert s.update({"maxStates": 1e3}) == [] and s.max_states == 1000


def _frames(data: bytes, max_message: int = 1 << 20, chunk: int = 7) -> list:
    """Everything a FrameReader returns for `data` fed `chunk` bytes at a time."""
    pieces = [data[i:i + chunk] for i in range(0, len(data), chunk)]

    async def read_some() -> bytes:
        return pieces.pop(0) if pieces else b""

    async def run() -> list:
        reader, out = FrameReader(read_some, max_message), []
        while (item := await reader.next()) is not None:
            out.append(decode(item, reader)[0] if isinstance(item, bytes) else "error")
            assert len(out) < 100
        return out

    return asyncio.run(run())


@pytest.mark.parametrize("chunk", [1, 7, 4096])
def test_the_reader_resynchronises_on_the_next_header_glued_to_garbage(chunk):
    good = {"jsonrpc": "2.0", "method": "m"}
    data = (frame(good) + b"Content-Length: x\r\n\r\n{garbage" + frame(good)
            + b"Content-Length: 99999999\r\n\r\n" + frame(good) + b"content-length:3\r\n\r\n[1]"
            + b"trailing")
    assert _frames(data, max_message=1000, chunk=chunk) == [good, "error", good, "error", good,
                                                            [1], "error"]


def test_an_oversized_length_is_refused_without_reading_its_body():
    calls = []

    async def read_some() -> bytes:
        calls.append(1)
        return b"Content-Length: 100000000000\r\n\r\n" if len(calls) == 1 else b""

    async def run():
        reader = FrameReader(read_some, 1000)
        return await reader.next(), len(reader._buf)

    why, buffered = asyncio.run(run())
    assert "past the limit" in why and buffered == 0 and len(calls) == 1



@pytest.mark.parametrize("method", ["$/cancelRequest", "textDocument/didOpen", "exit"])
def test_a_notification_sent_as_a_request_is_answered(client, method):
    client.send({"jsonrpc": "2.0", "id": 77, "method": method, "params": {"id": 1}})
    error = _answer(client, 77)["error"]
    assert error["code"] == -32600 and "is a notification" in error["message"]


@pytest.mark.parametrize("uri", ["file:///nowhere/x.fsp", "not a uri", "file:///dev/zero"])
def test_a_request_on_a_document_neither_open_nor_readable_answers_empty(client, uri):
    for method in ("textDocument/formatting", "textDocument/documentSymbol"):
        answer = client.request(method, {"textDocument": {"uri": uri},
                                         "options": {"tabSize": 4, "insertSpaces": True}})
        assert answer.get("result") in (None, []), answer
    failures = [m for m in client.notifications if m.get("method") == "window/logMessage"
                and " failed: " in m["params"]["message"]]
    assert not failures, failures
