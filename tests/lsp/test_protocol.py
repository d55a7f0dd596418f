"""`fsmlang lsp` driven over its real stdio JSON-RPC protocol, as an editor drives it."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from fsmlang.syntax.format import format_source

from .client import LspClient

ROOT = Path(__file__).resolve().parents[2]
LIB = """\
const N = 3
range R = 0..N
set Colours = {red, blue}

PHIL = (think -> sit -> eat -> arise -> PHIL).
FORK = (get -> put -> FORK).
"""
MAIN = """\
// uses PHIL from lib.fsp, which fsmlang does not import: `check` says it is undefined
||TABLE = (p:PHIL || f:FORK).
ROBOT = (on -> WANDER),
WANDER = (tick -> WANDER | off -> ROBOT).
"""
DEADLOCK = "P = (a -> b -> STOP).\n"


def pos(line: int, character: int) -> dict:
    return {"line": line, "character": character}


def doc(uri: str) -> dict:
    return {"textDocument": {"uri": uri}}


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("ws")
    (root / "lib.fsp").write_text(LIB)
    (root / "main.fsp").write_text(MAIN)
    (root / "deadlock.fsp").write_text(DEADLOCK)
    (root / "nested").mkdir()
    (root / "nested" / "more.lts").write_text("SPARE = (spin -> SPARE).\n")
    return root


@pytest.fixture(scope="module")
def client(folder):
    c = LspClient(cwd=folder)
    c.initialize(folder)
    yield c
    assert c.close() == 0


def check_json(path: Path) -> dict:
    """What `fsmlang check --format json` says of a file."""
    out = subprocess.run([sys.executable, "-m", "fsmlang.cli", "check", str(path), "--format", "json"],
                         capture_output=True, text=True, cwd=ROOT)
    return json.loads(out.stdout)["files"][0]


def test_initialize_advertises_every_feature(folder):
    c = LspClient(cwd=folder)
    caps = c.initialize(folder)["capabilities"]
    for provider in ("hoverProvider", "definitionProvider", "referencesProvider", "documentSymbolProvider",
                     "workspaceSymbolProvider", "documentFormattingProvider",
                     "documentRangeFormattingProvider", "completionProvider", "codeActionProvider",
                     "semanticTokensProvider", "executeCommandProvider"):
        assert caps.get(provider), provider
    assert "fsmlang.targets" in caps["executeCommandProvider"]["commands"]
    assert c.close() == 0


def test_a_spec_with_an_error_gets_checks_diagnostic_with_its_range_and_code(client, folder, tmp_path):
    bad = tmp_path / "bad.fsp"
    bad.write_text("P = (a -> P).\n||S = (P || Pq).\n")
    uri = client.open(bad)
    [d] = client.diagnostics(uri, 1)
    [expected] = check_json(bad)["diagnostics"]
    assert d["code"] == expected["code"] == "undefined"
    assert d["severity"] == 1 and d["source"] == "fsmlang"
    assert d["message"] == f"{expected['message']}\nhint: {expected['hint']}"
    assert d["range"] == {"start": pos(expected["line"] - 1, expected["column"] - 1),
                          "end": pos(expected["end_line"] - 1, expected["end_column"] - 1)}
    assert d["range"] == {"start": pos(1, 12), "end": pos(1, 14)}


def test_a_syntax_error_is_placed_as_check_places_it(client, tmp_path):
    bad = tmp_path / "dot.fsp"
    bad.write_text("P = (a -> P)\nQ = (b -> Q).\n")
    uri = client.open(bad)
    [d] = client.diagnostics(uri, 1)
    assert d["code"] == "syntax"
    assert d["message"] == "missing '.' at the end of the definition of P (found 'Q')"
    assert d["range"]["start"] == pos(0, 12)


def test_explored_checks_follow_the_static_ones(client, folder):
    uri = client.open(folder / "deadlock.fsp")
    static = client.diagnostics(uri, 1)
    assert static == []  # P itself is fine: the deadlock needs the search
    explored = client.diagnostics(uri, 1, lambda ds: bool(ds))
    codes = sorted(d["code"] for d in explored)
    assert codes == sorted(f["check"] for t in check_json(folder / "deadlock.fsp")["targets"]
                           for f in t["findings"])
    dead = next(d for d in explored if d["code"] == "deadlock")
    assert dead["message"] == "P: Trace to DEADLOCK:\n  a\n  b"


def test_hover_shows_a_process_its_states_transitions_and_alphabet(client, folder):
    uri = client.open(folder / "lib.fsp")
    client.diagnostics(uri, 1)
    h = client.result("textDocument/hover", {**doc(uri), "position": pos(4, 1)})
    text = h["contents"]["value"]
    assert text.startswith("**process PHIL**")
    assert "4 states, 4 transitions" in text
    assert "alphabet: {arise, eat, sit, think}" in text
    assert h["range"] == {"start": pos(4, 0), "end": pos(4, 4)}


def test_hover_shows_a_constant_and_a_range_their_values(client, folder):
    uri = client.open(folder / "lib.fsp")
    client.diagnostics(uri, 1)
    const = client.result("textDocument/hover", {**doc(uri), "position": pos(1, 14)})["contents"]["value"]
    assert "**const N**" in const and "value: `3`" in const
    rng = client.result("textDocument/hover", {**doc(uri), "position": pos(1, 7)})["contents"]["value"]
    assert "value: `0..3` (4 values)" in rng
    colours = client.result("textDocument/hover", {**doc(uri), "position": pos(2, 6)})["contents"]["value"]
    assert "value: `{red, blue}`" in colours


def test_hover_on_an_action_names_the_processes_that_share_it(client, tmp_path):
    spec = tmp_path / "share.fsp"
    spec.write_text("A = (go -> stop -> A).\nB = (go -> B).\nC = (other -> C).\n||S = (A || B || C).\n")
    uri = client.open(spec)
    client.diagnostics(uri, 1)
    text = client.result("textDocument/hover", {**doc(uri), "position": pos(1, 6)})["contents"]["value"]
    assert text == "**action go**\n\nin the alphabet of: A, B"
    client.wait_notification("window/logMessage", lambda p: p["message"].startswith(f"explored {uri}"))
    composite = client.result("textDocument/hover", {**doc(uri), "position": pos(3, 2)})
    [target] = check_json(spec)["targets"]
    assert f"{target['states']:,} states, {target['transitions']:,} transitions (explored)" in \
        composite["contents"]["value"]


def test_go_to_definition_in_the_file_and_across_files(client, folder):
    uri = client.open(folder / "main.fsp")
    client.diagnostics(uri, 1)
    lib = (folder / "lib.fsp").resolve().as_uri()
    [loc] = client.result("textDocument/definition", {**doc(uri), "position": pos(1, 13)})  # PHIL
    assert loc == {"uri": lib, "range": {"start": pos(4, 0), "end": pos(4, 4)}}
    [loc] = client.result("textDocument/definition", {**doc(uri), "position": pos(3, 38)})  # ROBOT
    assert loc == {"uri": uri, "range": {"start": pos(2, 0), "end": pos(2, 5)}}
    [loc] = client.result("textDocument/definition", {**doc(uri), "position": pos(2, 15)})  # WANDER
    assert loc["range"] == {"start": pos(3, 0), "end": pos(3, 6)}


def test_references_cover_the_defining_file_and_the_files_that_use_the_name(client, folder):
    uri = client.open(folder / "lib.fsp")
    refs = client.result("textDocument/references", {**doc(uri), "position": pos(4, 0),
                                                    "context": {"includeDeclaration": True}})
    where = sorted((Path(r["uri"][len("file://"):]).name, r["range"]["start"]["line"]) for r in refs)
    assert where == [("lib.fsp", 4), ("lib.fsp", 4), ("main.fsp", 1)]
    refs = client.result("textDocument/references", {**doc(uri), "position": pos(4, 0),
                                                    "context": {"includeDeclaration": False}})
    assert len(refs) == 2


def test_document_symbols_are_the_outline(client, folder):
    uri = client.open(folder / "main.fsp")
    symbols = client.result("textDocument/documentSymbol", doc(uri))
    assert [(s["name"], s["detail"]) for s in symbols] == [("TABLE", "composite"), ("ROBOT", "process")]
    assert [c["name"] for c in symbols[1]["children"]] == ["WANDER"]


def test_workspace_symbols_span_the_folder(client, folder):
    found = client.result("workspace/symbol", {"query": "sp"})
    assert [(s["name"], Path(s["location"]["uri"]).name) for s in found] == [("SPARE", "more.lts")]
    names = {s["name"] for s in client.result("workspace/symbol", {"query": ""})}
    assert {"N", "R", "Colours", "PHIL", "FORK", "TABLE", "ROBOT", "SPARE", "P"} <= names


def apply(text: str, edits: list[dict]) -> str:
    """What a client does with TextEdits (ASCII text: UTF-16 units are characters)."""
    lines = text.splitlines(keepends=True)
    starts = [0]
    for ln in lines:
        starts.append(starts[-1] + len(ln))

    def off(p):
        return starts[min(p["line"], len(lines))] + p["character"]

    for e in sorted(edits, key=lambda e: off(e["range"]["start"]), reverse=True):
        text = text[:off(e["range"]["start"])] + e["newText"] + text[off(e["range"]["end"]):]
    return text


def test_formatting_gives_fmts_layout(client, tmp_path):
    messy = "const   N=2\nP   =  (a->b   ->P).\n||  S=(x:P||y:P).\n"
    spec = tmp_path / "messy.fsp"
    spec.write_text(messy)
    uri = client.open(spec)
    edits = client.result("textDocument/formatting", {**doc(uri), "options": {"tabSize": 4,
                                                                              "insertSpaces": True}})
    assert edits and apply(messy, edits) == format_source(messy)
    ranged = client.result("textDocument/rangeFormatting", {
        **doc(uri), "range": {"start": pos(1, 0), "end": pos(1, 20)},
        "options": {"tabSize": 4, "insertSpaces": True}})
    out = apply(messy, ranged).splitlines()
    assert out[0] == "const   N=2" and out[2] == "||  S=(x:P||y:P)."
    assert out[1] == format_source(messy).splitlines()[1]


def test_completion_offers_keywords_names_and_actions_in_scope(client, tmp_path):
    spec = tmp_path / "complete.fsp"
    text = "const MAX = 2\nP = (pick -> put -> P).\nQ = (pick -> M"
    spec.write_text(text)
    uri = client.open(spec)
    items = client.result("textDocument/completion", {**doc(uri), "position": pos(2, 14)})["items"]
    assert [i["label"] for i in items] == ["MAX"]
    items = client.result("textDocument/completion", {**doc(uri), "position": pos(2, 5)})["items"]
    labels = [i["label"] for i in items]
    assert {"pick", "put", "P", "Q", "MAX", "STOP", "when", "forall"} <= set(labels)
    first = client.result("textDocument/completion", {**doc(uri), "position": pos(1, 7)})["items"][0]
    assert first["label"] == "pick"  # the process's own actions come first


def code_actions(client, uri, diagnostics):
    return client.result("textDocument/codeAction", {
        **doc(uri), "range": diagnostics[0]["range"], "context": {"diagnostics": diagnostics}})


def test_code_action_adds_the_missing_dot(client, tmp_path):
    text = "P = (a -> P)\nQ = (b -> Q).\n"
    spec = tmp_path / "fixdot.fsp"
    spec.write_text(text)
    uri = client.open(spec)
    diags = client.diagnostics(uri, 1)
    [fix] = [a for a in code_actions(client, uri, diags) if a["title"] == "Add the missing '.'"]
    fixed = apply(text, fix["edit"]["changes"][uri])
    assert fixed == "P = (a -> P).\nQ = (b -> Q).\n"
    client.change(uri, fixed, 2)
    assert client.diagnostics(uri, 2) == []


def test_code_action_takes_the_did_you_mean(client, tmp_path):
    text = "P = (a -> P).\n||S = (P || Pq).\n"
    spec = tmp_path / "fixname.fsp"
    spec.write_text(text)
    uri = client.open(spec)
    diags = client.diagnostics(uri, 1)
    acts = code_actions(client, uri, diags)
    assert [a["title"] for a in acts] == ["Change to 'P'"]  # an undefined name stops the check: no
    [fix] = acts                                             # suppression is offered for it
    assert fix["isPreferred"] is True and fix["kind"] == "quickfix"
    assert apply(text, fix["edit"]["changes"][uri]) == "P = (a -> P).\n||S = (P || P).\n"


def test_code_action_suppresses_a_rule_on_the_line(client, tmp_path):
    text = "P = (a -> P | a -> STOP).\n"
    spec = tmp_path / "suppress.fsp"
    spec.write_text(text)
    uri = client.open(spec)
    diags = client.diagnostics(uri, 1)
    nondet = [d for d in diags if d["code"] == "nondeterminism"]
    assert nondet, diags
    [fix] = [a for a in code_actions(client, uri, nondet) if a["title"].startswith("Suppress")]
    assert fix["title"] == "Suppress nondeterminism on this line"
    assert apply(text, fix["edit"]["changes"][uri]) == \
        "P = (a -> P | a -> STOP).  // fsmlang: ignore[nondeterminism]\n"


def test_semantic_tokens_colour_names_by_their_definition(client, folder):
    uri = client.open(folder / "lib.fsp")
    data = client.result("textDocument/semanticTokens/full", doc(uri))["data"]
    tokens, line, col = [], 0, 0
    for k in range(0, len(data), 5):
        dl, dc, length, kind, mods = data[k:k + 5]
        line, col = line + dl, (col + dc if dl == 0 else dc)
        tokens.append((line, col, length, kind, mods))
    from fsmlang.lsp.tokens import TOKEN_TYPES
    by_place = {(ln, c): (TOKEN_TYPES[k], m) for ln, c, _, k, m in tokens}
    assert by_place[(0, 0)] == ("keyword", 0)
    assert by_place[(0, 6)] == ("variable", 3)  # N: a read-only declaration
    assert by_place[(1, 13)] == ("variable", 2)  # N used
    assert by_place[(4, 0)] == ("class", 1)  # PHIL defined
    assert by_place[(4, 8)] == ("event", 0)  # think


def test_targets_command_lists_what_check_target_may_pick(client, folder):
    uri = client.open(folder / "main.fsp")
    assert client.result("workspace/executeCommand", {"command": "fsmlang.targets",
                                                      "arguments": [uri]}) == ["TABLE", "ROBOT"]


def test_a_failing_request_does_not_end_the_session(client, folder):
    uri = client.open(folder / "lib.fsp")
    broken = client.request("textDocument/hover", {**doc(uri), "position": {"line": "x"}})
    assert "error" in broken
    unknown = client.request("fsmlang/noSuchMethod", {})
    assert "error" in unknown
    unreadable = client.request("initialize", {})  # no capabilities: the params cannot be read
    assert unreadable["error"]["code"] == -32602
    h = client.result("textDocument/hover", {**doc(uri), "position": pos(4, 1)})
    assert "**process PHIL**" in h["contents"]["value"]


def test_a_slow_check_is_cancelled_when_the_document_changes(tmp_path):
    slow = "P = (a -> b -> c -> P).\n||S = forall[i:1..16] p[i]:P.\n"  # 3^16 states
    c = LspClient(cwd=tmp_path)
    c.initialize(tmp_path, {"maxStates": 50_000_000})
    spec = tmp_path / "slow.fsp"
    uri = c.open(spec, slow)
    started = c.wait_notification("window/logMessage", lambda p: "exploring" in p["message"])
    pid = int(started["message"].rsplit(" ", 1)[1])
    c.change(uri, "P = (a -> P).\n", 2)
    cancelled = c.wait_notification("window/logMessage", lambda p: "cancelled" in p["message"])
    assert f"version 1 in process {pid} cancelled" in cancelled["message"]
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)
    assert c.diagnostics(uri, 2) == []
    assert c.close() == 0


def test_the_server_ends_when_the_client_goes_away(tmp_path):
    c = LspClient(cwd=tmp_path)
    c.initialize(tmp_path, {"maxStates": 50_000_000})
    c.open(tmp_path / "slow.fsp", "P = (a -> b -> c -> P).\n||S = forall[i:1..16] p[i]:P.\n")
    started = c.wait_notification("window/logMessage", lambda p: "exploring" in p["message"])
    pid = int(started["message"].rsplit(" ", 1)[1])
    c.proc.stdin.close()  # no shutdown, no exit: the editor crashed
    c.proc.wait(timeout=30)
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)


def test_the_projects_configuration_and_suppression_comments_are_honoured(client, tmp_path):
    text = "P = (a -> P | a -> STOP).\n"
    plain = tmp_path / "plain" / "nd.fsp"
    tuned = tmp_path / "tuned" / "nd.fsp"
    for p in (plain, tuned):
        p.parent.mkdir()
        p.write_text(text)
    (tuned.parent / "fsmlang.toml").write_text('ignore = ["nondeterminism"]\n')
    uri = client.open(plain)
    diags = client.diagnostics(uri, 1)
    assert [d["code"] for d in diags] == ["nondeterminism"]
    assert client.diagnostics(client.open(tuned), 1) == []
    [fix] = [a for a in code_actions(client, uri, diags) if a["title"].startswith("Suppress")]
    client.change(uri, apply(text, fix["edit"]["changes"][uri]), 2)
    assert client.diagnostics(uri, 2) == []


def test_a_search_past_the_editors_budget_is_a_note(tmp_path):
    c = LspClient(cwd=tmp_path)
    c.initialize(tmp_path, {"maxStates": 1000})
    uri = c.open(tmp_path / "big.fsp", "P = (a -> b -> c -> P).\n||S = forall[i:1..10] p[i]:P.\n")
    [note] = c.diagnostics(uri, 1, lambda ds: bool(ds))
    assert note["code"] == "state_explosion" and note["severity"] == 3
    assert note["message"].endswith("(the editor explores up to 1,000 states; `fsmlang check` goes further)")
    assert c.close() == 0
