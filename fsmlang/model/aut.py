"""The Aldebaran `.aut` format (CADP, mCRL2) both ways: an LTS to its text, and its text to an LTS.

The one reader of the format: `fsmlang lts/equiv m.aut` (parse_aut, read_aut) and FSP's
`import P = "m.aut"` (fsmlang.semantics.imported, through read_aut_file) both read with it.
CADP's rules (its aut manual page): `des (initial, transitions, states)`, then one
`(from, label, to)` a line; blanks between tokens are not significant, a CR before the LF is allowed,
and the label is everything between the line's first comma and its last one (so a label may hold
commas and parentheses). A label in double quotes loses the two quotes and keeps every character
between them as it is, blanks and double quotes included: the format has no escape character. An
unquoted label is trimmed and cannot hold a double quote. `tau` (mCRL2) and `i` (CADP) are the
internal action.
"""

from __future__ import annotations

import re
from collections import deque
from dataclasses import dataclass
from pathlib import Path

from ..diagnostics import SourceError, Span, error
from .lts import ERROR, LTS, TAU, lts_from_labelled

__all__ = ["AUT_SUFFIX", "AutFile", "is_aut_text", "parse_aut", "read_aut", "read_aut_file",
           "read_aut_text", "to_aut"]

AUT_SUFFIX = ".aut"
_HEADER = re.compile(r"\s*des\s*\(\s*(\d+)\s*,\s*(\d+)\s*,\s*(\d+)\s*\)\s*$")
_FROM = re.compile(r"\s*\(\s*(\d+)\s*$")     # the text before the first comma
_TO = re.compile(r"\s*(\d+)\s*\)\s*$")       # the text after the last comma
_BLANKS = " \t"
_INTERNAL = frozenset({"tau", "i"})
_TRANSITION = "expected a transition `(from, \"label\", to)`"


def to_aut(lts: LTS) -> str:
    """Aldebaran text of `lts`: `des (0, T, S)`; ERROR gets the extra state number S - 1.

    Every label is written in double quotes as it is (the format has no escapes): read_aut_text
    reads it back exactly, whatever it holds but a line break."""
    n = lts.n_states + (1 if lts.has_error else 0)
    lines = [f"des (0, {lts.n_transitions}, {n})"]
    for s, a, d in lts.transitions:
        dst = lts.n_states if d == ERROR else d
        action = lts.actions[a]
        if "\n" in action or "\r" in action:
            raise ValueError(f"the label {action!r} holds a line break, which .aut cannot write")
        lines.append(f'({s}, "{action}", {dst})')
    return "\n".join(lines) + "\n"


def is_aut_text(text: str) -> bool:
    """Whether the text starts as an Aldebaran file does (`des (`)."""
    return re.match(r"\s*des\s*\(", text) is not None


@dataclass(frozen=True)
class AutFile:
    """An .aut file as written: the initial state, the declared state count, and the transitions
    (file state numbers; the internal action read as `tau`)."""

    initial: int
    n_states: int
    edges: tuple[tuple[int, str, int], ...]


def _fail(path: str, line: int, column: int, width: int, message: str, hint: str | None = None):
    raise SourceError([error("aut", message, Span(line, column, line, column + max(1, width), path),
                             hint)])


def read_aut_text(text: str, path: str = "<string>") -> AutFile:
    """The transitions an Aldebaran text holds; SourceError at file:line:col on malformed input."""
    # only LF ends a line (a CR before it is dropped): a label may hold any other character
    lines = [ln[:-1] if ln.endswith("\r") else ln for ln in text.split("\n")]
    first = next((i for i, ln in enumerate(lines) if ln.strip()), None)
    if first is None:
        _fail(path, 1, 1, 1, "the .aut file is empty", "it starts with `des (initial, transitions, states)`")
    m = _HEADER.match(lines[first])
    if m is None:
        _fail(path, first + 1, 1, len(lines[first]), "an .aut file starts with "
              "`des (initial, transitions, states)`")
    initial, n_trans, n_states = (int(g) for g in m.groups())
    if initial >= n_states:
        _fail(path, first + 1, 1, len(lines[first]),
              f"the initial state {initial} is not one of the {n_states} states")
    edges = [_transition(lines[i], i + 1, path, n_states)
             for i in range(first + 1, len(lines)) if lines[i].strip()]
    if len(edges) != n_trans:
        _fail(path, first + 1, 1, len(lines[first]),
              f"the header declares {n_trans} transitions but the file has {len(edges)}")
    return AutFile(initial, n_states, tuple(edges))


