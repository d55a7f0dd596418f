"""The drawn layout of `fsmlang draw`: edges clear of their labels (Graphviz's own coordinates, from
`dot -Tjson`), labels inside their nodes and arrowheads off the labels (the python engine), merged
states labelled as classes, refusals that suggest what would help."""

from __future__ import annotations

import itertools
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from fsmlang.cli import main

ROOT = Path(__file__).resolve().parents[2]
TEAM = ROOT / "specs" / "team_forage.fsp"
CLEARANCE = 1.0  # [pt] between an edge's stroke and the text of any edge label


def _bezier_points(points: list) -> np.ndarray:
    """Points along a cubic B-spline path as Graphviz writes it (1 + 3k control points)."""
    p = np.array(points, float)
    t = np.linspace(0.0, 1.0, 40)[:, None]
    out = [(1 - t) ** 3 * p[i] + 3 * (1 - t) ** 2 * t * p[i + 1] + 3 * (1 - t) * t ** 2 * p[i + 2]
           + t ** 3 * p[i + 3] for i in range(0, len(p) - 3, 3)]
    return np.vstack(out)


def _label_boxes(edge: dict) -> list[tuple[str, float, float, float, float]]:
    """(text, x0, x1, y0, y1) of every line of an edge's label: its width as Graphviz measured it,
    from the descent (a quarter of the font size below the baseline) to the ascent."""
    boxes = []
    size = 10.0
    for op in edge.get("_ldraw_", []):
        if op["op"] == "F":
            size = op["size"]
        elif op["op"] == "T":
            x, y = op["pt"]
            w = op["width"]
            x0 = {"c": x - w / 2, "l": x, "r": x - w}[op["align"]]
            boxes.append((op["text"], x0, x0 + w, y - 0.25 * size, y + 0.75 * size))
    return boxes


def worst_clearance(dot_text: str, own_only: bool) -> tuple[float, str]:
    """The smallest gap [pt] between an edge's stroke (half its pen width either side of the spline)
    and the text of its own label (or, not `own_only`, of any edge's), and that label."""
    layout = json.loads(subprocess.run(["dot", "-Tjson"], input=dot_text.encode(), capture_output=True,
                                       check=True).stdout)
    edges = layout.get("edges", [])
    every = [b for e in edges for b in _label_boxes(e)]
    worst = (np.inf, "")
    for e in edges:
        half = float(e.get("penwidth", 1.0)) / 2
        for op in e.get("_draw_", []):
            if op["op"] not in ("b", "B"):
                continue
            pts = _bezier_points(op["points"])
            for text, x0, x1, y0, y1 in _label_boxes(e) if own_only else every:
                dx = np.maximum(0, np.maximum(x0 - pts[:, 0], pts[:, 0] - x1))
                dy = np.maximum(0, np.maximum(y0 - pts[:, 1], pts[:, 1] - y1))
                worst = min(worst, (float(np.hypot(dx, dy).min()) - half, text))
    return worst


@pytest.fixture(scope="module")
def unsafe_trace(tmp_path_factory):
    out = tmp_path_factory.mktemp("traces")
    assert main(["check", str(TEAM), "--trace-dir", str(out)]) == 1
    return out / "team_forage.UNSAFE_TEAM.property.json"


def _traced(trace, radius: int) -> str:
    from fsmlang.commands._target import load_target
    from fsmlang.report.dot import lts_to_dot
    from fsmlang.report.trace_view import neighbourhood, trace_highlight
    from fsmlang.report.tracefile import read_trace

    t = load_target(str(TEAM), "UNSAFE_TEAM")
    hl = trace_highlight(t.lts, read_trace(str(trace), t.name))
    return lts_to_dot(*neighbourhood(t.lts, hl, radius))


def test_the_trace_alone_has_every_edge_clear_of_every_label(unsafe_trace):
    gap, label = worst_clearance(_traced(unsafe_trace, 0), own_only=False)
    assert gap >= CLEARANCE, f"an edge runs {gap:.1f} pt from the text of {label!r}"


def test_every_edge_of_a_neighbourhood_clears_its_own_label(unsafe_trace):
    # (in a denser neighbourhood, radius 2 here, Graphviz still routes a few edges across labels)
    gap, label = worst_clearance(_traced(unsafe_trace, 1), own_only=True)
    assert gap >= CLEARANCE, f"an edge runs {gap:.1f} pt from the text of its label {label!r}"


def test_a_plain_drawing_has_its_edges_clear_of_the_labels(hom_for_lts):
    from fsmlang.report.dot import lts_to_dot

    gap, label = worst_clearance(lts_to_dot(hom_for_lts), own_only=False)
    assert gap >= CLEARANCE, f"an edge runs {gap:.1f} pt from the text of {label!r}"


# ---- the python engine (networkx + matplotlib) ----------------------------------------------------

def _python_drawing(lts, highlight=None):
    """The axis the python engine draws `lts` on, drawn, and its renderer."""
    from fsmlang.report.picture import _draw_on, _figure, _spread

    plt, fig, axes = _figure(1, lts.n_states)
    _draw_on(axes[0], lts, highlight)
    _spread(fig, axes)
    fig.canvas.draw()
    return plt, fig, axes[0], fig.canvas.get_renderer()


@pytest.mark.parametrize("source", ["hom_for", "loops", "trace"])
def test_the_python_engine_keeps_labels_in_their_states_and_arrowheads_off_labels(source, tmp_path,
                                                                                  unsafe_trace):
    from fsmlang.commands._target import load_target
    from fsmlang.report.picture import arrowheads
    from fsmlang.report.trace_view import neighbourhood, trace_highlight
    from fsmlang.report.tracefile import read_trace

    highlight = None
    if source == "trace":  # long composite names, close together
        t = load_target(str(TEAM), "UNSAFE_TEAM")
        lts, highlight = neighbourhood(t.lts, trace_highlight(t.lts, read_trace(str(unsafe_trace))), 0)
    else:
        spec = ROOT / "specs" / "hom_for.fsp" if source == "hom_for" else tmp_path / "loops.fsp"
        if source == "loops":
            spec.write_text("P = (a -> P | b -> Q),\nQ = (c -> END | d -> ERROR | e -> P).\n")
        lts = load_target(str(spec)).lts
    plt, fig, ax, renderer = _python_drawing(lts, highlight)
    try:
        states = [t for t in ax.texts if t.get_gid() == "state"]
        assert len(states) == lts.n_states + lts.has_error
        boxes = [t.get_bbox_patch().get_window_extent(renderer) for t in states]
        for t, box in zip(states, boxes):
            text = t.get_window_extent(renderer)
            assert box.x0 < text.x0 and text.x1 < box.x1 and box.y0 < text.y0 and text.y1 < box.y1
        for a, b in itertools.combinations(boxes, 2):
            assert not a.overlaps(b)
        labels = boxes + [t.get_window_extent(renderer) for t in ax.texts if t.get_gid() == "action"]
        edges = arrowheads(ax)
        assert len(edges) == len({(s, d) for s, _, d in lts.transitions})
        for e in edges:
            paths, _ = e._get_path_in_displaycoord()
            head = np.array([v for v, code in paths[-1].iter_segments(simplify=False)
                             if code != paths[-1].CLOSEPOLY])[:, :2]  # the arrowhead's outline
            for box in labels:
                inside = ((head[:, 0] > box.x0 + 0.5) & (head[:, 0] < box.x1 - 0.5)
                          & (head[:, 1] > box.y0 + 0.5) & (head[:, 1] < box.y1 - 0.5))
                assert not inside.any(), "an arrowhead lies on a label"
    finally:
        plt.close(fig)
