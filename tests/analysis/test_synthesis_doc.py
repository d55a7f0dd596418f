"""docs/synthesis.md is true: every `$ fsmlang ...` of its console blocks re-run, its output compared."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from fsmlang.cli import main

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "synthesis.md"
EXIT_ECHO = '; echo "exit $?"'


def _commands() -> list[tuple[str, str]]:
    """(command, its pasted output) for each `$ ` line of the doc's console blocks."""
    out = []
    for block in re.findall(r"```console\n(.*?)```", DOC.read_text(encoding="utf-8"), re.DOTALL):
        parts = re.split(r"^\$ (.*)\n", block, flags=re.MULTILINE)
        out.extend((cmd, text.rstrip("\n")) for cmd, text in zip(parts[1::2], parts[2::2]))
    return out


COMMANDS = _commands()


def test_the_doc_shows_every_kind_of_example():
    shown = " ".join(cmd for cmd, _ in COMMANDS)
    for spec in ("bin_supervisor", "machine_nonblocking", "bin_gr1", "bin_unrealisable",
                 "forage_synth", "hom_for"):
        assert spec in shown


@pytest.mark.parametrize("command, expected", COMMANDS, ids=[c for c, _ in COMMANDS])
def test_doc_output_is_a_real_run(command, expected, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    echo = command.endswith(EXIT_ECHO)
    argv = shlex.split(command.removesuffix(EXIT_ECHO))
    assert argv[0] == "fsmlang"
    code = main(argv[1:])
    got = capsys.readouterr().out.rstrip("\n")
    if echo:
        got += f"\nexit {code}"
    else:
        assert code == 0
    assert got == expected
