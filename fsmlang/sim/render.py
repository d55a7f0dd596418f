"""Pictures of runs: animated GIF or MP4 and PNG snapshots (robots coloured by FSM state, with headings,
trails, teams, ball, slots, goal, bins and a time stamp; on request each robot's field of view, sensing
range and ID), metric-over-time plot, force quiver with its colour bar.

matplotlib is imported inside the functions and drawn through the Agg canvas (no GUI, no pyplot
state) with constrained layout, so no label is clipped and the legend has its own column; a
formation is shown in a window that follows the team, with a map of the whole arena beside it.
Colours come from sim/palette.py, as the studio's. Pillow assembles the GIF. Files are written
atomically (temp file + rename).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..fileio import write_atomically
from . import palette
from .tasks.base import TaskSim
from .world import probe_repulsion

FRAME_DPI = 100
FRAME_WIDTH = 9.0  # [in] at FRAME_DPI: 900 px wide
MIN_DRAWN = 0.012  # smallest drawn robot radius, as a fraction of the view's longer side
TRAIL_SECONDS = 3.0  # [s] of simulated time each robot's trail shows
DISPLAY_OPTIONS = ("fov", "range", "ids")  # what `simulate --show` adds: field of view, sensing range, IDs
FOLLOW_MIN_WIDTH = 8.0  # [m] narrowest view that follows a formation
FOLLOW_MARGIN = 2.0  # [m] around the team and its slots in that view
FOLLOW_ASPECT = 1.6  # width / height of that view
FOV_DRAWN = 0.12  # radius of a field of view with no range limit, as a fraction of the view's longer side


def snapshot(sim: TaskSim, trail: list[np.ndarray] | None = None) -> dict:
    """What a frame shows, copied out of the world now; `trail`: the robots' recent positions."""
    vel = sim.vel
    moving = np.einsum("ij,ij->i", vel, vel) > 1e-10
    heading = sim.heading.copy()
    if sim.options.kinematics == "holonomic":  # a holonomic disc faces the way it moves
        heading[moving] = np.arctan2(vel[moving, 1], vel[moving, 0])
    snap = {"pos": sim.pos.copy(), "heading": heading, "states": sim.states_by_robot(),
            "step": sim.step_count, "trail": [] if trail is None else list(trail)}
    if hasattr(sim, "attractors"):
        snap["attractors"] = {c: (a.copy(), sim.attractor_status[c].copy())
                              for c, a in sim.attractors.items()}
        snap["delivered"] = dict(sim.delivered)
    if hasattr(sim, "ball"):
        snap["ball"] = sim.ball.copy()
        snap["goals"] = list(sim.goals)
    if hasattr(sim, "slots"):
        snap["slots"] = sim.slots()
    return snap


def state_colours(sim: TaskSim) -> dict[str, str]:
    """A distinct colour for every state of the run's specs (the palette's, as the studio's)."""
    return palette.state_colours(palette.run_state_names(sim))


def follows_team(sim: TaskSim) -> bool:
    """Whether pictures of `sim` show a window that follows the team (formation: a small unit in a
    large arena) instead of the whole arena."""
    return hasattr(sim, "slots")


def view_limits(sim: TaskSim, snap: dict) -> tuple[float, float, float, float]:
    """(x_min, x_max, y_min, y_max) [m] a frame shows: the arena with a margin, or a window of
    FOLLOW_ASPECT around the team and its slots, kept inside the arena."""
    a = sim.arena
    if not follows_team(sim):
        pad = 0.02 * max(a.size)
        return a.x_min - pad, a.x_max + pad, a.y_min - pad, a.y_max + pad
    pts = np.vstack([snap["pos"], snap["slots"]])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = hi - lo + 2 * FOLLOW_MARGIN
    w = max(FOLLOW_MIN_WIDTH, span[0], span[1] * FOLLOW_ASPECT)
    h = w / FOLLOW_ASPECT
    centre = (lo + hi) / 2
    out = []
    for c, size, low, high in ((centre[0], w, a.x_min, a.x_max), (centre[1], h, a.y_min, a.y_max)):
        if size < high - low:  # slide the window back inside the arena
            c = min(max(c, low + size / 2), high - size / 2)
        out += [c - size / 2, c + size / 2]
    return out[0], out[1], out[2], out[3]


