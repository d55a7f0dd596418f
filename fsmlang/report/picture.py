"""Pictures of an LTS (SVG or PNG): Graphviz lays it out when its `dot` is installed, otherwise
networkx places the states and matplotlib draws them, so pictures work on a bare Python."""

from __future__ import annotations

import io
from collections.abc import Sequence

from .dot import Highlight

ENGINES = ("auto", "graphviz", "python")
_TRACE = "#d40"  # a highlighted trace's steps


def _draw_on(ax, lts, highlight: Highlight | None = None) -> None:
    """One LTS drawn by networkx on a matplotlib axis (the layout of `draw_with_matplotlib`)."""
    import networkx as nx

    from ..model.lts import ERROR
    from .dot import edge_labels, state_label

    hl = highlight or Highlight()
    labels = edge_labels(lts)
    g = nx.DiGraph()
    g.add_nodes_from(range(lts.n_states))
    if lts.has_error:
        g.add_node(ERROR)
    g.add_edges_from(labels)
    pos = nx.circular_layout(g) if g.number_of_nodes() <= 2 else nx.kamada_kawai_layout(g)
    ax.set_title(lts.name)
    ax.axis("off")

    def colour(n):
        if n == ERROR or (n == hl.last and hl.stuck):
            return "#f88"
        if n == hl.last:
            return "#fd8"
        return "#fed" if n in hl.states else "#cde"

    borders = [3.0 if n in (0, hl.last) else 1.0 for n in g.nodes]
    nx.draw_networkx_nodes(g, pos, ax=ax, node_color=[colour(n) for n in g.nodes], edgecolors="#333",
                           linewidths=borders, node_size=900)
    ends = [n for n in g.nodes if n in lts.end_states]
    if ends:
        nx.draw_networkx_nodes(g, pos, nodelist=ends, ax=ax, node_color="none",
                               edgecolors="#333", node_size=1300)
    nx.draw_networkx_labels(g, pos, ax=ax, font_size=7,
                            labels={n: state_label(lts, n, highlight) for n in g.nodes})
    edges = list(g.edges)
    nx.draw_networkx_edges(g, pos, ax=ax, edgelist=edges, arrows=True, arrowsize=14, node_size=900,
                           connectionstyle="arc3,rad=0.12",
                           edge_color=[_TRACE if e in hl.edges else "#333" for e in edges],
                           width=[3.0 if e in hl.edges else 1.0 for e in edges])
    nx.draw_networkx_edge_labels(g, pos, ax=ax, font_size=6, connectionstyle="arc3,rad=0.12",
                                 edge_labels={e: "\n".join(a) for e, a in labels.items()})


def _figure(n_panels: int, states: int):
    """A figure with one axis per panel, sized for `states` states in all."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    cols = min(n_panels, 3)
    rows = -(-n_panels // cols)
    size = max(5.0, min(40.0, 4.5 * (states / n_panels) ** 0.5))  # [inch] a panel's width
    fig, axes = plt.subplots(rows, cols, figsize=(size * cols, size * 0.75 * rows), squeeze=False)
    return plt, fig, [ax for row in axes for ax in row]


def _save(plt, fig, fmt: str) -> bytes:
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format=fmt, bbox_inches="tight", dpi=120)
        return buf.getvalue()
    finally:
        plt.close(fig)


def draw_with_matplotlib(lts, fmt: str, highlight: Highlight | None = None) -> bytes:
    """The LTS drawn by networkx and matplotlib (imported here: they are slow to import).

    States are circles labelled with their names (ERROR in red), the start state has a thick border,
    END states a double ring; parallel transitions share one arrow labelled with their actions; a
    highlighted trace is drawn bold orange, its last state filled (red for a deadlock).
    """
    plt, fig, axes = _figure(1, lts.n_states)
    _draw_on(axes[0], lts, highlight)
    return _save(plt, fig, fmt)


def picture(lts, fmt: str, engine: str = "auto", highlight: Highlight | None = None) -> bytes:
    """The drawing of `lts` in `fmt` ("svg" or "png") by the chosen engine."""
    from ..diagnostics import UsageError
    from .dot import lts_to_dot, render_with_graphviz

    if engine in ("auto", "graphviz"):
        data = render_with_graphviz(lts_to_dot(lts, highlight), fmt)
        if data is not None:
            return data
        if engine == "graphviz":
            raise UsageError("--engine graphviz: Graphviz's `dot` program is not installed")
    return draw_with_matplotlib(lts, fmt, highlight)


def components_picture(name: str, components: Sequence, fmt: str, engine: str = "auto") -> bytes:
    """The components of a composite side by side, one panel (or Graphviz cluster) each."""
    from ..diagnostics import UsageError
    from .dot import components_to_dot, render_with_graphviz

    if engine in ("auto", "graphviz"):
        data = render_with_graphviz(components_to_dot(name, components), fmt)
        if data is not None:
            return data
        if engine == "graphviz":
            raise UsageError("--engine graphviz: Graphviz's `dot` program is not installed")
    plt, fig, axes = _figure(len(components), sum(c.n_states for c in components))
    for ax, c in zip(axes, components):
        _draw_on(ax, c)
    for ax in axes[len(components):]:
        ax.axis("off")
    fig.suptitle(name)
    return _save(plt, fig, fmt)
