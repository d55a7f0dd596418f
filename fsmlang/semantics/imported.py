"""`import P = "file.aut"`: a process read from an Aldebaran (.aut) file, as LTSA's AutCompactState.

The file is read by fsmlang.model.aut, the one reader of the format (CADP's quoting rules); the
path is relative to the spec's directory. The initial state becomes state 0 (the two numbers
swap), the others keep their numbers, and the states it cannot reach are dropped as LTSA's
`reachable` drops them.
"""

from __future__ import annotations

from pathlib import Path

from ..diagnostics import SourceError
from ..model.aut import read_aut_file
from ..model.lts import LTS, lts_from_labelled
from ..model.ops import reachable_part
from ..syntax import nodes as A
from .scope import fail


def read_aut(d: A.ImportDef, spec_path: str) -> LTS:
    """The LTS of an imported process; a missing or malformed file is an error at the import that
    names the place in the .aut file (file:line:col)."""
    base = Path(spec_path).parent if spec_path and not spec_path.startswith("<") else Path.cwd()
    path = base / d.file
    try:
        aut = read_aut_file(path)
    except SourceError as e:
        bad = e.diagnostics[0]
        if bad.code == "aut":
            fail(f"{d.file}:{bad.span.line}:{bad.span.column}: not an Aldebaran (.aut) file: "
                 f"{bad.message}", d.span, bad.hint, code="import")
        fail(f"cannot read the imported file {d.file}: {bad.message}", d.span, code="import")

    def num(s: int) -> int:  # state 0 is the initial state: the two numbers swap
        return 0 if s == aut.initial else (aut.initial if s == 0 else s)

    labelled = [(num(s), a, num(t)) for s, a, t in aut.edges]
    lts = lts_from_labelled(d.name, [str(i) for i in range(aut.n_states)], labelled)
    return reachable_part(LTS(lts.name, lts.state_names, lts.actions, lts.transitions,
                              span=d.name_span))