def _figure(sim: TaskSim, width: float = FRAME_WIDTH):
    """A figure laid out by matplotlib's constrained layout (nothing clipped, nothing overlapping):
    the arena (axes "main") and a column at its right for the legend ("side"), with an overview
    map of the whole arena under it ("map") when the view follows the team."""
    from matplotlib.figure import Figure

    if follows_team(sim):
        aspect = 1 / FOLLOW_ASPECT
        mosaic, heights = [["main", "side"], ["main", "map"]], [1.0, 1.0]
    else:
        w, h = sim.arena.size
        aspect = h / w
        mosaic, heights = [["main", "side"]], [1.0]
    plot_w = width * 0.66
    fig = Figure(figsize=(width, max(4.5, plot_w * aspect + 1.4)), dpi=FRAME_DPI, layout="constrained")
    axes = fig.subplot_mosaic(mosaic, width_ratios=[3.0, 1.0], height_ratios=heights)
    return fig, axes


def _draw_pitch(ax, sim: TaskSim) -> list:
    """Soccer markings: sector grid, halfway line, centre circle, goals in the colour of the team
    that defends them; returns legend handles."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Rectangle

    from .tasks.sectors import FIELD_LENGTH, FIELD_WIDTH
    from .tasks.soccer import GOAL_HALF_WIDTH

    ax.add_patch(Rectangle((-FIELD_LENGTH / 2, -FIELD_WIDTH / 2), FIELD_LENGTH, FIELD_WIDTH,
                           color="#e8f5e9", zorder=0))
    for k in (1, 2):
        ax.axvline(-FIELD_LENGTH / 2 + k * FIELD_LENGTH / 3, color="#9e9e9e", lw=0.8, ls=":")
        ax.axhline(-FIELD_WIDTH / 2 + k * FIELD_WIDTH / 3, color="#9e9e9e", lw=0.8, ls=":")
    ax.plot([0, 0], [-FIELD_WIDTH / 2, FIELD_WIDTH / 2], color="white", lw=2, zorder=1)
    ax.add_patch(Circle((0, 0), 0.25, fill=False, ec="white", lw=2, zorder=1))
    for x, colour in ((sim.arena.x_min, palette.TEAM_COLOURS[0]), (sim.arena.x_max, palette.TEAM_COLOURS[1])):
        depth = 0.06 if x < 0 else -0.06
        ax.add_patch(Rectangle((x - depth if x < 0 else x, -GOAL_HALF_WIDTH), abs(depth),
                               2 * GOAL_HALF_WIDTH, color=colour, alpha=0.6, zorder=2,
                               clip_on=False))
    return [Line2D([], [], marker="o", ls="", ms=10, mfc=c, mec="black", label=f"{t} team")
            for t, c in zip(("west", "east"), palette.TEAM_COLOURS)] + \
        [Line2D([], [], marker="o", ls="", ms=7, mfc=palette.BALL_COLOUR, mec="black", label="ball")]


def _draw_objects(ax, sim: TaskSim, snap: dict) -> list:
    """Arena walls, obstacles, attractors and bins, the pitch, the goal and slots; legend handles."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Rectangle

    a = sim.arena
    handles: list = []
    ax.add_patch(Rectangle((a.x_min, a.y_min), a.x_max - a.x_min, a.y_max - a.y_min, fill=False,
                           lw=2, ec="black", zorder=2))
    if len(a.obstacles):
        for x, y, r in a.obstacles:
            ax.add_patch(Circle((x, y), r, color=palette.OBSTACLE_COLOUR, zorder=2))
        handles.append(Line2D([], [], marker="o", ls="", ms=10, color=palette.OBSTACLE_COLOUR,
                              label="obstacle"))
    if "attractors" in snap:
        for c, (pts, status) in snap["attractors"].items():
            colour = palette.OBJECT_COLOURS[c]
            ax.add_patch(Circle(tuple(sim.bins[c]), 0.6, fill=True, fc=colour, alpha=0.15,
                                ec=colour, lw=2, zorder=1))
            ax.annotate(f"{c} bin", tuple(sim.bins[c]), ha="center", va="center", fontsize=8,
                        color=colour, zorder=1)
            free = status == 0
            ax.scatter(pts[free, 0], pts[free, 1], s=22, c=colour, marker="s", zorder=3)
            held = status == 1
            ax.scatter(pts[held, 0], pts[held, 1], s=40, c=colour, marker="s",
                       edgecolors="black", zorder=6)
            handles.append(Line2D([], [], marker="s", ls="", ms=6, color=colour,
                                  label=f"{c} attractor"))
    if "ball" in snap:
        handles += _draw_pitch(ax, sim)
    if "slots" in snap:
        from .tasks.formation import GOAL, GOAL_RADIUS

        ax.add_patch(Circle(tuple(GOAL), GOAL_RADIUS, fc="#fff3bf", ec="black", ls="--", lw=1.5,
                            zorder=1, gid="goal"))
        # the label above the marker, clear of it (and of a robot standing on the goal)
        ax.annotate("goal", (GOAL[0], GOAL[1] + GOAL_RADIUS), xytext=(0, 4), textcoords="offset points",
                    ha="center", va="bottom", fontsize=8, zorder=8)
        sl = snap["slots"]
        for p, q in zip(snap["pos"], sl):
            ax.plot([p[0], q[0]], [p[1], q[1]], color="black", lw=0.8, zorder=3)
        ax.scatter(sl[:, 0], sl[:, 1], s=60, marker="x", c="black", lw=1.8, zorder=7)
        handles.append(Line2D([], [], marker="x", ls="", ms=7, mew=1.8, color="black", label="slot"))
    return handles


