"""Pictures of an LTS (SVG or PNG): Graphviz lays it out when its `dot` is installed, otherwise
networkx places the states and matplotlib draws them, so pictures work on a bare Python."""

from __future__ import annotations

import io

ENGINES = ("auto", "graphviz", "python")


def draw_with_matplotlib(lts, fmt: str) -> bytes:
    """The LTS drawn by networkx and matplotlib (imported here: they are slow to import).

    States are circles labelled with their names (ERROR in red), the start state has a thick border,
    END states a double ring; parallel transitions share one arrow labelled with their actions.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    import networkx as nx

    from ..model.lts import ERROR
    from .dot import edge_labels

    labels = edge_labels(lts)
    g = nx.DiGraph()
    g.add_nodes_from(range(lts.n_states))
    if lts.has_error:
        g.add_node(ERROR)
    g.add_edges_from(labels)
    if g.number_of_nodes() <= 2:
        pos = nx.circular_layout(g)
    else:
        pos = nx.kamada_kawai_layout(g)
    size = max(4.0, min(30.0, 1.6 * g.number_of_nodes() ** 0.5 * 2))  # [inch]
    fig, ax = plt.subplots(figsize=(size, size * 0.75))
    try:
        ax.set_title(lts.name)
        ax.axis("off")
        colours = ["#f88" if n == ERROR else "#cde" for n in g.nodes]
        borders = [3.0 if n == 0 else 1.0 for n in g.nodes]
        nx.draw_networkx_nodes(g, pos, ax=ax, node_color=colours, edgecolors="#333",
                               linewidths=borders, node_size=1400)
        ends = [n for n in g.nodes if n in lts.end_states]
        if ends:
            nx.draw_networkx_nodes(g, pos, nodelist=ends, ax=ax, node_color="none",
                                   edgecolors="#333", node_size=2000)
        nx.draw_networkx_labels(g, pos, ax=ax, font_size=7,
                                labels={n: lts.state_name(n) for n in g.nodes})
        nx.draw_networkx_edges(g, pos, ax=ax, arrows=True, arrowsize=14, node_size=1400,
                               connectionstyle="arc3,rad=0.12")
        nx.draw_networkx_edge_labels(g, pos, ax=ax, font_size=6, connectionstyle="arc3,rad=0.12",
                                     edge_labels={e: "\n".join(a) for e, a in labels.items()})
        buf = io.BytesIO()
        fig.savefig(buf, format=fmt, bbox_inches="tight", dpi=120)
        return buf.getvalue()
    finally:
        plt.close(fig)


def picture(lts, fmt: str, engine: str = "auto") -> bytes:
    """The drawing of `lts` in `fmt` ("svg" or "png") by the chosen engine."""
    from ..diagnostics import UsageError
    from .dot import lts_to_dot, render_with_graphviz

    if engine in ("auto", "graphviz"):
        data = render_with_graphviz(lts_to_dot(lts), fmt)
        if data is not None:
            return data
        if engine == "graphviz":
            raise UsageError("--engine graphviz: Graphviz's `dot` program is not installed")
    return draw_with_matplotlib(lts, fmt)
