"""The animator in a real terminal (tmux): it replays a deadlock trace, Up recalls history, Tab
completes the enabled actions, and no escape sequence reaches the screen as text."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest

from tests.corpus import PAPER_HOM_FOR

ROOT = Path(__file__).resolve().parents[2]
BROKEN = PAPER_HOM_FOR.replace("close_to_red_bin->WANDER", "close_to_red_bin->STOP")


@pytest.fixture
def tmux(tmp_path):
    """Run a command in a detached tmux session on a private server; yields (send, screen)."""
    exe = shutil.which("tmux")
    assert exe, "tmux is needed for the terminal tests (.ci/run installs it with apt-get)"
    server = f"fsmlang-{uuid.uuid4().hex[:8]}"
    base = [exe, "-L", server, "-f", os.devnull]

    def start(command: str) -> None:
        subprocess.run([*base, "new-session", "-d", "-s", "a", "-x", "220", "-y", "60", command],
                       check=True, cwd=tmp_path, env={**os.environ, "TERM": "xterm"})

    def send(*keys: str) -> None:
        subprocess.run([*base, "send-keys", "-t", "a", *keys], check=True)

    def screen() -> str:
        r = subprocess.run([*base, "capture-pane", "-p", "-t", "a", "-S", "-500"], check=True,
                           capture_output=True, text=True)
        return r.stdout

    def wait_for(text: str, count: int = 1, timeout: float = 30.0) -> str:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            shown = screen()
            if shown.count(text) >= count:
                return shown
            time.sleep(0.1)
        raise AssertionError(f"{text!r} x{count} never appeared; the screen:\n{screen()}")

    try:
        yield start, send, wait_for
    finally:
        subprocess.run([*base, "kill-server"], check=False, capture_output=True)


def test_replays_a_deadlock_trace_and_recalls_history(tmp_path, tmux):
    start, send, wait_for = tmux
    (tmp_path / "hom_for.fsp").write_text(BROKEN)
    check = subprocess.run([sys.executable, "-m", "fsmlang", "check", "hom_for.fsp", "--trace-dir",
                            "traces"], cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert check.returncode == 1, check.stderr
    trace = tmp_path / "traces" / "hom_for.HOM_FOR.deadlock.json"
    assert trace.is_file()
    pythonpath = os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])
    start(f"PYTHONPATH={pythonpath} {sys.executable} -m fsmlang animate hom_for.fsp "
          f"--trace {trace}; echo EXITED $?; sleep 30")
    wait_for("replay: step 1 of 4 is on")
    for k in range(4):  # an empty line takes the trace's next step
        send("Enter")
        wait_for(f"replay: step {k + 2} of 4" if k < 3 else "replay: the end of the trace")
    shown = wait_for("no action is enabled: DEADLOCK")
    assert "state 6 STOP" in shown and "check reported state STOP" in shown
    send("trace", "Enter")
    wait_for("trace:\n    on\n")  # the trace as `trace` shows it
    send("Up")
    send("Enter")  # Up recalls `trace`
    shown = wait_for("trace:\n    on\n    red_visible\n    red_in_gripper\n    close_to_red_bin", count=2)
    assert shown.count("> trace\n") == 2
    assert "^[[A" not in shown and "\x1b[A" not in shown
    send("reset", "Enter")
    wait_for("replay: step 1 of 4 is on", count=2)
    send("o", "Tab")  # only `on` is enabled in OFF, and no command starts with o
    send("Enter")
    shown = wait_for("-> on", count=2)
    send("quit", "Enter")
    wait_for("EXITED 0")