def _draw_sensing(ax, sim: TaskSim, snap: dict, colours: dict, show: frozenset, reach: float) -> list:
    """Each robot's field of view (a wedge) and sensing range (a dashed circle), as asked; handles.

    A field of view with no range limit is drawn `reach` [m] long; a 360 degree one is no wedge.
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Wedge

    fov, rng = sim.options.fov, sim.sensing_range
    handles = []
    for p, s, h in zip(snap["pos"], snap["states"], snap["heading"]):
        colour = colours.get(s, palette.OFF_COLOUR)
        if "fov" in show and fov < 360.0:
            centre = np.degrees(h)
            ax.add_patch(Wedge(tuple(p), rng or reach, centre - fov / 2, centre + fov / 2,
                               fc=colour, alpha=0.15, ec=colour, lw=0.8, zorder=2, gid="fov"))
        if "range" in show and rng is not None:
            ax.add_patch(Circle(tuple(p), rng, fill=False, ec=colour, ls="--", lw=0.8, zorder=2,
                                gid="range"))
    if "fov" in show:
        handles.append(Line2D([], [], marker=">", ls="", ms=8, color="#cccccc",
                              label=f"field of view {fov:g}°"))
    if "range" in show:
        label = f"sensing range {rng:g} m" if rng is not None else "sensing range: no limit"
        handles.append(Line2D([], [], ls="--", color="#777777", label=label))
    return handles


def _draw_robots(ax, sim: TaskSim, snap: dict, colours: dict, radius: float, show: frozenset) -> None:
    """Robots (state colour; in soccer the team's body with the state as an inner disc), headings,
    trails (the team's colour in soccer) and, when asked, their IDs."""
    from matplotlib.patches import Circle

    team = getattr(sim, "team", None)
    if snap.get("trail"):
        path = np.stack(snap["trail"] + [snap["pos"]])  # (samples, n, 2)
        jump = np.linalg.norm(np.diff(path, axis=0), axis=2) > 0.5 * sim.robot.v_max  # a restart
        for i in range(path.shape[1]):
            cut = np.flatnonzero(jump[:, i])
            start = int(cut[-1]) + 1 if len(cut) else 0  # only the part since the last jump
            colour = palette.TRAIL_COLOUR if team is None else palette.TEAM_COLOURS[int(team[i])]
            ax.plot(path[start:, i, 0], path[start:, i, 1], color=colour, lw=1.2, alpha=0.6,
                    zorder=3, gid="trail")
    for i, (p, s, h) in enumerate(zip(snap["pos"], snap["states"], snap["heading"])):
        colour = colours.get(s, palette.OFF_COLOUR)
        if team is None:
            ax.add_patch(Circle(tuple(p), radius, fc=colour, ec="black", lw=1.0, zorder=4, gid="robot"))
        else:  # the body in the team's colour, the state as a disc inside it
            ax.add_patch(Circle(tuple(p), radius, fc=palette.TEAM_COLOURS[int(team[i])], ec="black",
                                lw=1.0, zorder=4, gid="robot"))
            ax.add_patch(Circle(tuple(p), 0.55 * radius, fc=colour, ec="white", lw=1.0, zorder=5))
        tip = p + radius * np.array([np.cos(h), np.sin(h)])
        ax.plot([p[0], tip[0]], [p[1], tip[1]], color="black", lw=1.5, zorder=6)
        if "ids" in show:
            ax.annotate(str(i), tuple(p), xytext=(5, 5), textcoords="offset points", fontsize=7,
                        zorder=9, gid="robot-id",
                        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8})


def _draw_overview(ax, sim: TaskSim, snap: dict, view: tuple) -> None:
    """The whole arena, small: obstacles, the goal, the robots and the window the main view shows."""
    from matplotlib.patches import Circle, Rectangle

    a = sim.arena
    ax.set_xlim(a.x_min, a.x_max)
    ax.set_ylim(a.y_min, a.y_max)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title("whole arena", fontsize=8)
    for x, y, r in a.obstacles:
        ax.add_patch(Circle((x, y), r, color=palette.OBSTACLE_COLOUR))
    if "slots" in snap:
        from .tasks.formation import GOAL, GOAL_RADIUS

        ax.add_patch(Circle(tuple(GOAL), max(GOAL_RADIUS, 0.02 * max(a.size)), fc="#fff3bf", ec="black"))
    ax.scatter(snap["pos"][:, 0], snap["pos"][:, 1], s=4, c="black")
    x0, x1, y0, y1 = view
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, ec="#c92a2a", lw=1.2, gid="window"))


