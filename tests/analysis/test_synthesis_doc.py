"""docs/synthesis.md shows every kind of synthesis example (tests/docs runs them all and compares
their output, as on every page)."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "synthesis.md"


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


# Each command's output is compared with a real run by tests/docs/test_doc_outputs.py, as on
# every page.
