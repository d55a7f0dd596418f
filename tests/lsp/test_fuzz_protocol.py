"""Issue 28 §8: the language server fuzzed over its real stdio: broken framing, and every method with
well- and ill-formed params, never end in an internal error, a lost session or a hang.

Bounded here (a few dozen examples each); `FSMLANG_SERVER_FUZZ=N` runs N examples of each at length
and prints the tally (`pytest -s tests/lsp/test_fuzz_protocol.py`).
"""

from __future__ import annotations

import collections
import json
import os
import threading

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from .client import LspClient

EXAMPLES = int(os.environ.get("FSMLANG_SERVER_FUZZ", "0")) or 30
# no shrinking: the one server lives through every example, so a failure is its history's
FUZZ = settings(max_examples=EXAMPLES, deadline=None, database=None, phases=[Phase.generate],
                suppress_health_check=list(HealthCheck))
TIMEOUT = 30  # [s] an answer later than this is a hang
TALLY: collections.Counter = collections.Counter()
HISTORY: collections.deque = collections.deque(maxlen=3)  # what was sent, for a failure's message
INTERNAL = -32603  # JSON-RPC's internal error: a bug in the server

SPEC = "const N = 2\nrange R = 0..N\nP = P[0],\nP[i:R] = (up -> P[(i + 1) % (N + 1)]).\n" \
       "||S = (a:P || b:P).\n"
METHODS = ["textDocument/hover", "textDocument/definition", "textDocument/references",
           "textDocument/documentSymbol", "workspace/symbol", "textDocument/completion",
           "textDocument/semanticTokens/full", "textDocument/formatting",
           "textDocument/rangeFormatting", "textDocument/codeAction", "workspace/executeCommand",
           "textDocument/didOpen", "textDocument/didChange", "textDocument/didClose",
           "workspace/didChangeConfiguration", "$/cancelRequest", "nonsense/method"]
json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-2 ** 40, 2 ** 40) | st.floats() | st.text(max_size=20),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=8), inner,
                                                                 max_size=3),
    max_leaves=10)
positions = st.fixed_dictionaries({"line": st.integers(-2, 8), "character": st.integers(-2, 40)}) \
    | json_values
texts = st.sampled_from([SPEC, "", "P = (a -> .\n", "\ud83d\ude00 P = STOP.\n"]) | st.text(max_size=60) \
    | st.builds(lambda cut: SPEC[:cut], st.integers(0, len(SPEC)))


@st.composite
def params(draw, uri: str) -> dict:
    """Params shaped like LSP's (the test document, positions, ranges, texts), fields often wrong."""
    doc = {"uri": draw(st.sampled_from([uri, "file:///nowhere/x.fsp", "not a uri"]) | json_values),
           "version": draw(st.integers(-1, 10 ** 6) | json_values),
           "text": draw(texts), "languageId": "fsp"}
    out = {"textDocument": doc, "position": draw(positions),
           "range": {"start": draw(positions), "end": draw(positions)},
           "contentChanges": draw(st.lists(st.fixed_dictionaries({"text": texts}) | st.builds(
               lambda r, t: {"range": r, "text": t},
               st.fixed_dictionaries({"start": positions, "end": positions}), texts), max_size=3)),
           "context": {"diagnostics": [], "includeDeclaration": draw(st.booleans())},
           "options": {"tabSize": 4, "insertSpaces": True}, "query": draw(st.text(max_size=5)),
           "command": "fsmlang.targets", "arguments": draw(st.lists(json_values, max_size=2)),
           "settings": draw(json_values), "id": draw(json_values)}
    keep = draw(st.lists(st.sampled_from(sorted(out)), unique=True))
    return {k: out[k] for k in keep} if draw(st.booleans()) else out


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    folder = tmp_path_factory.mktemp("lsp")
    (folder / "spec.fsp").write_text(SPEC)
    c = LspClient(cwd=folder)
    # the server logs each refused message to stderr, as editors show it: read it, or the pipe fills
    threading.Thread(target=lambda: collections.deque(c.proc.stderr, maxlen=50), daemon=True).start()
    c.initialize(folder, {"exploreDelay": 0.0, "maxStates": 2000})
    c.uri = c.open(folder / "spec.fsp")
    yield c
    assert c.close() == 0
    if os.environ.get("FSMLANG_SERVER_FUZZ"):
        print(f"\nlanguage server fuzz tally: {dict(TALLY)}")


def _probe(c: LspClient, sent) -> None:
    """The server still answers: a request after the fuzzed input gets its answer in time."""
    HISTORY.append(sent)
    try:
        answer = c.request("textDocument/documentSymbol", {"textDocument": {"uri": c.uri}}, TIMEOUT)
    except TimeoutError:
        raise AssertionError(f"a hang after {list(HISTORY)!r}") from None
    assert "result" in answer, answer


def _no_internal_errors(c: LspClient) -> None:
    """No logged failure of a handler, no internal-error diagnostic, among the notifications."""
    for m in c.notifications:
        p = m.get("params") or {}
        if m.get("method") == "window/logMessage":
            assert not (p["type"] == 1 and " failed: " in p["message"]), p["message"]
        if m.get("method") == "textDocument/publishDiagnostics":
            assert not [d for d in p["diagnostics"] if d.get("code") == "internal"], p
    c.notifications.clear()


def _frame(body: bytes, length: int | None = None) -> bytes:
    return b"Content-Length: %d\r\n\r\n" % (len(body) if length is None else length) + body


@FUZZ
@given(data=st.data())
def test_methods_with_any_params_answer_without_an_internal_error(client, data):
    method = data.draw(st.sampled_from(METHODS))
    p = data.draw(params(client.uri) | json_values)
    if data.draw(st.booleans()):
        answer = client.request(method, p, TIMEOUT)
        assert answer.get("error", {}).get("code") != INTERNAL, answer
        TALLY["requests answered with an error" if "error" in answer else "requests answered"] += 1
    else:
        client.notify(method, p)
        TALLY["notifications"] += 1
    _probe(client, (method, p))
    _no_internal_errors(client)


@FUZZ
@given(chunks=st.lists(
    st.binary(max_size=60)
    | st.builds(lambda b, d: _frame(b, max(0, len(b) + d)), st.binary(max_size=40),
                st.integers(-10, 0))
    | st.builds(lambda v: b"Content-Length: " + v + b"\r\n\r\n",
                st.binary(max_size=12).filter(lambda v: not v.strip().isdigit()))
    | st.just(b"Content-Length: 100000000000\r\n\r\n")
    | st.builds(lambda v: _frame(json.dumps(v).encode()), json_values), min_size=1, max_size=4))
def test_broken_framing_leaves_the_session_answering(client, chunks):
    # (a length longer than the bytes that follow waits for them, as the protocol says: not fuzzed)
    client.proc.stdin.write(b"".join(chunks) + b"\r\n\r\n")
    client.proc.stdin.flush()
    _probe(client, chunks)
    # the answers to the fuzzed frames (parse errors, id null) are read and let go
    client.notifications.clear()
    TALLY["framing batches"] += 1
    TALLY["framing chunks"] += len(chunks)