def draw_scene(axes: dict, sim: TaskSim, snap: dict, show=frozenset(), caption: str | None = None) -> None:
    """A frame on the axes of `_figure`: the arena (or the window following the team, with the
    overview map), task objects, robots, a title with `caption` as its second line, a time stamp,
    and the legend in its own column; `show`: any of DISPLAY_OPTIONS."""
    from matplotlib.lines import Line2D

    show = frozenset(show)
    ax = axes["main"]
    view = view_limits(sim, snap)
    ax.set_xlim(view[0], view[1])
    ax.set_ylim(view[2], view[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]", fontsize=10)
    ax.set_ylabel("y [m]", fontsize=10)
    ax.tick_params(labelsize=9)
    handles = _draw_objects(ax, sim, snap)
    colours = state_colours(sim)
    longer = max(view[1] - view[0], view[3] - view[2])
    # a robot is drawn at least MIN_DRAWN of the view's size across, so its state colour reads
    radius = max(sim.robot.radius, MIN_DRAWN * longer)
    handles += _draw_sensing(ax, sim, snap, colours, show, FOV_DRAWN * longer)
    _draw_robots(ax, sim, snap, colours, radius, show)
    if "ball" in snap:
        from matplotlib.patches import Circle

        from .tasks.soccer import BALL_RADIUS

        ax.add_patch(Circle(tuple(snap["ball"]), BALL_RADIUS, fc=palette.BALL_COLOUR, ec="black",
                            lw=1.2, zorder=7))
    handles += [Line2D([], [], marker="o", ls="", ms=8, color=c, label=s) for s, c in colours.items()]
    side = axes["side"]
    side.axis("off")
    side.legend(handles=handles, loc="upper left", fontsize=8, frameon=False, title="state / object",
                title_fontsize=8)
    if "map" in axes:
        _draw_overview(axes["map"], sim, snap, view)
    title = sim.name
    if "delivered" in snap:
        title += "   delivered " + ", ".join(f"{c} {k}" for c, k in snap["delivered"].items())
    if "goals" in snap:
        title += f"   goals west {snap['goals'][0]} : {snap['goals'][1]} east"
    if caption:
        title += "\n" + caption
    ax.set_title(title, fontsize=10, loc="left")
    ax.set_title(f"t = {snap['step'] * sim.dt:.1f} s", loc="right", fontsize=10, family="monospace",
                 bbox={"fc": "white", "ec": "#999999"})


def scene_figure(sim: TaskSim, snap: dict, show=frozenset()):
    """One frame as a matplotlib Figure (drawn, laid out on the first canvas draw)."""
    fig, axes = _figure(sim)
    draw_scene(axes, sim, snap, show)
    return fig


def _to_rgb(fig) -> np.ndarray:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()


def scene_image(sim: TaskSim, snap: dict, path: str | Path | None = None,
                show=frozenset()) -> np.ndarray:
    """One frame as an RGB array; also saved as PNG when `path` is given."""
    rgb = _to_rgb(scene_figure(sim, snap, show))
    if path is not None:
        _save_png(rgb, path)
    return rgb


def _save_png(rgb: np.ndarray, path: str | Path) -> None:
    import io

    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(rgb).save(buf, format="PNG")
    write_atomically(path, buf.getvalue())


def check_mp4() -> None:
    """UsageError unless matplotlib can write MP4 (it needs the ffmpeg program on PATH)."""
    from matplotlib.animation import writers

    from ..diagnostics import UsageError

    if not writers.is_available("ffmpeg"):
        raise UsageError("--render FILE.mp4 needs the ffmpeg program on PATH (matplotlib writes MP4 "
                         "through it), and none was found; use --render FILE.gif instead")


def write_animation(sim: TaskSim, snaps: list[dict], path: str | Path, fps: float = 10.0,
                    show=frozenset()) -> int:
    """An animated GIF, or an MP4 (through ffmpeg) for a .mp4 path; returns the frames written."""
    import io

    from PIL import Image

    if not snaps:
        raise ValueError("write_animation: no frames recorded")
    path = Path(path)
    if path.suffix.lower() == ".mp4":
        return _write_mp4(sim, snaps, path, fps, show)
    frames = [Image.fromarray(scene_image(sim, s, show=show)).convert("P", palette=Image.ADAPTIVE)
              for s in snaps]
    buf = io.BytesIO()
    frames[0].save(buf, format="GIF", save_all=True, append_images=frames[1:],
                   duration=max(20, round(1000 / fps)), loop=0)
    write_atomically(path, buf.getvalue())
    return len(frames)


def _write_mp4(sim: TaskSim, snaps: list[dict], path: Path, fps: float, show=frozenset()) -> int:
    """MP4 through matplotlib's ffmpeg writer, to a temporary name renamed on success."""
    import os

    from matplotlib.animation import FFMpegWriter

    from ..fileio import folders_to_make, refuse_read_only

    refuse_read_only(path)
    for folder in folders_to_make(path.parent, path):
        folder.mkdir(exist_ok=True)
    fig, axes = _figure(sim)
    tmp = path.with_name(f".{path.name}.tmp.mp4")
    writer = FFMpegWriter(fps=fps)
    try:
        with writer.saving(fig, str(tmp), FRAME_DPI):
            for snap in snaps:
                for ax in axes.values():
                    ax.clear()
                draw_scene(axes, sim, snap, show)
                writer.grab_frame()
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return len(snaps)


def metric_plot(sim: TaskSim, path: str | Path) -> None:
    """Each recorded metric against simulated time, as a PNG."""
    _save_png(_to_rgb(metric_figure(sim)), path)


def metric_figure(sim: TaskSim):
    """Each recorded metric against simulated time (objects' and teams' in their colours)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8, 4), dpi=100, layout="constrained")  # room for every label
    ax = fig.add_subplot(1, 1, 1)
    if sim.history:
        t = np.array([h["step"] for h in sim.history]) * sim.dt
        for key in sim.history[0]:
            if key != "step":
                ax.plot(t, [h[key] for h in sim.history], label=key, color=palette.metric_colour(key))
        ax.legend(fontsize=9)
    ax.set_xlabel("time [s]", fontsize=10)
    ax.tick_params(labelsize=9)
    ax.grid(alpha=0.3)
    ax.set_title(f"{sim.name}: metrics over time", fontsize=11)
    return fig


def force_field(sim: TaskSim, robot: int = 0, grid: int = 25,
                limits: tuple[float, float, float, float] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(points (g*g, 2), total virtual force there) for `robot` as if it stood at each grid point
    of the arena (or of `limits`, (x_min, x_max, y_min, y_max) [m]).

    The force is the robot's current behaviour (the schemas of its FSM state) evaluated with the
    targets it perceived last step, the other robots where they are, walls and obstacles.
    """
    from .schemas import Percepts

    pc = sim.last_percepts
    if pc is None:
        raise ValueError("force_field: step the simulation at least once first")
    a = sim.arena
    x0, x1, y0, y1 = limits or (a.x_min, a.x_max, a.y_min, a.y_max)
    xs = np.linspace(max(x0, a.x_min), min(x1, a.x_max), grid + 2)[1:-1]
    ys = np.linspace(max(y0, a.y_min), min(y1, a.y_max), grid + 2)[1:-1]
    pts = np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)
    k = len(pts)
    others = np.delete(np.arange(sim.n), robot)
    vel = np.broadcast_to(sim.vel[robot], (k, 2)).copy()
    rep = probe_repulsion(pts, vel, sim.pos[others], sim.vel[others], sim.arena, sim.robot, sim.gains)
    probe = Percepts(pts, vel, sim.robot.v_max, sim.robot.radius, rep,
                     np.broadcast_to(pc.wander[robot], (k, 2)), pc.obstacles,
                     (np.zeros(0, np.intp), np.zeros(0, np.intp)),
                     {n: np.broadcast_to(t[robot], (k, 2)) for n, t in pc.targets.items()},
                     {n: np.broadcast_to(t[robot], (k, 2)) for n, t in pc.target_vel.items()})
    for g in sim.groups:
        hit = np.nonzero(g.rows == robot)[0]
        if len(hit):
            state = g.controller.state_names[int(g.controller.states[hit[0]])]
            return pts, g.behaviours[state].command(probe, np.arange(k))
    raise ValueError(f"force_field: no robot {robot}")


