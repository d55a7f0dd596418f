"""Issue 28 §5: the studio answers every bad request with a reason (4xx, or an error message on the
socket, which stays open), reads no more than its cap, serves only loopback hosts and its own origin,
shares a few worker processes among all tabs, and formats exactly as `fsmlang fmt` does."""

from __future__ import annotations

import contextlib
import http.client
import json
import socket as sockets
import threading
import time
from urllib.parse import quote

import pytest
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

from fsmlang.studio import server
from fsmlang.studio.background import serving

from .test_server import BIG, receive, request, socket

DEEP_SET = "set S = " + "{" * 170 + "a" + "}" * 170 + "\nP = (S -> P).\n"


def raw(studio, method: str, path: str, body: bytes | None = None, headers: dict | None = None):
    """(status, text) of a request with exactly these headers (Host included when given)."""
    host, port = studio.url.removeprefix("http://").split(":")
    conn = http.client.HTTPConnection(host, int(port), timeout=30)
    sep = "&" if "?" in path else "?"
    headers = {"Host": f"{host}:{port}", **(headers or {})}
    conn.putrequest(method, f"{path}{sep}token={studio.token}", skip_host=True,
                    skip_accept_encoding=True)
    for key, value in headers.items():
        conn.putheader(key, value)
    if body is not None and "Content-Length" not in headers:
        conn.putheader("Content-Length", str(len(body)))
    conn.endheaders(body)
    r = conn.getresponse()
    status, text = r.status, r.read().decode("utf-8", "replace")
    conn.close()
    return status, text


def _error(text: str) -> str:
    return json.loads(text)["error"]


@pytest.mark.parametrize("path, method, body", [
    ("/api/diagnostics", "POST", {"text": "P = (a\ud800 -> P).\n"}),
    ("/api/format", "POST", {"text": "\ud800"}),
    ("/api/file", "PUT", {"path": "new.fsp", "text": "P = STOP.\n// \udfff\n"}),
    ("/api/file", "PUT", {"path": "n\ud800ew.fsp", "text": "P = STOP.\n"}),
])
def test_a_lone_surrogate_is_refused_with_its_place(studio, workspace, path, method, body):
    status, answer = request(studio, path, body, method)
    assert status == 400 and "not Unicode text" in answer["error"], answer
    assert (workspace / "new.fsp").read_text() == ""


@pytest.mark.parametrize("name", ["x" * 300 + ".fsp", "dé/" * 1300 + "x.fsp"])
def test_a_name_too_long_for_the_file_system_is_refused(studio, name):
    status, answer = request(studio, f"/api/file?path={quote(name)}")
    assert status == 400 and "cannot be opened" in answer["error"], answer
    status, answer = request(studio, "/api/file", {"path": name, "text": "P = STOP.\n"}, "PUT")
    assert status == 400 and "cannot be opened" in answer["error"], answer


@pytest.mark.parametrize("body, why", [
    (b"[" * 100_000 + b"]" * 100_000, "nested too deeply"),
    (b'{"text": ' + b"9" * 5000 + b"}", "not JSON"),
    (b"\xff\xfe{}", "not JSON"),
    (b'{"text": 5}', "no spec text"),
    (b'[1, 2]', "must be a JSON object"),
])
def test_a_body_that_is_not_the_expected_json_is_400(studio, body, why):
    status, text = raw(studio, "POST", "/api/diagnostics", body,
                       {"Content-Type": "application/json"})
    assert status == 400 and why in _error(text), text


def test_deep_nesting_is_analysed_or_refused_with_its_place_never_a_500(studio):
    """170 braces are within the one nesting bound (fsmlang.nesting): analysed; past it, the
    positioned nesting error, as every verb gives it."""
    status, answer = request(studio, "/api/diagnostics", {"text": DEEP_SET}, "POST")
    assert status == 200, answer
    assert not [d for d in answer["diagnostics"] if d["severity"] == "error"], answer
    too_deep = "set S = " + "{" * 201 + "a" + "}" * 201 + "\nP = (S -> P).\n"
    status, answer = request(studio, "/api/diagnostics", {"text": too_deep}, "POST")
    assert status == 200, answer
    errors = [d for d in answer["diagnostics"] if d["severity"] == "error"]
    assert errors and "nested more than 200 levels deep" in errors[0]["message"], answer


