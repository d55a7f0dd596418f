"""Pictures of an LTS (SVG or PNG): Graphviz lays it out when its `dot` is installed, otherwise
networkx places the states and matplotlib draws them, so pictures work on a bare Python."""

from __future__ import annotations

import io
from collections.abc import Sequence

from .dot import Highlight

ENGINES = ("auto", "graphviz", "python")
_TRACE = "#d40"  # a highlighted trace's steps


_RAD = 0.2  # bend of every edge (arc3): a pair of opposite edges draws as two arcs
_LOOP_BASE = 9  # [pt] above a state's centre where its loop starts and ends: its box's top (7 pt fonts)


def _offset(ax, x: float, y: float):
    """Data coordinates shifted by (x, y) points: where a loop starts on a state's box."""
    from matplotlib.transforms import offset_copy

    return offset_copy(ax.transData, fig=ax.figure, x=x, y=y, units="points")


def _draw_on(ax, lts, highlight: Highlight | None = None) -> None:
    """One LTS drawn on a matplotlib axis: networkx places the states, each drawn as a rounded box
    around its label (so no label spills out), edges clipped at the boxes' borders (so no arrowhead
    lies on a label) with their actions at each arc's middle."""
    import networkx as nx
    import numpy as np
    from matplotlib.patches import FancyArrowPatch

    from ..model.lts import ERROR
    from .dot import edge_labels, state_label

    hl = highlight or Highlight()
    labels = edge_labels(lts)
    g = nx.DiGraph()
    g.add_nodes_from(range(lts.n_states))
    if lts.has_error:
        g.add_node(ERROR)
    g.add_edges_from(labels)
    # laid out on the undirected graph: directed distances leave unrelated states (END, ERROR) at
    # no distance, and Kamada-Kawai then puts them on top of each other
    pos = nx.circular_layout(g) if g.number_of_nodes() <= 2 else nx.kamada_kawai_layout(g.to_undirected())
    ax.set_title(lts.name)
    ax.axis("off")
    ax.set_aspect("equal")
    xy = np.array(list(pos.values()))
    ax.set_xlim(xy[:, 0].min() - 0.25, xy[:, 0].max() + 0.25)  # texts do not autoscale the axes
    ax.set_ylim(xy[:, 1].min() - 0.2, xy[:, 1].max() + 0.2)

    def colour(n):
        if n == ERROR or (n == hl.last and hl.stuck):
            return "#f88"
        if n == hl.last:
            return "#fd8"
        return "#fed" if n in hl.states else "#cde"

    boxes = {}
    for n in g.nodes:
        x, y = pos[n]
        thick = 3.0 if n in (0, hl.last) else 1.0
        if n in lts.end_states:  # END: a second ring around the box
            ax.text(x, y, state_label(lts, n, highlight), ha="center", va="center", fontsize=7,
                    color="none", zorder=1, bbox={"boxstyle": "round,pad=0.9", "fc": "white", "ec": "#333"})
        boxes[n] = ax.text(x, y, state_label(lts, n, highlight), ha="center", va="center", fontsize=7,
                           zorder=2, gid="state",
                           bbox={"boxstyle": "round,pad=0.5", "fc": colour(n), "ec": "#333", "lw": thick})
    for (s, d), actions in labels.items():
        traced = (s, d) in hl.edges
        style = {"color": _TRACE if traced else "#333", "lw": 3.0 if traced else 1.0}
        a, b = np.asarray(pos[s], float), np.asarray(pos[d], float)
        label = {"ha": "center", "fontsize": 6, "zorder": 4, "gid": "action", "color": style["color"],
                 "bbox": {"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.85}}
        if s == d:  # a loop over the top of the box, from 5 pt right of its middle to 5 pt left
            loop = ax.annotate("", xy=a, xycoords=_offset(ax, -5, _LOOP_BASE), xytext=a,
                               textcoords=_offset(ax, 5, _LOOP_BASE),
                               arrowprops={"arrowstyle": "-|>", "connectionstyle": "arc3,rad=1.6",
                                           "shrinkA": 0, "shrinkB": 0, "mutation_scale": 12, **style})
            loop.arrow_patch.set_gid("edge")
            ax.annotate("\n".join(actions), xy=a, xytext=(0, _LOOP_BASE + 10), textcoords="offset points",
                        va="bottom", **label)
            continue
        ax.add_patch(FancyArrowPatch(a, b, patchA=boxes[s].get_bbox_patch(),
                                     patchB=boxes[d].get_bbox_patch(), shrinkA=2, shrinkB=4,
                                     connectionstyle=f"arc3,rad={_RAD}", arrowstyle="-|>",
                                     mutation_scale=12, zorder=3, gid="edge", **style))
        mid = (a + b) / 2 + 0.5 * _RAD * np.array([b[1] - a[1], a[0] - b[0]])  # the arc at t = 1/2
        ax.annotate("\n".join(actions), xy=(mid[0], mid[1]), va="center", **label)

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


MAX_INCHES = 40.0  # widest figure the python engine grows to


def _crowded(ax, renderer) -> bool:
    """Whether two state boxes overlap, or an arrowhead lies on a state's box or an action label."""
    import itertools

    import numpy as np

    boxes = [t.get_bbox_patch().get_window_extent(renderer) for t in ax.texts if t.get_gid() == "state"]
    if any(a.overlaps(b) for a, b in itertools.combinations(boxes, 2)):
        return True
    labels = boxes + [t.get_window_extent(renderer) for t in ax.texts if t.get_gid() == "action"]
    for arrow in arrowheads(ax):
        paths, _ = arrow._get_path_in_displaycoord()  # matplotlib's own clipped, drawn outline
        head = np.array([v for v, code in paths[-1].iter_segments(simplify=False)
                         if code != paths[-1].CLOSEPOLY])[:, :2]
        for b in labels:
            if ((head[:, 0] > b.x0 + 0.5) & (head[:, 0] < b.x1 - 0.5)
                    & (head[:, 1] > b.y0 + 0.5) & (head[:, 1] < b.y1 - 0.5)).any():
                return True
    return False


def arrowheads(ax) -> list:
    """The edges' arrows drawn on `ax` (a loop is an annotation's arrow)."""
    return [p for p in ax.patches if p.get_gid() == "edge"] + [
        t.arrow_patch for t in ax.texts
        if getattr(t, "arrow_patch", None) is not None and t.arrow_patch.get_gid() == "edge"]


def _spread(fig, axes) -> None:
    """Grow the figure until no two state boxes overlap and no arrowhead lies on a label (text
    keeps its size in points while the layout grows with the figure), or it is MAX_INCHES wide."""
    while fig.get_figwidth() < MAX_INCHES:
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        if not any(_crowded(ax, renderer) for ax in axes):
            return
        w, h = fig.get_size_inches()
        grow = min(1.3, MAX_INCHES / w)
        fig.set_size_inches(w * grow, h * grow)


def _save(plt, fig, fmt: str) -> bytes:
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format=fmt, bbox_inches="tight", dpi=120)
        return buf.getvalue()
    finally:
        plt.close(fig)


def draw_with_matplotlib(lts, fmt: str, highlight: Highlight | None = None) -> bytes:
    """The LTS drawn by networkx and matplotlib (imported here: they are slow to import).

    States are rounded boxes around their labels (ERROR in red), the start state has a thick border,
    END states a double ring; parallel transitions share one arrow labelled with their actions; a
    highlighted trace is drawn bold orange, its last state filled (red for a deadlock).
    """
    plt, fig, axes = _figure(1, lts.n_states)
    _draw_on(axes[0], lts, highlight)
    _spread(fig, axes)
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
    _spread(fig, axes)
    return _save(plt, fig, fmt)
