"""`fsmlang draw FILE [--target T] -o out.svg|out.png`: a picture of an LTS.

Graphviz lays it out when its `dot` program is installed; otherwise networkx places the states and
matplotlib draws them, so the verb works on a bare Python installation.
"""

from __future__ import annotations

import argparse
import io
from pathlib import Path

FORMATS = ("svg", "png")
ENGINES = ("auto", "graphviz", "python")


def register(parser: argparse.ArgumentParser) -> None:
    """The verb's arguments."""
    parser.add_argument("file", metavar="FILE", help="an FSP file (.fsp or .lts)")
    parser.add_argument("--target", "-t", metavar="T",
                        help="the process or composite to draw (default: LTSA's choice)")
    parser.add_argument("-o", "--output", required=True, metavar="OUT",
                        help="the picture to write; its suffix (.svg or .png) picks the format")
    parser.add_argument("--engine", choices=ENGINES, default="auto",
                        help="layout engine: graphviz, python (networkx + matplotlib), or auto "
                             "(graphviz when installed)")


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
    from ..report.dot import edge_labels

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
    from ..report.dot import lts_to_dot, render_with_graphviz

    if engine in ("auto", "graphviz"):
        data = render_with_graphviz(lts_to_dot(lts), fmt)
        if data is not None:
            return data
        if engine == "graphviz":
            raise UsageError("--engine graphviz: Graphviz's `dot` program is not installed")
    return draw_with_matplotlib(lts, fmt)


def run(args: argparse.Namespace) -> int:
    """Compile the target, draw it, and write the picture atomically."""
    from ..diagnostics import UsageError
    from .fmt import write_atomically

    out = Path(args.output)
    fmt = out.suffix.lower().lstrip(".")
    if fmt not in FORMATS:
        raise UsageError(f"-o {out}: the picture must end in .svg or .png")
    if not Path(args.file).is_file():
        raise UsageError(f"{args.file}: no such file")
    if not out.parent.is_dir():
        raise UsageError(f"-o {out}: folder {out.parent} does not exist")
    from .. import compile_lts

    lts = compile_lts(Path(args.file), target=args.target)
    write_atomically(out, picture(lts, fmt, args.engine))
    return 0