@pytest.mark.parametrize("field, value, why", [
    ("path", ["a.fsp"], "path must be a file name"), ("force", "yes", "force must be true or false"),
    ("base", {"v": 1}, "base must be a name"), ("text", None, "no spec text")])
def test_every_save_field_is_checked(studio, workspace, field, value, why):
    body = {"path": "new.fsp", "text": "P = STOP.\n", field: value}
    status, answer = request(studio, "/api/file", body, "PUT")
    assert status == 400 and why in answer["error"], answer
    assert (workspace / "new.fsp").read_text() == ""


def test_a_read_only_file_is_not_replaced_by_a_save(studio, workspace):
    f = workspace / "new.fsp"
    f.chmod(0o444)
    status, answer = request(studio, "/api/file", {"path": "new.fsp", "text": "P = STOP.\n",
                                                   "force": True}, "PUT")
    assert status == 403 and "is read-only" in answer["error"] and f.read_text() == ""


def test_a_declared_length_over_the_cap_is_refused_before_reading(studio):
    status, text = raw(studio, "POST", "/api/diagnostics", b"",
                       {"Content-Length": str(10 ** 11), "Content-Type": "application/json"})
    assert status == 413 and "too big" in _error(text)


def test_a_streamed_body_is_counted_as_it_arrives(workspace, monkeypatch):
    monkeypatch.setattr(server, "MAX_BODY", 1 << 20)
    with serving(workspace) as studio:
        host, port = studio.url.removeprefix("http://").split(":")
        conn = sockets.create_connection((host, int(port)), timeout=30)
        conn.sendall(f"POST /api/diagnostics?token={studio.token} HTTP/1.1\r\nHost: {host}:{port}\r\n"
                     "Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n".encode())
        chunk = b"%x\r\n%s\r\n" % (65536, b" " * 65536)
        stop = threading.Event()

        def feed() -> None:  # a body that never ends: only counting it can answer
            try:
                while not stop.is_set():
                    conn.sendall(chunk)
            except OSError:
                pass

        sender = threading.Thread(target=feed, daemon=True)
        sender.start()
        try:
            head = conn.recv(4096).decode("latin-1")
        finally:
            stop.set()
            conn.close()
            sender.join(10)
        assert head.startswith("HTTP/1.1 413"), head


@pytest.mark.parametrize("host", ["evil.example", "evil.example:8888", "127.0.0.1.evil.example",
                                  "10.0.0.1", ""])
def test_a_host_other_than_loopback_or_the_bound_one_is_refused(studio, host):
    status, text = raw(studio, "GET", "/api/files", headers={"Host": host})
    assert status == 403 and "is not served here" in text


@pytest.mark.parametrize("host", ["localhost", "localhost:1234", "127.0.0.1", "[::1]:80"])
def test_loopback_hosts_are_served(studio, host):
    assert raw(studio, "GET", "/api/files", headers={"Host": host})[0] == 200


def test_a_cross_site_request_that_changes_state_is_refused(studio, workspace):
    body = json.dumps({"path": "new.fsp", "text": "P = STOP.\n", "force": True}).encode()
    status, text = raw(studio, "PUT", "/api/file", body, {"Origin": "http://evil.example"})
    assert status == 403 and "another site" in text and (workspace / "new.fsp").read_text() == ""
    assert raw(studio, "GET", "/api/files", headers={"Origin": "http://evil.example"})[0] == 200
    status, _ = raw(studio, "PUT", "/api/file", body, {"Origin": studio.url})
    assert status == 200 and (workspace / "new.fsp").read_text() == "P = STOP.\n"
    with pytest.raises(InvalidStatus, match="403"):
        with connect(studio.url.replace("http", "ws") + f"/ws?token={studio.token}",
                     origin="http://evil.example") as ws:
            ws.recv(timeout=5)
    with connect(studio.url.replace("http", "ws") + f"/ws?token={studio.token}",
                 origin=studio.url) as ws:
        ws.send(json.dumps({"type": "diagnose", "seq": 1, "text": "P = STOP.\n"}))
        assert receive(ws, "diagnose", 30)["result"]["ok"]


def test_the_bound_host_is_served(workspace):
    with serving(workspace, host="studio.lan") as studio:
        assert raw(studio, "GET", "/api/files", headers={"Host": "studio.lan:8888"})[0] == 200
        assert raw(studio, "GET", "/api/files", headers={"Host": "other.lan:8888"})[0] == 403


