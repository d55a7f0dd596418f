"""The studio's server without a browser: the token, the folder boundary, saves from two tabs, and long
work that neither blocks the editor's requests nor outlives its tab."""

from __future__ import annotations

import json
import subprocess
import sys
import time
import urllib.error
import urllib.request

import pytest
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

BIG = ("// 10^6 states: six independent counters of ten states each.\n"
       "range R = 0..9\nP = P[0],\nP[i:R] = (tick -> P[(i + 1) % 10]).\n||BIG = (c[1..6]:P).\n")


def request(studio, path: str, body: dict | None = None, method: str = "GET", token: bool = True):
    """(status, JSON or text) of one request to the studio."""
    url = studio.url + path
    if token:
        url += ("&" if "?" in path else "?") + "token=" + studio.token
    data = json.dumps(body).encode() if body is not None else None
    req = urllib.request.Request(url, data=data, method=method,
                                 headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            status, raw = r.status, r.read()
    except urllib.error.HTTPError as e:
        status, raw = e.code, e.read()
    try:
        return status, json.loads(raw)
    except ValueError:
        return status, raw.decode()


def socket(studio):
    return connect(studio.url.replace("http", "ws") + f"/ws?token={studio.token}")


def receive(ws, kind: str, timeout: float = 60):
    """The next message of `kind` (others are skipped)."""
    end = time.monotonic() + timeout
    while True:
        m = json.loads(ws.recv(timeout=max(0.1, end - time.monotonic())))
        if m["type"] == kind:
            return m


def test_every_request_needs_the_token(studio):
    assert request(studio, "/", token=False)[0] == 403
    assert request(studio, "/api/files?token=wrong", token=False)[0] == 403
    assert request(studio, "/static/studio.js", token=False)[0] == 403
    status, body = request(studio, "/api/files")
    assert status == 200 and body["files"] == ["hom_for.fsp", "new.fsp", "team_forage.fsp"]
    with pytest.raises(InvalidStatus, match="403"):  # refused before it opens
        with connect(studio.url.replace("http", "ws") + "/ws?token=wrong") as ws:
            ws.recv(timeout=5)


@pytest.mark.parametrize("path, why", [
    ("../outside.fsp", "outside the studio's folder"),
    ("/etc/passwd.fsp", "outside the studio's folder"),
    ("notes.txt", "only .fsp and .lts files are opened"),
    ("missing.fsp", "missing.fsp: no such file"),
])
def test_files_outside_the_folder_or_not_specs_are_refused(studio, workspace, path, why):
    (workspace.parent / "outside.fsp").write_text("P = STOP.\n")
    (workspace / "notes.txt").write_text("not a spec\n")
    status, body = request(studio, f"/api/file?path={path}")
    assert status in (403, 404) and why in body["error"]
    status, body = request(studio, "/api/file", {"path": path, "text": "P = STOP.\n", "base": None},
                           "PUT")
    if why != "missing.fsp: no such file":
        assert status == 403 and why in body["error"]
    assert (workspace.parent / "outside.fsp").read_text() == "P = STOP.\n"


def test_two_tabs_on_one_file_the_second_save_is_refused_and_the_first_tab_is_told(studio, workspace):
    _, opened = request(studio, "/api/file?path=hom_for.fsp")
    with socket(studio) as other:
        other.send(json.dumps({"type": "watch", "path": "hom_for.fsp"}))
        other.send(json.dumps({"type": "diagnose", "seq": 1, "text": "P = STOP.\n"}))
        receive(other, "diagnose", 30)  # one socket's requests are handled in order: it watches now
        mine = opened["text"] + "// mine\n"
        status, saved = request(studio, "/api/file", {"path": "hom_for.fsp", "text": mine,
                                                     "base": opened["version"], "session": "a"}, "PUT")
        assert status == 200
        note = receive(other, "file_changed", 10)
        assert note["path"] == "hom_for.fsp" and note["version"] == saved["version"]
    theirs = opened["text"] + "// theirs\n"  # edited from the old version: a conflict, nothing lost
    status, body = request(studio, "/api/file", {"path": "hom_for.fsp", "text": theirs,
                                                "base": opened["version"]}, "PUT")
    assert status == 409 and body["text"] == mine
    assert (workspace / "hom_for.fsp").read_text() == mine
    status, _ = request(studio, "/api/file", {"path": "hom_for.fsp", "text": theirs,
                                             "base": opened["version"], "force": True}, "PUT")
    assert status == 200 and (workspace / "hom_for.fsp").read_text() == theirs


def test_a_big_check_does_not_block_diagnostics_and_dies_with_its_tab(studio):
    hub = studio.app.state.hub
    with socket(studio) as ws:
        ws.send(json.dumps({"type": "check", "seq": 1, "text": BIG}))
        job = _running_job(hub, "check")
        # the editor's request while the 10^6-state check runs: answered, the check still running
        ws.send(json.dumps({"type": "diagnose", "seq": 2, "text": "P = (a -> P).\n"}))
        m = json.loads(ws.recv(timeout=30))
        assert m["type"] == "diagnose" and m["result"]["ok"] and m["result"]["targets"] == ["P"]
        assert job.running
        status, body = request(studio, "/api/diagnostics", {"text": "P = (a -> P).\n||S = (P || Q).\n"},
                               "POST")
        assert status == 200 and body["diagnostics"][0]["message"] == "the process 'Q' is not defined"
        assert job.running
    deadline = time.monotonic() + 10  # the tab closed: its worker is killed
    while job.running:
        assert time.monotonic() < deadline, "the closed tab's check is still running"
        time.sleep(0.05)
    assert job.cancelled and not hub.sessions


def _running_job(hub, kind: str):
    """The job of `kind` once a session runs one (waits on the hub's state, at most 30 s)."""
    deadline = time.monotonic() + 30
    while not any(s.jobs.get(kind) for s in hub.sessions):
        assert time.monotonic() < deadline, f"no {kind} job started"
        time.sleep(0.01)
    (job,) = [s.jobs[kind] for s in hub.sessions if s.jobs.get(kind)]
    return job


def test_a_newer_check_cancels_the_older_one(studio):
    with socket(studio) as ws:
        ws.send(json.dumps({"type": "check", "seq": 1, "text": BIG}))
        first = _running_job(studio.app.state.hub, "check")  # the big check has started
        ws.send(json.dumps({"type": "check", "seq": 2, "text": "P = (a -> STOP).\n"}))
        m = receive(ws, "check")
        assert m["seq"] == 2 and m["status"] == "done"
        assert m["result"]["targets"][0]["findings"][0]["check"] == "deadlock"
        assert first.cancelled


def test_a_state_explosion_shows_the_limit_message_at_the_target():
    from fsmlang.studio import analysis

    result = analysis.check(BIG, max_states=1000)
    assert result["targets"] == []
    (d,) = result["diagnostics"]
    assert d["code"] == "state_explosion" and d["message"].startswith("BIG: more than 1,000 states")
    assert (d["line"], d["column"]) == (5, 3)


def test_the_controller_download_is_the_compiled_module(studio, tmp_path):
    text = open("specs/hom_for.fsp", encoding="utf-8").read()
    req = urllib.request.Request(f"{studio.url}/api/controller?token={studio.token}",
                                 data=json.dumps({"text": text, "path": "hom_for.fsp"}).encode(),
                                 method="POST", headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=30) as r:
        assert r.headers["Content-Disposition"] == 'attachment; filename="hom_for_ctrl.py"'
        code = r.read().decode()
    module = tmp_path / "hom_for_ctrl.py"
    module.write_text(code)
    out = subprocess.run([sys.executable, "-c", "import hom_for_ctrl as m; c = m.Controller(); "
                          "c.fire('on'); print(c.state)"], cwd=tmp_path, capture_output=True, text=True)
    assert out.stdout.strip() == "WANDER", out.stderr
    status, body = request(studio, "/api/controller", {"text": "P = (a -> P | a -> STOP).\n"}, "POST")
    assert status == 422 and "state P has two transitions on a: to P and to STOP" in body["error"]


def test_bad_requests_get_a_message_not_a_traceback(studio):
    assert request(studio, "/api/diagnostics", {"nope": 1}, "POST") == \
        (400, {"error": "the request has no spec text"})
    with socket(studio) as ws:
        ws.send(json.dumps({"type": "simulate", "task": "golf", "text": ""}))
        m = receive(ws, "error", 10)
        assert m["message"] == "unknown task 'golf'; choose one of foraging, soccer, formation"
        ws.send(json.dumps({"type": "simulate", "task": "foraging", "steps": -3, "text": ""}))
        assert receive(ws, "error", 10)["message"] == "steps must be an integer from 1 to 20000, got -3"
        ws.send(json.dumps({"type": "simulate", "task": "soccer", "steps": 5,
                            "text": open("specs/hom_for.fsp").read()}))
        m = receive(ws, "sim", 60)
        assert m["status"] == "error" and "soccer" in m["result"]["message"]


def test_the_command_refuses_an_open_host_without_a_token_and_a_missing_folder(tmp_path):
    from fsmlang.cli import main

    assert main(["studio", str(tmp_path), "--host", "0.0.0.0", "--no-browser"]) == 2
    assert main(["studio", str(tmp_path / "nowhere"), "--no-browser"]) == 2


def test_the_vendored_scripts_are_the_pinned_ones_with_their_licences():
    import hashlib
    from pathlib import Path

    import fsmlang.studio.server as server

    vendor = server.static_dir() / "vendor"
    for name in ("graphviz", "uplot"):
        lines = (vendor / name / "VERSION").read_text().splitlines()
        assert "licence" in lines[0] and (vendor / name / "LICENSE").stat().st_size > 500
        for line in lines[1:]:
            _, digest, file = line.split()
            assert hashlib.sha256((vendor / name / file).read_bytes()).hexdigest() == digest, file
    script = Path(server.__file__).with_name("refresh_vendor.sh").read_text()
    assert "GRAPHVIZ_VERSION=1.29.2" in script and "UPLOT_VERSION=1.6.32" in script


def test_the_command_serves_the_page_at_its_url_and_stops_on_ctrl_c(workspace):
    import re
    import signal

    proc = subprocess.Popen([sys.executable, "-m", "fsmlang.cli", "studio", str(workspace),
                             "--no-browser"], stderr=subprocess.PIPE, text=True)
    try:
        lines = [proc.stderr.readline() for _ in range(3)]
        assert lines[0] == f"fsmlang studio: serving {workspace.resolve()}\n"
        url = re.fullmatch(r"    (http://127\.0\.0\.1:\d+/\?token=[\w-]{32})\n", lines[1]).group(1)
        with urllib.request.urlopen(url, timeout=30) as r:
            assert r.status == 200 and b"fsmlang studio" in r.read()
        with pytest.raises(urllib.error.HTTPError, match="403"):
            urllib.request.urlopen(url.split("?")[0], timeout=30)
    finally:
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=30) == 0
    assert proc.stderr.read() == "fsmlang studio: stopped\n"


@pytest.mark.parametrize("task, spec, robots", [
    ("formation", "formation.fsp", 4), ("soccer", "soccer_forward.fsp", 10)])
def test_every_task_streams_its_scene_and_frames_driven_by_the_editors_spec(studio, task, spec,
                                                                            robots):
    text = open(f"specs/{spec}", encoding="utf-8").read()
    with socket(studio) as ws:
        ws.send(json.dumps({"type": "simulate", "seq": 1, "task": task, "steps": 10, "seed": 2,
                            "robots": 4, "text": text}))
        events = []
        while True:
            m = json.loads(ws.recv(timeout=60))
            if m["type"] == "sim":
                break
            assert m["type"] == "sim_event"
            events.append(m["event"])
    assert m["status"] == "done", m["result"]
    scene, *frames = events
    assert scene["kind"] == "scene" and scene["steps"] == 10
    assert [f["frame"]["step"] for f in frames] == [0, 5, 10]
    assert all(len(f["frame"]["pos"]) == robots for f in frames)
    assert ("ball" in frames[-1]["frame"]) == (task == "soccer")
    assert ("slots" in frames[-1]["frame"]) == (task == "formation")
    assert m["result"]["metrics"]["steps"] == 10
