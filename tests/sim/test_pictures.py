"""The drawn layout of the run pictures: texts that do not overlap and stay inside the figure, a colour
bar on the force map, robots large enough to see, one palette for the CLI and the studio."""

from __future__ import annotations

import itertools
import re
from pathlib import Path

import numpy as np
import pytest

from fsmlang.sim import make_task, palette, render

TASKS = {"foraging": 3, "soccer": None, "formation": 4}
MIN_ROBOT_PX = 12  # a robot in a formation's view is at least this many pixels across


def _sim(task: str, steps: int = 30, **params):
    sim = make_task(task, None, TASKS[task], 1, **params)
    for _ in range(steps):
        sim.step()
    return sim


def _drawn(fig):
    """The figure after a draw, and its renderer (text extents need one)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return canvas.get_renderer()


def _boxes(fig, renderer) -> dict:
    """The window extents of every text a reader needs: titles, axis labels, the legend, the colour
    bar's label."""
    main = next(a for a in fig.axes if a.get_label() == "main")
    out = {"title": main._left_title, "time": main._right_title, "xlabel": main.xaxis.label,
           "ylabel": main.yaxis.label}
    side = next(a for a in fig.axes if a.get_label() == "side")
    out["legend"] = side.get_legend()
    for a in fig.axes:
        if hasattr(a, "_colorbar"):
            out["colourbar"] = a.yaxis.label
    return {k: v.get_window_extent(renderer) for k, v in out.items() if v.get_visible()
            and (not hasattr(v, "get_text") or v.get_text())}


@pytest.mark.parametrize("task", sorted(TASKS))
def test_the_force_maps_texts_do_not_overlap_and_stay_in_the_figure(task):
    sim = _sim(task)
    fig = render.field_figure(sim, robot=0, grid=8)
    renderer = _drawn(fig)
    boxes = _boxes(fig, renderer)
    assert {"title", "time", "xlabel", "ylabel", "legend", "colourbar"} <= set(boxes)
    page = fig.bbox
    for name, b in boxes.items():
        assert page.x0 <= b.x0 and b.x1 <= page.x1 and page.y0 <= b.y0 and b.y1 <= page.y1, name
    for (m, a), (n, b) in itertools.combinations(boxes.items(), 2):
        assert not a.overlaps(b), f"{m} overlaps {n}"
    title = boxes["title"]
    # one title: the task's line and the force map's line in one text, with no second one over it
    main = next(a for a in fig.axes if a.get_label() == "main")
    assert main.title.get_text() == ""
    assert main._left_title.get_text().splitlines()[1].startswith("total virtual force on robot 0")
    assert title.height > 0


@pytest.mark.parametrize("task", sorted(TASKS))
def test_a_frames_texts_do_not_overlap(task):
    sim = _sim(task)
    fig = render.scene_figure(sim, render.snapshot(sim))
    renderer = _drawn(fig)
    boxes = _boxes(fig, renderer)
    for (m, a), (n, b) in itertools.combinations(boxes.items(), 2):
        assert not a.overlaps(b), f"{m} overlaps {n}"
    assert all(fig.bbox.x0 <= b.x0 and b.x1 <= fig.bbox.x1 for b in boxes.values())


def _robot_patches(fig):
    main = next(a for a in fig.axes if a.get_label() == "main")
    return main, [p for p in main.patches if p.get_gid() == "robot"]


def test_the_formation_view_follows_the_team_and_shows_its_robots_and_slots():
    sim = _sim("formation", 20)
    snap = render.snapshot(sim)
    fig = render.scene_figure(sim, snap)
    renderer = _drawn(fig)
    main, robots = _robot_patches(fig)
    assert len(robots) == 4
    for p in robots:
        assert p.get_window_extent(renderer).width >= MIN_ROBOT_PX
    x0, x1 = main.get_xlim()
    y0, y1 = main.get_ylim()
    assert x1 - x0 < 0.5 * sim.arena.size[0]  # a window, not the 30 m arena
    for x, y in np.vstack([snap["pos"], snap["slots"]]):
        assert x0 < x < x1 and y0 < y < y1
    # the whole arena is on the map beside, with the window marked
    overview = next(a for a in fig.axes if a.get_label() == "map")
    assert overview.get_xlim() == (sim.arena.x_min, sim.arena.x_max)
    assert [p.get_gid() for p in overview.patches].count("window") == 1


def test_the_goal_label_sits_clear_of_its_marker():
    from fsmlang.sim.tasks.formation import GOAL

    sim = _sim("formation", 1)
    sim.pos = sim.pos - sim.pos.mean(axis=0) + GOAL - np.array([2.0, 0.0])  # the team near the goal
    fig = render.scene_figure(sim, render.snapshot(sim))
    renderer = _drawn(fig)
    main = next(a for a in fig.axes if a.get_label() == "main")
    label = next(t for t in main.texts if t.get_text() == "goal")
    marker = next(p for p in main.patches if p.get_gid() == "goal")
    assert not label.get_window_extent(renderer).overlaps(marker.get_window_extent(renderer))


def test_soccer_trails_are_in_the_team_colours_and_the_east_team_is_orange():
    from matplotlib.colors import to_hex, to_rgb

    sim = _sim("soccer", 20)
    trail = [sim.pos.copy() + 0.01 * k for k in range(3)]
    fig = render.scene_figure(sim, render.snapshot(sim, trail))
    main = next(a for a in fig.axes if a.get_label() == "main")
    lines = [ln for ln in main.lines if ln.get_gid() == "trail"]
    assert len(lines) == sim.n
    assert {to_hex(ln.get_color()) for ln in lines} == set(palette.TEAM_COLOURS)
    r, g, b = to_rgb(palette.TEAM_COLOURS[1])
    assert r > 0.8 and 0.35 < g < 0.7 and b < 0.2  # orange, as docs/simulator.md calls it


