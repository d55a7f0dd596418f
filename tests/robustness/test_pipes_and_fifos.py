"""Every input file is read once, bounded and without blocking: a FIFO with no writer is an empty
spec (never a hang), a pipe such as `<(...)` is read by every verb, /dev/zero stops at the cap."""

import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest

FSMLANG = str(Path(sys.executable).with_name("fsmlang"))
SPEC = "P = (a -> b -> P).\n"


def _feed(fifo: Path, text: str) -> threading.Thread:
    """A writer that opens the FIFO (waiting for the reader) and writes `text`."""
    def write():
        with open(fifo, "w") as fh:
            fh.write(text)
    t = threading.Thread(target=write, daemon=True)
    t.start()
    return t


@pytest.mark.parametrize("verb", [["lts", "--format", "aut"], ["table"], ["compile", "-o", "OUT"],
                                  ["draw", "-o", "OUT.svg", "--engine", "python"], ["check"]])
def test_a_pipe_is_read_once_by_every_verb(tmp_path, verb):
    fifo = tmp_path / "spec.fsp"
    os.mkfifo(fifo)
    args = [str(tmp_path / a) if a.startswith("OUT") else a for a in verb]
    feeder = _feed(fifo, SPEC)
    p = subprocess.run([FSMLANG, args[0], str(fifo), *args[1:]], capture_output=True, text=True,
                       timeout=120)
    feeder.join(5)
    assert p.returncode == 0, p.stderr
    assert "no definitions" not in p.stderr


@pytest.mark.parametrize("verb", [["lts"], ["compile", "-o", "OUT"], ["table"], ["animate"],
                                  ["draw", "-o", "OUT.svg"]])
def test_a_fifo_without_writer_is_an_empty_spec_not_a_hang(tmp_path, verb):
    fifo = tmp_path / "lonely.fsp"
    os.mkfifo(fifo)
    args = [str(tmp_path / a) if a.startswith("OUT") else a for a in verb]
    p = subprocess.run([FSMLANG, args[0], str(fifo), *args[1:]], capture_output=True, text=True,
                       timeout=60, stdin=subprocess.DEVNULL)
    assert p.returncode == 2
    assert f"{fifo}:1:1: error: the file has no definitions" in p.stderr


def test_an_import_of_an_endless_device_stops_at_the_cap(cli, tmp_path):
    f = tmp_path / "imp.fsp"
    f.write_text('import P = "/dev/zero"\n||S = (P).\n')
    code, out, _ = cli("check", f, "--max-file-size", "64K")
    assert code == 2
    assert (f"{f}:1:8: error: cannot read the imported file /dev/zero: is larger than 64 KiB, "
            "the limit for a spec file") in out


def test_a_trace_from_an_endless_device_is_a_usage_error(cli, tmp_path):
    f = tmp_path / "p.fsp"
    f.write_text(SPEC)
    code, _, err = cli("draw", f, "-o", tmp_path / "p.svg", "--engine", "python", "--trace",
                       "/dev/zero", "--max-file-size", "64K")
    assert code == 2 and "--trace /dev/zero: is larger than 64 KiB" in err


def test_a_whole_file_message_names_no_position(cli, tmp_path):
    code, _, err = cli("draw", tmp_path, "-o", tmp_path / "x.svg")
    assert code == 2
    assert f"{tmp_path}: error: is a directory, not a spec file" in err and ":0:0" not in err


@pytest.mark.parametrize("verb", [["lts", "--format", "aut"], ["table"], ["compile", "-o", "OUT"],
                                  ["draw", "-o", "OUT.svg", "--engine", "python"], ["check"]])
def test_a_dash_reads_the_standard_input_in_every_verb(tmp_path, verb):
    args = [str(tmp_path / a) if a.startswith("OUT") else a for a in verb]
    p = subprocess.run([FSMLANG, args[0], "-", *args[1:]], input=SPEC, capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 0, p.stderr


def test_a_spec_on_the_standard_input_is_named_dash_in_messages():
    p = subprocess.run([FSMLANG, "check", "-"], input="P = (a -> b).\n", capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 2 and "-:1:" in p.stdout + p.stderr
    closed = subprocess.run(f"{FSMLANG} check - <&-", shell=True, capture_output=True, text=True,
                            timeout=120)
    assert closed.returncode == 2 and "-: error: cannot read: Bad file descriptor" in closed.stdout
