"""Graphviz DOT text of an LTS, and SVG through the `dot` program when it is installed."""

from __future__ import annotations

import html
import shutil
import subprocess
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, field

from ..model.lts import ERROR, LTS

_DOT_TIMEOUT = 60  # [s] a layout of a few thousand states takes seconds; past this it is hopeless


@dataclass(frozen=True)
class Highlight:
    """What a drawing marks: the steps of a trace (source, target) and the state it ends in.

    `stuck` says the last state is a deadlock (it is filled red); ERROR is always red.
    """

    edges: frozenset[tuple[int, int]] = frozenset()
    states: frozenset[int] = frozenset()
    last: int | None = None
    stuck: bool = False
    # The original number of each drawn state, when the drawing shows part of a larger LTS.
    numbers: tuple[int, ...] | None = field(default=None)


def state_label(lts: LTS, state: int, highlight: Highlight | None = None) -> str:
    """`3: WANDER` (or only the name when it is the number): the number is the LTS's own, or the
    larger LTS's when the drawing shows a part of it."""
    if state == ERROR:
        return "-1: ERROR"
    name = lts.state_names[state]
    number = highlight.numbers[state] if highlight is not None and highlight.numbers else state
    return name if name == str(number) else f"{number}: {name}"


def _quote(text: str) -> str:
    """A DOT double-quoted string: backslashes and quotes escaped, newlines as DOT line breaks."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


_LABEL_PAD = 4  # [pt] around an edge's label: Graphviz routes the edge along the label's box, so
# without room a line (a thick trace step most of all) runs through the text's underscores


def edge_label(lines: Sequence[str]) -> str:
    """A DOT HTML label of an edge's actions, one a row, with _LABEL_PAD points of room around them.

    >>> edge_label(["a", "b<1>"]).split("><tr>")[1:]
    ['<td>a</td></tr', '<td>b&lt;1&gt;</td></tr></table>>']
    """
    rows = "".join(f"<tr><td>{html.escape(t)}</td></tr>" for t in lines)
    return f'<<table border="0" cellborder="0" cellspacing="0" cellpadding="{_LABEL_PAD}">{rows}</table>>'


def node_id(state: int) -> str:
    """The DOT node id of a state: `s0`, `s1`, ..., `err` for ERROR (ids never need quoting)."""
    return "err" if state == ERROR else f"s{state}"


def edge_labels(lts: LTS) -> dict[tuple[int, int], list[str]]:
    """Actions grouped by (source, target), in action-index order: one drawn edge per pair."""
    grouped: dict[tuple[int, int], list[str]] = defaultdict(list)
    for s, a, d in lts.transitions:
        grouped[(s, d)].append(lts.actions[a])
    return dict(grouped)


def _body(lts: LTS, prefix: str = "", highlight: Highlight | None = None,
          indent: str = "  ") -> list[str]:
    """The node and edge lines of one LTS, node ids prefixed (so several LTSs share one graph)."""
    hl = highlight or Highlight()
    lines = [f'{indent}{prefix}__start [shape=point, width=0.1, label=""];']
    for i in range(lts.n_states):
        attrs = ", shape=doublecircle" if i in lts.end_states else ""
        if i == hl.last:
            fill = "#ff8888" if hl.stuck else "#ffdd88"
            attrs += f', style="filled,bold", fillcolor="{fill}", penwidth=2.5'
        elif i in hl.states:
            attrs += ', style=filled, fillcolor="#ffeedd"'
        lines.append(f"{indent}{prefix}{node_id(i)} [label={_quote(state_label(lts, i, highlight))}"
                     f"{attrs}];")
    if lts.has_error:
        lines.append(f'{indent}{prefix}err [label="-1: ERROR", shape=box, color=red, fontcolor=red];')
    lines.append(f"{indent}{prefix}__start -> {prefix}{node_id(0)};")
    for (s, d), actions in edge_labels(lts).items():
        attrs = ", color=red, fontcolor=red" if d == ERROR else ""
        if (s, d) in hl.edges:
            attrs += ', color="#dd4400", fontcolor="#dd4400", penwidth=3'
        lines.append(f"{indent}{prefix}{node_id(s)} -> {prefix}{node_id(d)} "
                     f"[label={edge_label(actions)}{attrs}];")
    return lines


_HEAD = ["  rankdir=LR;",
         '  node [shape=circle, fontname="Helvetica", fontsize=11];',
         '  edge [fontname="Helvetica", fontsize=10];']


def lts_to_dot(lts: LTS, highlight: Highlight | None = None) -> str:
    """The LTS as a DOT digraph, laid out left to right like LTSA's drawings.

    States are labelled with their number and name; the start state has an arrow from nowhere, END
    states are double circles, ERROR (-1) is a red box. Parallel transitions share one edge whose label
    lists their actions, one a line. A `highlight` draws a trace's steps bold orange and fills its
    states, its last state stronger (red when it is a deadlock).
    """
    lines = [f"digraph {_quote(lts.name)} {{", *_HEAD, *_body(lts, "", highlight), "}"]
    return "\n".join(lines) + "\n"


def components_to_dot(name: str, components: Sequence[LTS]) -> str:
    """The components of a composite side by side, one boxed cluster each (LTSA's Draw window)."""
    lines = [f"digraph {_quote(name)} {{", *_HEAD, f"  label={_quote(name)};", "  labelloc=t;"]
    # Graphviz stacks left-to-right clusters bottom up: emitted last first, the first is on top
    for k, c in reversed(list(enumerate(components))):
        lines += [f"  subgraph cluster_{k} {{", f"    label={_quote(c.name)};", '    color="#888";',
                  *_body(c, f"c{k}_", None, "    "), "  }"]
    lines.append("}")
    return "\n".join(lines) + "\n"


def render_with_graphviz(dot_text: str, fmt: str) -> bytes | None:
    """Run Graphviz `dot -T<fmt>` on the text; None when Graphviz is not installed.

    Raises RuntimeError with Graphviz's own message when it rejects the input, UsageError when the
    layout takes longer than it is worth, StateExplosionError when it runs past the time limit in
    force (fsmlang.limits: Graphviz is stopped at the deadline).
    """
    from ..limits import active

    exe = shutil.which("dot")
    if exe is None:
        return None
    limits = active()
    limits.check_time("drawing", None, "before Graphviz laid the graph out")
    left = limits.seconds_left()
    timeout = _DOT_TIMEOUT if left is None else max(0.01, min(_DOT_TIMEOUT, left))
    try:
        proc = subprocess.run([exe, f"-T{fmt}"], input=dot_text.encode("utf-8"), capture_output=True,
                              timeout=timeout, check=False)
    except subprocess.TimeoutExpired:
        from ..diagnostics import UsageError

        if timeout < _DOT_TIMEOUT:  # stopped at the deadline
            raise limits.out_of_time("drawing", None, "Graphviz was laying the graph out") from None

        raise UsageError(f"Graphviz gave up laying this graph out after {_DOT_TIMEOUT} s; draw less "
                         "of it (--components, --minimise weak, --expose, --trace)") from None
    if proc.returncode != 0:
        raise RuntimeError(f"graphviz dot failed: {proc.stderr.decode('utf-8', 'replace').strip()}")
    return proc.stdout


def lts_to_svg(lts: LTS) -> str | None:
    """The LTS drawn as SVG text by Graphviz, or None when Graphviz is not installed."""
    svg = render_with_graphviz(lts_to_dot(lts), "svg")
    return None if svg is None else svg.decode("utf-8")
