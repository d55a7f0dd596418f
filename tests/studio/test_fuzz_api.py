"""Issue 28 §8: the studio's HTTP and WebSocket API fuzzed on loopback: no request ends in a 500,
an internal error, a closed socket or a hang.

Bounded here (a few dozen examples each); `FSMLANG_SERVER_FUZZ=N` runs N examples of each at length
and prints the tally (`pytest -s tests/studio/test_fuzz_api.py`).
"""

from __future__ import annotations

import collections
import json
import os
import urllib.error
import urllib.request

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fsmlang.studio.background import serving
from fsmlang.studio.requests import REQUESTS

EXAMPLES = int(os.environ.get("FSMLANG_SERVER_FUZZ", "0")) or 40
FUZZ = settings(max_examples=EXAMPLES, deadline=None, database=None,
                suppress_health_check=list(HealthCheck))
TIMEOUT = 60  # [s] an answer later than this is a hang
TALLY: collections.Counter = collections.Counter()

SPECS = ["P = (a -> P).\n", "P = (a -> b -> STOP).\n", "range R = 0..2\nP = P[0],\n"
         "P[i:R] = (up -> P[(i + 1) % 3]).\n", "||S = (x:P || y:P).\nP = (go -> P).\n"]
FIELDS = sorted({f for fields in REQUESTS.values() for f in fields} | {"type", "seq"})
json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-2 ** 70, 2 ** 70) | st.floats() | st.text(max_size=30),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner,
                                                                 max_size=4),
    max_leaves=12)
texts = st.sampled_from(SPECS + ["P = (a\ud800 -> P).\n", "\udfff"]) | st.text(max_size=80) | \
    st.builds(lambda s, cut: s[:cut], st.sampled_from(SPECS), st.integers(0, 40))
field_values = {"text": texts, "path": st.sampled_from(["new.fsp", "a/b.fsp", "../x.fsp", "x.txt",
                                                        "é" * 300 + ".fsp", ""]) | st.text(max_size=20),
                "task": st.sampled_from(["foraging", "soccer", "formation", "golf"]),
                "op": st.sampled_from(["reset", "back", "step", "walk", "fly"]),
                "steps": st.integers(-5, 60), "robots": st.integers(-1, 6),
                "actions": st.lists(st.sampled_from(["a", "b", "go", "x.go", "up"]), max_size=5)}


def _value(field: str):
    return field_values.get(field, json_values) | json_values


@st.composite
def messages(draw) -> dict:
    """A request of a known kind with some of its fields (well or ill typed) and some junk."""
    kind = draw(st.sampled_from(sorted(REQUESTS) + ["nope"]) | json_values)
    message = {"type": kind}
    for field in draw(st.lists(st.sampled_from(FIELDS), max_size=6, unique=True)):
        message[field] = draw(_value(field))
    return message


@pytest.fixture(scope="module")
def studio(tmp_path_factory):
    root = tmp_path_factory.mktemp("studio")
    (root / "new.fsp").write_text(SPECS[0])
    with serving(root) as running:
        yield running
    if os.environ.get("FSMLANG_SERVER_FUZZ"):
        print(f"\nstudio fuzz tally: {dict(TALLY)}")


def _http(studio, method: str, path: str, body: bytes | None, headers: dict) -> tuple[int, bytes]:
    req = urllib.request.Request(f"{studio.url}{path}", data=body, method=method,
                                 headers={"X-Studio-Token": studio.token, **headers})
    try:
        with urllib.request.urlopen(req, timeout=TIMEOUT) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


ROUTES = ["/api/diagnostics", "/api/format", "/api/controller", "/api/file", "/api/files",
          "/api/syntax", "/api/file?path=new.fsp", "/api/file?path=%2E%2E/x.fsp", "/ws", "/nope"]


@FUZZ
@given(method=st.sampled_from(["GET", "POST", "PUT", "DELETE", "PATCH"]),
       path=st.sampled_from(ROUTES), body=messages().map(json.dumps) | st.binary(max_size=200),
       origin=st.sampled_from([None, "same", "http://evil.example", "null"]))
def test_http_requests_are_answered_without_an_internal_error(studio, method, path, body, origin):
    headers = {"Content-Type": "application/json"}
    if origin is not None:
        headers["Origin"] = studio.url if origin == "same" else origin
    data = body.encode() if isinstance(body, str) else body  # (json.dumps: ASCII, \ud800 escaped)
    status, raw = _http(studio, method, path, None if method == "GET" else data, headers)
    TALLY[f"http {status // 100}xx"] += 1
    assert status < 500, raw[:500]
    if 400 <= status < 500 and raw.startswith(b"{"):
        assert json.loads(raw)["error"]


@FUZZ
@given(batch=st.lists(messages().map(json.dumps) | st.text(max_size=40), min_size=1, max_size=5))
def test_socket_messages_are_answered_and_the_socket_stays_open(studio, batch):
    from websockets.sync.client import connect

    with connect(studio.url.replace("http", "ws") + f"/ws?token={studio.token}") as ws:
        for m in batch:
            ws.send(m)
        ws.send(json.dumps({"type": "diagnose", "seq": "probe", "text": "P = STOP.\n"}))
        seen = []
        while True:  # every answer up to the probe's: none an internal error
            m = json.loads(ws.recv(timeout=TIMEOUT))
            seen.append(m)
            assert "internal error" not in json.dumps(m), m
            if m.get("seq") == "probe" and m["type"] == "diagnose":
                break
    TALLY["socket batches"] += 1
    TALLY["socket messages"] += len(batch)
    TALLY["socket refusals"] += sum(m["type"] == "error" for m in seen)
