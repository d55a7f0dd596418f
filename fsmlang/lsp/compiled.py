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

from dataclasses import dataclass

from ..diagnostics import Span
from ..model.lts import LTS
from ..syntax import nodes as A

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
        self._names: dict[int, tuple[A.ProcessDef, tuple[str, ...] | None]] = {}  # by id(pdef)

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

    def retain(self, program) -> None:
        """Forget the processes `program` (the newest version) no longer defines as they were."""
        live = program.processes
        self._entries = {n: e for n, e in self._entries.items() if live.get(n) is e.pdef}
        self._names = {k: v for k, v in self._names.items() if live.get(v[0].name) is v[0]}

    def _dependencies(self, program, pdef: A.ProcessDef) -> tuple | None:
        """What each name written in `pdef` means in `program` (None: not reusable)."""
        known = self._names.get(id(pdef))
        if known is None or known[0] is not pdef:
            known = self._names[id(pdef)] = (pdef, names_in(pdef))
        names = known[1]
        if names is None:
            return None
        g = program.globals
        return tuple((n, g.consts.get(n, _ABSENT), g.ranges.get(n, _ABSENT), g.sets.get(n, _ABSENT),
                      n in program.processes, n in program.composites, n in program.imports,
                      n in program.constraints, n in program.controllers) for n in names)


def names_in(node) -> tuple[str, ...] | None:
    """Every identifier string in an AST, sorted (walked without recursion); None when it holds a
    sequential composition, or anything that is not an AST node (then it is not reused)."""
    out: set[str] = set()
    stack = [node]
    while stack:
        x = stack.pop()
        if isinstance(x, str):
            out.add(x)
        elif isinstance(x, (tuple, list, frozenset)):
            stack.extend(x)
        elif isinstance(x, Span) or x is None or isinstance(x, (int, float, bool)):
            continue
        elif isinstance(x, A.Seq):
            return None
        else:
            fields = getattr(x, "__dataclass_fields__", None)
            if fields is None:
                return None
            stack.extend(getattr(x, f) for f in fields)
    return tuple(sorted(out))