def _transition(raw: str, line: int, path: str, n_states: int) -> tuple[int, str, int]:
    """One `(from, label, to)` line: the label between the first comma and the last (CADP's rule)."""
    head, tail = raw.find(","), raw.rfind(",")
    src = _FROM.match(raw[:head]) if head >= 0 else None
    dst = _TO.match(raw, tail + 1) if tail > head else None
    if src is None or dst is None:
        _fail(path, line, 1, len(raw), _TRANSITION)
    label = _label(raw, head + 1, tail, line, path)
    states = []
    for m in (src, dst):
        value = int(m.group(1))
        if value >= n_states:
            _fail(path, line, m.start(1) + 1, len(m.group(1)),
                  f"state {value} is past the {n_states} states the header declares")
        states.append(value)
    return states[0], TAU if label in _INTERNAL else label, states[1]


def _label(raw: str, lo: int, hi: int, line: int, path: str) -> str:
    """The label in raw[lo:hi]: its quotes removed, or an unquoted label trimmed."""
    text = raw[lo:hi]
    start = lo + len(text) - len(text.lstrip(_BLANKS))
    body = text.strip(_BLANKS)
    if not body:
        _fail(path, line, lo + 1, max(1, hi - lo), "this transition has an empty label")
    if body.startswith('"'):
        if len(body) < 2 or not body.endswith('"'):
            _fail(path, line, start + 1, len(body), "this quoted label has no closing double quote",
                  "a quoted label ends with a double quote just before the last comma of the line")
        return body[1:-1]
    quote = body.find('"')
    if quote >= 0:
        _fail(path, line, start + quote + 1, 1, "an unquoted label cannot hold a double quote",
              "put the whole label in double quotes")
    return body


def parse_aut(text: str, path: str = "<string>", name: str | None = None) -> LTS:
    """The LTS an Aldebaran text describes, its states numbered breadth first from the initial one
    (which becomes 0, as LTSA numbers states) and those it never meets dropped, as a composition
    would never reach them; SourceError (file:line:col) on a malformed line."""
    aut = read_aut_text(text, path)
    return _renumbered(name or Path(path).stem or "AUT", aut.initial, list(aut.edges))


def _renumbered(name: str, initial: int, edges: list[tuple[int, str, int]]) -> LTS:
    """States numbered breadth first from `initial` (which becomes 0), unreachable ones dropped."""
    out: dict[int, list[tuple[str, int]]] = {}
    for s, a, d in edges:
        out.setdefault(s, []).append((a, d))
    number = {initial: 0}
    queue = deque([initial])
    while queue:
        s = queue.popleft()
        for _, d in out.get(s, ()):
            if d not in number:
                number[d] = len(number)
                queue.append(d)
    labelled = [(number[s], a, number[d]) for s, a, d in edges if s in number]
    names = [str(i) for i in range(len(number))]
    actions = [a for _, a, _ in edges if a != TAU]
    return lts_from_labelled(name, names, labelled, extra_actions=actions)


def read_aut_file(path: str | Path) -> AutFile:
    """The transitions of an `.aut` file, read bounded (a FIFO or /dev/zero is an error, not a hang)."""
    from ..fileio import read_limited

    p = Path(path)
    data = read_limited(p)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        raise SourceError([error("encoding", "this .aut file is not UTF-8 text",
                                 Span(line, 1, line, 2, str(p)))]) from None
    return read_aut_text(text, str(p))


def read_aut(path: str | Path, name: str | None = None) -> LTS:
    """The LTS in an `.aut` file (named after the file unless `name` is given), as parse_aut numbers it."""
    aut = read_aut_file(path)
    return _renumbered(name or Path(path).stem or "AUT", aut.initial, list(aut.edges))
