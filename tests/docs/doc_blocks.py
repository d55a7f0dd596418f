"""The runnable parts of the docs: console blocks, the files they need and hidden set-up commands.

The convention every page (docs/*.md, README.md) follows, read by tests/docs/test_doc_outputs.py:

- A console block is a fenced block, or an indented code block, whose first line starts with `$ `
  (an indented block marked file= may hold the file's text first, then the session).
  Each `$ ` line is a command (a trailing `\\` continues it), the lines up to the next `$ ` its
  output: standard output and standard error as a terminal would interleave them. A line `...`
  stands for any number of lines. Commands run in order, page by page, in one folder per page (the
  page's session: links to the repository's top-level files and `../shared`, so commands read
  `specs/...` and `../shared/corpus/...` as from the repository root, and write nowhere in it).
- `<!-- doc: KEY=VALUE ... -->` on the lines just before a block says more about it:
    file=NAME      the next code block is saved as NAME in the session before the commands that
                   follow it; a marker of several lines (`<!-- doc: file=NAME`, the text, `-->`)
                   saves its own lines instead (a file the prose only describes);
    run=COMMAND    a set-up command run there first, its output not compared
                   (`run="cp specs/x.fsp ."`);
    floats=TOL     numbers in the block's output may differ by TOL (relative above 1, else
                   absolute); everything else is compared exactly;
    checked-by=P   not run here: produced or checked by P (a script or test of the repository), for
                   outputs that depend on the machine's speed or on programs the suite does not run;
    shows=commands the block lists commands without their output (a menu, not a run): not run;
    shows=syntax   the block is a grammar sketch, not a run;
    same-as=PATH   the block is the repository's file PATH, verbatim;
    produced-by=C  the next paragraph (a table, a figure's numbers: the lines up to a blank one) is
                   what command C prints, run in the session (scripts/doc_tables.py makes several).
- A block whose first line starts with `>>> ` is a Python session, run as a doctest in the session.
- A fenced block without a language is a session or carries a marker: output pasted there without
  its command would go unchecked, so the test refuses it.
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass, field
from pathlib import Path

FENCE = re.compile(r"^(\s*)```\s*([\w+-]*)\s*$")
MARKER = re.compile(r"^\s*<!--\s*doc:(.*?)(-->)?\s*$")


@dataclass
class Block:
    """A code block of a page: where it starts, its text, and the marker options before it."""

    page: str
    line: int
    text: str
    options: dict[str, list[str]] = field(default_factory=dict)
    hidden: dict[str, str] = field(default_factory=dict)  # file name -> text given in a marker
    language: str | None = None  # a fenced block's language ("" when none); None: not fenced

    @property
    def is_console(self) -> bool:
        """Whether the block is a console session (its first line is a `$ ` command)."""
        return self.text.startswith("$ ")

    @property
    def is_python(self) -> bool:
        """Whether the block is a Python session (its first line is a `>>> ` statement)."""
        return self.text.startswith(">>> ")

    def commands(self) -> list[tuple[str, list[str]]]:
        """(command, expected output lines) of each `$ ` line of a console block."""
        out: list[tuple[str, list[str]]] = []
        lines = self.text.split("\n")
        i = 0
        while i < len(lines):
            line = lines[i]
            assert line.startswith("$ "), f"{self.page}:{self.line}: output before a command"
            command = line[2:]
            while command.endswith("\\") and i + 1 < len(lines):
                i += 1
                command = command[:-1] + " " + lines[i].strip()
            i += 1
            expected = []
            while i < len(lines) and not lines[i].startswith("$ "):
                expected.append(lines[i])
                i += 1
            while expected and not expected[-1].strip():
                expected.pop()
            out.append((command, expected))
        return out


def _options(text: str) -> dict[str, list[str]]:
    out: dict[str, list[str]] = {}
    for item in shlex.split(text):
        key, sep, value = item.partition("=")
        assert sep and key in ("file", "run", "floats", "checked-by", "shows", "produced-by",
                               "same-as"), f"unknown doc marker {item!r}"
        assert key != "shows" or value in ("commands", "syntax"), f"unknown doc marker {item!r}"
        out.setdefault(key, []).append(value)
    return out


def _dedent(lines: list[str], indent: int) -> str:
    while lines and not lines[-1].strip():
        lines = lines[:-1]
    return "\n".join(line[indent:] if len(line) >= indent else line.strip() for line in lines)


def blocks(path: Path, root: Path) -> list[Block]:
    """The code blocks of page `path`, in order, each with the doc markers just before it."""
    lines = path.read_text(encoding="utf-8").split("\n")
    page = str(path.relative_to(root)) if path.is_relative_to(root) else path.name
    out: list[Block] = []
    pending: dict[str, list[str]] = {}
    hidden: dict[str, str] = {}
    i = 0
    while i < len(lines):
        line = lines[i]
        marker = MARKER.match(line)
        if marker:
            body, j = [], i
            if not marker.group(2):  # a marker of several lines: its first line's options, then text
                j += 1
                while "-->" not in lines[j]:
                    body.append(lines[j])
                    j += 1
            options = _options(marker.group(1))
            if body:  # the marker's own lines are its one file's text
                assert list(options) == ["file"] and len(options["file"]) == 1, marker.group(1)
                hidden[options["file"][0]] = "\n".join(body)
            else:
                for key, values in options.items():
                    pending.setdefault(key, []).extend(values)
            i = j + 1
            continue
        fence = FENCE.match(line)
        indented = (line.startswith("    ") and (i == 0 or not lines[i - 1].strip())
                    and (line.strip().startswith(("$ ", ">>> ")) or "file" in pending))
        if fence:
            indent = len(fence.group(1))
            j = i + 1
            while not lines[j].strip().startswith("```"):
                j += 1
            text, start, i = _dedent(lines[i + 1:j], indent), i + 2, j + 1
            out.append(Block(page, start, text, pending, hidden, fence.group(2)))
            pending, hidden = {}, {}
            continue
        elif indented:
            indent = len(line) - len(line.lstrip())
            j = i
            while j < len(lines) and (not lines[j].strip() or
                                      len(lines[j]) - len(lines[j].lstrip()) >= indent):
                j += 1
            text, start, i = _dedent(lines[i:j], indent), i + 1, j
            if not text.startswith("$ ") and "\n$ " in text:  # a file's text, then a session
                head, _, tail = text.partition("\n$ ")
                out.append(Block(page, start, head.rstrip("\n"), pending, hidden))
                pending, hidden = {}, {}
                start += head.count("\n") + 1
                text = "$ " + tail
        elif "produced-by" in pending and line.strip():
            j = i
            while j < len(lines) and lines[j].strip():
                j += 1
            text, start, i = "\n".join(lines[i:j]), i + 1, j
        else:
            i += 1  # prose: a marker's options wait for the block after it
            continue
        out.append(Block(page, start, text, pending, hidden))
        pending, hidden = {}, {}
    return out