def attracting_robot(sim: TaskSim) -> int | None:
    """The first robot whose current behaviour holds a Ge & Cui attraction (worth a force map)."""
    for g in sim.groups:
        names = g.controller.state_names
        for local, s in enumerate(g.controller.states):
            if any(schema.name == "attract" for _, schema in g.behaviours[names[int(s)]].terms):
                return int(g.rows[local])
    return None


def field_figure(sim: TaskSim, robot: int = 0, grid: int = 25, show=frozenset()):
    """The paper's Fig. 4 as a Figure: arrows of the total virtual force on `robot` over the view,
    coloured by its magnitude (capped at a_max, which is all the robot can use), with a colour bar."""
    from matplotlib.patches import Circle

    snap = snapshot(sim)
    fig, axes = _figure(sim)
    state = sim.states_by_robot()[robot]
    draw_scene(axes, sim, snap, show, caption=f"total virtual force on robot {robot} ({state})")
    ax = axes["main"]
    pts, force = force_field(sim, robot, grid, view_limits(sim, snap))
    mag = np.linalg.norm(force, axis=1)
    unit = force / np.maximum(mag, 1e-12)[:, None]
    shown = np.minimum(mag, sim.robot.a_max)
    arrows = ax.quiver(pts[:, 0], pts[:, 1], unit[:, 0], unit[:, 1], shown, cmap="viridis",
                       pivot="mid", scale=grid * 1.3, width=0.003, zorder=3, clim=(0.0, sim.robot.a_max))
    fig.colorbar(arrows, ax=ax, shrink=0.8, pad=0.02).set_label(
        "force [m/s²], capped at a_max", fontsize=9)
    ax.add_patch(Circle(tuple(sim.pos[robot]), sim.robot.radius * 1.6, fill=False, ec="black",
                        lw=2, zorder=7))
    return fig


def quiver_plot(sim: TaskSim, path: str | Path, robot: int = 0, grid: int = 25,
                show=frozenset()) -> None:
    """The force map of `field_figure`, as a PNG."""
    _save_png(_to_rgb(field_figure(sim, robot, grid, show)), path)
