"""Graphviz DOT text of an LTS, and SVG through the `dot` program when it is installed."""

from __future__ import annotations

import shutil
import subprocess
from collections import defaultdict

from ..model.lts import ERROR, LTS

_DOT_TIMEOUT = 60  # [s] a layout of a few thousand states takes seconds; past this it is hopeless


def _quote(text: str) -> str:
    """A DOT double-quoted string: backslashes and quotes escaped, newlines as DOT line breaks."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def node_id(state: int) -> str:
    """The DOT node id of a state: `s0`, `s1`, ..., `err` for ERROR (ids never need quoting)."""
    return "err" if state == ERROR else f"s{state}"


def edge_labels(lts: LTS) -> dict[tuple[int, int], list[str]]:
    """Actions grouped by (source, target), in action-index order: one drawn edge per pair."""
    grouped: dict[tuple[int, int], list[str]] = defaultdict(list)
    for s, a, d in lts.transitions:
        grouped[(s, d)].append(lts.actions[a])
    return dict(grouped)


def lts_to_dot(lts: LTS) -> str:
    """The LTS as a DOT digraph, laid out left to right like LTSA's drawings.

    States are labelled with their number and name; the start state has an arrow from nowhere, END
    states are double circles, ERROR (-1) is a red box. Parallel transitions share one edge whose label
    lists their actions, one a line.
    """
    lines = [f"digraph {_quote(lts.name)} {{",
             "  rankdir=LR;",
             '  node [shape=circle, fontname="Helvetica", fontsize=11];',
             '  edge [fontname="Helvetica", fontsize=10];',
             '  __start [shape=point, width=0.1, label=""];']
    for i, name in enumerate(lts.state_names):
        shape = ", shape=doublecircle" if i in lts.end_states else ""
        lines.append(f"  {node_id(i)} [label={_quote(f'{i}: {name}' if name != str(i) else name)}"
                     f"{shape}];")
    if lts.has_error:
        lines.append('  err [label="-1: ERROR", shape=box, color=red, fontcolor=red];')
    lines.append(f"  __start -> {node_id(0)};")
    for (s, d), actions in edge_labels(lts).items():
        colour = ", color=red, fontcolor=red" if d == ERROR else ""
        lines.append(f"  {node_id(s)} -> {node_id(d)} [label={_quote(chr(10).join(actions))}"
                     f"{colour}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def render_with_graphviz(dot_text: str, fmt: str) -> bytes | None:
    """Run Graphviz `dot -T<fmt>` on the text; None when Graphviz is not installed.

    Raises RuntimeError with Graphviz's own message when it rejects the input.
    """
    exe = shutil.which("dot")
    if exe is None:
        return None
    proc = subprocess.run([exe, f"-T{fmt}"], input=dot_text.encode("utf-8"), capture_output=True,
                          timeout=_DOT_TIMEOUT, check=False)
    if proc.returncode != 0:
        raise RuntimeError(f"graphviz dot failed: {proc.stderr.decode('utf-8', 'replace').strip()}")
    return proc.stdout


def lts_to_svg(lts: LTS) -> str | None:
    """The LTS drawn as SVG text by Graphviz, or None when Graphviz is not installed."""
    svg = render_with_graphviz(lts_to_dot(lts), "svg")
    return None if svg is None else svg.decode("utf-8")