def _lab(colour: str) -> np.ndarray:
    """CIE L*a*b* (D65) of a colour, for a perceptual distance."""
    from matplotlib.colors import to_rgb

    c = np.array(to_rgb(colour))
    c = np.where(c > 0.04045, ((c + 0.055) / 1.055) ** 2.4, c / 12.92)
    xyz = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]]) @ c
    xyz /= np.array([0.95047, 1.0, 1.08883])
    f = np.where(xyz > 0.008856, np.cbrt(xyz), 7.787 * xyz + 16 / 116)
    return np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])])


def test_no_state_colour_reads_as_an_object_team_or_obstacle():
    others = [*palette.OBJECT_COLOURS.values(), *palette.TEAM_COLOURS, palette.BALL_COLOUR,
              palette.OBSTACLE_COLOUR, palette.OFF_COLOUR]
    for s, o in itertools.product(palette.STATE_PALETTE, others):
        assert np.linalg.norm(_lab(s) - _lab(o)) > 25, (s, o)  # CIE76 delta E: clearly different
    for a, b in itertools.combinations(palette.STATE_PALETTE, 2):
        assert np.linalg.norm(_lab(a) - _lab(b)) > 20, (a, b)
    sim = _sim("foraging", 1)
    colours = render.state_colours(sim)
    assert np.linalg.norm(_lab(colours["DELIVER_RED"]) - _lab(palette.OBJECT_COLOURS["red"])) > 25


def test_the_studio_draws_with_the_same_palette():
    from fsmlang.studio.analysis import _scene

    sim = _sim("foraging", 1)
    assert _scene(sim)["colours"] == palette.scene_colours(sim)
    assert _scene(sim)["colours"]["states"] == render.state_colours(sim)
    js = (Path(palette.__file__).parents[1] / "studio" / "static" / "simulate.js").read_text()
    drawing = js[js.index("draw(f)"):]
    # the canvas takes every colour of the task's objects, teams and states from the scene
    assert not re.findall(r"#[0-9a-fA-F]{3,6}\b|\"(?:gold|orange|red|blue|grey)\"", drawing)


def test_fov_range_and_ids_are_drawn_on_request():
    sim = _sim("foraging", 5, fov=120.0)
    snap = render.snapshot(sim)
    plain = render.scene_figure(sim, snap)
    main = next(a for a in plain.axes if a.get_label() == "main")
    assert not [p for p in main.patches if p.get_gid() in ("fov", "range")]
    fig = render.scene_figure(sim, snap, show={"fov", "range", "ids"})
    main = next(a for a in fig.axes if a.get_label() == "main")
    wedges = [p for p in main.patches if p.get_gid() == "fov"]
    assert len(wedges) == sim.n
    for w, h in zip(wedges, snap["heading"]):
        assert w.theta2 - w.theta1 == pytest.approx(120.0)
        assert (w.theta1 + w.theta2) / 2 == pytest.approx(np.degrees(h))
        assert w.r == sim.sensing_range
    rings = [p for p in main.patches if p.get_gid() == "range"]
    assert [r.radius for r in rings] == [sim.sensing_range] * sim.n
    ids = sorted(t.get_text() for t in main.texts if t.get_gid() == "robot-id")
    assert ids == [str(i) for i in range(sim.n)]
    legend = [t.get_text() for t in next(a for a in fig.axes if a.get_label() == "side").get_legend().texts]
    assert "field of view 120°" in legend and "sensing range 3 m" in legend


def test_a_field_of_view_with_no_range_limit_is_drawn_short():
    sim = _sim("soccer", 3, fov=270.0)
    fig = render.scene_figure(sim, render.snapshot(sim), show={"fov", "range"})
    main = next(a for a in fig.axes if a.get_label() == "main")
    wedges = [p for p in main.patches if p.get_gid() == "fov"]
    assert len(wedges) == sim.n and all(0 < w.r < 1.0 for w in wedges)
    assert not [p for p in main.patches if p.get_gid() == "range"]  # no limit: no ring


def test_show_on_the_command_line(tmp_path, capsys):
    from fsmlang.cli import main

    png = tmp_path / "f.png"
    assert main(["simulate", "foraging", "--robots", "2", "--steps", "5", "--param", "fov=90",
                 "--show", "fov,range,ids", "--render", str(png)]) == 0
    assert png.stat().st_size > 0
    capsys.readouterr()
    assert main(["simulate", "foraging", "--steps", "5", "--show", "fov,sonar", "--render", str(png)]) == 2
    assert "--show 'sonar': not a display option; choose from fov, range, ids" in capsys.readouterr().err


def test_show_without_pictures_is_refused(capsys):
    from fsmlang.cli import main

    assert main(["simulate", "foraging", "--steps", "5", "--show", "ids"]) == 2
    assert "--show draws on the pictures: give --render" in capsys.readouterr().err


def test_the_metric_plot_draws_objects_and_teams_in_their_colours():
    from matplotlib.colors import to_hex

    red, blue = palette.OBJECT_COLOURS["red"], palette.OBJECT_COLOURS["blue"]
    west, east = palette.TEAM_COLOURS
    for task, want in (("foraging", {"delivered_red": red, "delivered_blue": blue}),
                       ("soccer", {"goals_west": west, "goals_east": east})):
        fig = render.metric_figure(_sim(task, 40))
        lines = {ln.get_label(): to_hex(ln.get_color()) for ln in fig.axes[0].lines}
        assert {k: lines[k] for k in want} == want, task
