"""Mermaid `stateDiagram-v2` text of an LTS, for Markdown pages that render Mermaid (GitHub, MkDocs)."""

from __future__ import annotations

from ..model.lts import ERROR, LTS
from .dot import edge_labels, node_id

# Characters Mermaid reads as syntax inside a label, written as its entity codes instead.
_ENTITIES = {"#": "#35;", '"': "#quot;", ";": "#59;", ":": "#58;", "<": "#lt;", ">": "#gt;",
             "{": "#123;", "}": "#125;"}


def escape_label(text: str) -> str:
    """A label safe inside Mermaid's state description or transition text."""
    return "".join(_ENTITIES.get(c, c) for c in text)


def lts_to_mermaid(lts: LTS) -> str:
    """The LTS as a Mermaid state diagram.

    Each state gets a plain id (`s0`, `s1`, ..., `err`) and its FSP name as the description, so names
    such as `C[2]` or `(a,b)` never reach Mermaid's syntax. `[*]` points at the start state, END
    states point at `[*]`, and ERROR is drawn with the `error` class.
    """
    lines = ["stateDiagram-v2"]
    for i, name in enumerate(lts.state_names):
        lines.append(f'    state "{escape_label(name)}" as {node_id(i)}')
    if lts.has_error:
        lines.append(f'    state "ERROR" as {node_id(ERROR)}')
    lines.append(f"    [*] --> {node_id(0)}")
    for (s, d), actions in edge_labels(lts).items():
        lines.append(f"    {node_id(s)} --> {node_id(d)} : {escape_label(', '.join(actions))}")
    for e in sorted(lts.end_states):
        lines.append(f"    {node_id(e)} --> [*]")
    if lts.has_error:
        lines.append("    classDef error fill:#f88,stroke:#c00,color:#600")
        lines.append(f"    class {node_id(ERROR)} error")
    return "\n".join(lines) + "\n"