MODEL = "P = (a -> b -> P | c -> STOP).\n"


@pytest.mark.parametrize("message, why", [
    ({"type": "animate", "op": "walk", "actions": 5}, "actions must be a list"),
    ({"type": "animate", "op": "walk", "actions": [1, 2]}, "actions must be a list of action names"),
    ({"type": "animate", "op": 7}, "unknown animator request of type int"),
    ({"type": "animate", "op": "step", "choice": "x"}, "choice must be an integer"),
    ({"type": "neighbourhood", "focus": "0"}, "focus must be a list"),
    ({"type": "model", "text": "P = STOP.\n", "target": ["P"]}, "target must be a name"),
    ({"type": "minimised", "text": MODEL}, "names no target"),
    ({"type": "check", "text": "\ud800"}, "not Unicode text"),
    ({"type": "stop", "what": 3}, "unknown job of type int"),
    ({"type": "watch", "path": {"a": 1}}, "path must be a name"),
    ({"type": ["diagnose"]}, "unknown request of type list"),
    ({"type": "diagnose", "text": "P = STOP.\n", "seq": [1]}, None),  # answered, seq dropped
    ([1, 2, 3], "a request must be a JSON object"),
    ("[" * 100_000 + "]" * 100_000, "nested too deeply"),
    ("{not json", "not JSON"),
])
def test_every_socket_request_field_is_checked_and_the_socket_stays_open(studio, message, why):
    with socket(studio) as ws:
        ws.send(json.dumps({"type": "model", "seq": 1, "text": MODEL}))
        assert receive(ws, "model", 60)["status"] == "done"
        ws.send(message if isinstance(message, str) else json.dumps(message))
        answer = json.loads(ws.recv(timeout=30))
        if why is None:
            assert answer["type"] == "diagnose" and answer["seq"] is None
        else:
            assert answer["type"] == "error" and why in answer["message"], answer
        ws.send(json.dumps({"type": "animate", "seq": 2, "op": "walk", "actions": ["a", "b"]}))
        m = receive(ws, "animate", 30)
        assert m["seq"] == 2 and [p[0] for p in m["result"]["path"]] == ["a", "b"]
        ws.send(b"\x00binary")
        assert "not binary" in receive(ws, "error", 30)["message"]


def _wait(condition, what: str, timeout: float = 30) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, what
        time.sleep(0.02)


def test_the_tabs_share_a_capped_number_of_workers(workspace):
    with serving(workspace, max_workers=2) as studio:
        hub = studio.app.state.hub
        with contextlib.ExitStack() as stack:
            tabs = [stack.enter_context(socket(studio)) for _ in range(3)]
            for k, ws in enumerate(tabs):  # each tab asks for a long check and a long model
                ws.send(json.dumps({"type": "check", "seq": k, "text": BIG}))
                ws.send(json.dumps({"type": "model", "seq": k, "text": BIG}))
            _wait(lambda: sum(len(s.runs) for s in hub.sessions) == 6, "six jobs requested")
            _wait(lambda: hub.workers() == 2, "two workers started")
            assert sum(len(s.jobs) for s in hub.sessions) == 2  # the other four wait for a slot
            tabs[0].close()
            tabs[1].close()
            _wait(lambda: len(hub.sessions) == 1, "two tabs closed")
            (last,) = hub.sessions
            _wait(lambda: len(last.jobs) == 2 and hub.workers() == 2, "the last tab's jobs run")


@pytest.mark.parametrize("text", ["P = (a -> .\n", "P = (a -> P).\x00\n", "P = (a -> P)\n"])
def test_format_refuses_what_fmt_refuses(studio, text):
    from fsmlang.diagnostics import FsmlangError
    from fsmlang.syntax.layout import layout

    with pytest.raises(FsmlangError):
        layout(text.encode(), "<studio>")
    status, answer = request(studio, "/api/format", {"text": text}, "POST")
    assert status == 200 and not answer["ok"] and answer["diagnostics"][0]["severity"] == "error"


def test_format_is_fmt(studio):
    text = "\ufeffP=(a->P|b->STOP).\r\n||S=(P||P).\r\n"
    status, answer = request(studio, "/api/format", {"text": text}, "POST")
    from fsmlang.syntax.layout import layout

    assert status == 200 and answer == {"ok": True, "text": layout(text.encode(), "<studio>")[1]}
