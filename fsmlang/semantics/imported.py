"""`import P = "file.aut"`: a process read from an Aldebaran (.aut) file, as LTSA's AutCompactState.

The file is `des (initial, transitions, states)` then one `(from, "label", to)` per line; the path
is relative to the spec's directory. `tau` and `i` are the silent action. The initial state becomes
state 0, the others keep their order.
"""

from __future__ import annotations

import re
from pathlib import Path

from ..diagnostics import Span
from ..model.lts import LTS, TAU, lts_from_labelled
from ..model.ops import reachable_part
from ..syntax import nodes as A
from .scope import fail

_HEADER = re.compile(r"^\s*des\s*\(\s*(\d+)\s*,\s*(\d+)\s*,\s*(\d+)\s*\)\s*$")
_EDGE = re.compile(r'^\s*\(\s*(\d+)\s*,\s*(?:"([^"]*)"|([^,()\s][^,()]*?))\s*,\s*(\d+)\s*\)\s*$')


def read_aut(d: A.ImportDef, spec_path: str) -> LTS:
    """The LTS of an imported process; a missing or malformed file is an error at the import."""
    base = Path(spec_path).parent if spec_path and not spec_path.startswith("<") else Path.cwd()
    path = base / d.file
    from ..diagnostics import SourceError
    from ..fileio import read_limited

    try:  # bounded and non-blocking, as every input file: /dev/zero or a FIFO cannot hang it
        lines = read_limited(path).decode("utf-8").splitlines()
    except SourceError as e:
        fail(f"cannot read the imported file {d.file}: {e.diagnostics[0].message}", d.span,
             code="import")
    except UnicodeDecodeError as e:
        fail(f"cannot read the imported file {d.file}: {e}", d.span, code="import")
    rows = [(k, ln) for k, ln in enumerate(lines, 1) if ln.strip()]
    if not rows or not _HEADER.match(rows[0][1]):
        _bad(d, path, rows[0][0] if rows else 1, "expected 'des (initial, transitions, states)'")
    initial, _, n_states = (int(x) for x in _HEADER.match(rows[0][1]).groups())
    if not 0 <= initial < max(n_states, 1):
        _bad(d, path, rows[0][0], f"the initial state {initial} is not among the {n_states} states")
    # state 0 is the initial state: swap the two numbers
    def num(s: int) -> int:
        return 0 if s == initial else (initial if s == 0 else s)

    labelled = []
    for k, ln in rows[1:]:
        m = _EDGE.match(ln)
        if m is None:
            _bad(d, path, k, "expected (from, \"label\", to)")
        src, label, bare, dst = m.groups()
        src_i, dst_i = int(src), int(dst)
        if src_i >= n_states or dst_i >= n_states:
            _bad(d, path, k, f"state {max(src_i, dst_i)} is not among the {n_states} states")
        action = (label if label is not None else bare).strip()
        labelled.append((num(src_i), TAU if action in ("tau", "i") else action, num(dst_i)))
    lts = lts_from_labelled(d.name, [str(i) for i in range(max(n_states, 1))], labelled)
    return reachable_part(LTS(lts.name, lts.state_names, lts.actions, lts.transitions,
                              span=d.name_span))


def _bad(d: A.ImportDef, path: Path, line: int, what: str):
    fail(f"{path.name}:{line}: not an Aldebaran (.aut) file: {what}", d.span or Span.unknown(),
         code="import")
