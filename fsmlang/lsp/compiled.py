"""Each sequential process compiled for an earlier version of a document, reused while nothing it
reads has changed: a one-character edit in a 1 MB spec then elaborates one process, not thousands.

A compiled process is a function of (1) its definition, (2) what each name written in it means in
the file, and (3) the limits in force. (1) is the very definition object: the chunk cache
(lsp.incremental) hands an unchanged piece's definitions back as the same objects, and a piece's
text and place in the file are part of its key, so the same object means the same text at the same
place (spans included). (2) is, for every identifier of the definition (upper or lower case: a
constant may be either), its value as a constant, range or set and whether it names a process,
composite, import, constraint or controller: an edit of `const N` re-elaborates exactly the processes
that write N. (3) is the compile cache's own key. A definition holding a sequential composition
(`P;Q`, which compiles other processes and records instances) is never reused, nor is a compile
that warned (its hint lists the file's processes); both are rare and are compiled afresh each time.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..model.lts import LTS
from ..syntax import nodes as A
from .index import Lines

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_ABSENT = ("<absent>",)  # the value of a name the file does not declare (no declared value equals it)


@dataclass
class _Entry:
    """One process's last clean compile: what it was made from and what it gave."""

    pdef: A.ProcessDef
    key: tuple  # (Program's compile key, dependency key)
    lts: LTS
    unreachable: list


class CompiledProcesses:
    """The processes of one document's latest analysed version, by name (Program.reuse)."""

    def __init__(self) -> None:
        self._entries: dict[str, _Entry] = {}
        # id(pdef) -> (pdef, the names it writes): made by `retain` for the version being checked,
        # so that a compile on another thread (a hover) never reads another version's text
        self._names: dict[int, tuple[A.ProcessDef, tuple[str, ...] | None]] = {}

    def lookup(self, program, pdef: A.ProcessDef, key: tuple) -> tuple[LTS, list] | None:
        """(LTS, unreachable states) of `pdef` compiled before under the same key, else None."""
        entry = self._entries.get(pdef.name)
        if entry is None or entry.pdef is not pdef:
            return None
        deps = self._dependencies(program, pdef)
        if deps is None or entry.key != (key, deps):
            return None
        return entry.lts, entry.unreachable

    def keep(self, program, pdef: A.ProcessDef, key: tuple, lts: LTS, unreachable: list) -> None:
        """Remember a clean compile of `pdef` (one that reads only names and its own text)."""
        deps = self._dependencies(program, pdef)
        if deps is not None:
            self._entries[pdef.name] = _Entry(pdef, (key, deps), lts, unreachable)

    def retain(self, program, lines: Lines) -> None:
        """Make ready for `program`, the newest version (of text `lines`): forget the processes
        it no longer defines as they were, and read the names of those it defines anew."""
        live = program.processes
        self._entries = {n: e for n, e in self._entries.items() if live.get(n) is e.pdef}
        before, self._names = self._names, {}
        for pdef in live.values():
            known = before.get(id(pdef))
            self._names[id(pdef)] = known if known is not None and known[0] is pdef \
                else (pdef, _names_of(pdef, lines))

    def _dependencies(self, program, pdef: A.ProcessDef) -> tuple | None:
        """What each name written in `pdef` means in `program` (None: not reusable)."""
        known = self._names.get(id(pdef))
        if known is None or known[0] is not pdef or known[1] is None:
            return None
        g = program.globals
        return tuple((n, g.consts.get(n, _ABSENT), g.ranges.get(n, _ABSENT), g.sets.get(n, _ABSENT),
                      n in program.processes, n in program.composites, n in program.imports,
                      n in program.constraints, n in program.controllers) for n in known[1])


def _names_of(pdef: A.ProcessDef, lines: Lines) -> tuple[str, ...] | None:
    """The identifiers of `pdef`'s text (its span holds every name it writes)."""
    span = pdef.span
    if span.line <= 0 or span.end_line <= 0:
        return None
    start = lines.offset(span.line - 1, span.column - 1)
    return names_in(lines.text[start:lines.offset(span.end_line - 1, span.end_column - 1)])


def names_in(text: str) -> tuple[str, ...] | None:
    """Every identifier written in a definition's text (comments too: more names only cost reuse),
    sorted; None when it may hold a sequential composition (any `;`)."""
    if ";" in text:
        return None
    return tuple(sorted(set(_IDENTIFIER.findall(text))))
