"""Pictures of runs: animated GIF or MP4 and PNG snapshots (robots coloured by FSM state, with headings,
trails, teams, ball, slots, goal, bins and a time stamp), metric-over-time plot, force quiver.

matplotlib is imported inside the functions and drawn through the Agg canvas (no GUI, no pyplot
state); Pillow assembles the GIF. Files are written atomically (temp file + rename).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..fileio import write_atomically
from .tasks.base import TaskSim
from .world import probe_repulsion

OBJECT_COLOURS = {"red": "#d62728", "blue": "#1f77b4"}
TEAM_COLOURS = ("#1c3f94", "#c92a2a")  # west dark blue, east red: no state colour is either
FRAME_DPI = 100
FRAME_WIDTH = 9.0  # [in] at FRAME_DPI: 900 px wide
MIN_DRAWN = 0.012  # smallest drawn robot radius, as a fraction of the arena's longer side
TRAIL_SECONDS = 3.0  # [s] of simulated time each robot's trail shows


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


# Distinct colours for states (tab10 without its grey, red and blue, which the tasks' objects
# use), in the order the run's specs list their states; OFF is always grey.
_PALETTE = ("#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#bcbd22", "#17becf",
            "#393b79", "#637939", "#8c6d31", "#843c39", "#7b4173")


def state_colours(sim: TaskSim) -> dict[str, str]:
    """A distinct colour for every state of the run's specs."""
    names: list[str] = []
    for g in sim.groups:
        names += [s for s in g.controller.state_names if s not in names]
    out, k = {}, 0
    for s in names:
        if s.upper() == "OFF":
            out[s] = "#9e9e9e"
        else:
            out[s] = _PALETTE[k % len(_PALETTE)]
            k += 1
    return out


def _figure(sim: TaskSim, width: float = FRAME_WIDTH):
    """A figure with room for tick labels, axis labels and a legend to the right of the arena."""
    from matplotlib.figure import Figure

    w, h = sim.arena.size
    plot_w = width * 0.66
    fig = Figure(figsize=(width, max(4.0, plot_w * h / w + 1.4)), dpi=FRAME_DPI)
    ax = fig.add_axes((0.08, 0.1, 0.66, 0.8))
    pad = 0.02 * max(w, h)
    ax.set_xlim(sim.arena.x_min - pad, sim.arena.x_max + pad)
    ax.set_ylim(sim.arena.y_min - pad, sim.arena.y_max + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]", fontsize=10)
    ax.set_ylabel("y [m]", fontsize=10)
    ax.tick_params(labelsize=9)
    return fig, ax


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
    for x, colour in ((sim.arena.x_min, TEAM_COLOURS[0]), (sim.arena.x_max, TEAM_COLOURS[1])):
        depth = 0.06 if x < 0 else -0.06
        ax.add_patch(Rectangle((x - depth if x < 0 else x, -GOAL_HALF_WIDTH), abs(depth),
                               2 * GOAL_HALF_WIDTH, color=colour, alpha=0.6, zorder=2,
                               clip_on=False))
    return [Line2D([], [], marker="o", ls="", ms=10, mfc=c, mec="black", label=f"{t} team")
            for t, c in zip(("west", "east"), TEAM_COLOURS)] + \
        [Line2D([], [], marker="o", ls="", ms=7, mfc="white", mec="black", label="ball")]


def draw_scene(ax, sim: TaskSim, snap: dict) -> None:
    """Arena, obstacles, task objects, robots (state colour, heading, trail; team colour in
    soccer), a time stamp and a legend on a matplotlib Axes."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Rectangle

    a = sim.arena
    handles: list = []
    ax.add_patch(Rectangle((a.x_min, a.y_min), a.x_max - a.x_min, a.y_max - a.y_min, fill=False,
                           lw=2, ec="black", zorder=2))
    if len(a.obstacles):
        for x, y, r in a.obstacles:
            ax.add_patch(Circle((x, y), r, color="#555555", zorder=2))
        handles.append(Line2D([], [], marker="o", ls="", ms=10, color="#555555", label="obstacle"))
    if "attractors" in snap:
        for c, (pts, status) in snap["attractors"].items():
            colour = OBJECT_COLOURS[c]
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
                            zorder=1))
        ax.annotate("goal", tuple(GOAL), ha="center", va="center", fontsize=8, zorder=1)
        sl = snap["slots"]
        for p, q in zip(snap["pos"], sl):
            ax.plot([p[0], q[0]], [p[1], q[1]], color="black", lw=0.6, zorder=3)
        ax.scatter(sl[:, 0], sl[:, 1], s=30, marker="x", c="black", lw=1.2, zorder=3)
        handles.append(Line2D([], [], marker="x", ls="", ms=7, color="black", label="slot"))
    colours = state_colours(sim)
    team = getattr(sim, "team", None)
    # a robot is drawn at least MIN_DRAWN of the arena's size across, so its state colour reads
    radius = max(sim.robot.radius, MIN_DRAWN * max(sim.arena.size))
    if snap.get("trail"):
        path = np.stack(snap["trail"] + [snap["pos"]])  # (samples, n, 2)
        jump = np.linalg.norm(np.diff(path, axis=0), axis=2) > 0.5 * sim.robot.v_max  # a restart
        for i in range(path.shape[1]):
            cut = np.flatnonzero(jump[:, i])
            start = int(cut[-1]) + 1 if len(cut) else 0  # only the part since the last jump
            ax.plot(path[start:, i, 0], path[start:, i, 1], color="#444444", lw=1.2, alpha=0.6,
                    zorder=3)
    for i, (p, s, h) in enumerate(zip(snap["pos"], snap["states"], snap["heading"])):
        colour = colours.get(s, "grey")
        if team is None:
            ax.add_patch(Circle(tuple(p), radius, fc=colour, ec="black", lw=1.0, zorder=4))
        else:  # the body in the team's colour, the state as a disc inside it
            ax.add_patch(Circle(tuple(p), radius, fc=TEAM_COLOURS[int(team[i])], ec="black",
                                lw=1.0, zorder=4))
            ax.add_patch(Circle(tuple(p), 0.55 * radius, fc=colour, ec="white", lw=1.0, zorder=5))
        tip = p + radius * np.array([np.cos(h), np.sin(h)])
        ax.plot([p[0], tip[0]], [p[1], tip[1]], color="black", lw=1.5, zorder=6)
    if "ball" in snap:
        from .tasks.soccer import BALL_RADIUS

        ax.add_patch(Circle(tuple(snap["ball"]), BALL_RADIUS, fc="white", ec="black", lw=1.2,
                            zorder=7))
    handles += [Line2D([], [], marker="o", ls="", ms=8, color=c, label=s) for s, c in colours.items()]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8,
              frameon=False, title="state / object", title_fontsize=8)
    title = sim.name
    if "delivered" in snap:
        title += "   delivered " + ", ".join(f"{c} {k}" for c, k in snap["delivered"].items())
    if "goals" in snap:
        title += f"   goals west {snap['goals'][0]} : {snap['goals'][1]} east"
    ax.set_title(title, fontsize=10, loc="left")
    # the time stamp sits just above the arena's top right corner, clear of anything in the arena
    ax.text(1.0, 1.01, f"t = {snap['step'] * sim.dt:7.1f} s", transform=ax.transAxes, ha="right",
            va="bottom", fontsize=10, family="monospace",
            bbox={"fc": "white", "ec": "#999999"})


def _to_rgb(fig) -> np.ndarray:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()


def scene_image(sim: TaskSim, snap: dict, path: str | Path | None = None) -> np.ndarray:
    """One frame as an RGB array; also saved as PNG when `path` is given."""
    fig, ax = _figure(sim)
    draw_scene(ax, sim, snap)
    rgb = _to_rgb(fig)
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


def write_animation(sim: TaskSim, snaps: list[dict], path: str | Path, fps: float = 10.0) -> int:
    """An animated GIF, or an MP4 (through ffmpeg) for a .mp4 path; returns the frames written."""
    import io

    from PIL import Image

    if not snaps:
        raise ValueError("write_animation: no frames recorded")
    path = Path(path)
    if path.suffix.lower() == ".mp4":
        return _write_mp4(sim, snaps, path, fps)
    frames = [Image.fromarray(scene_image(sim, s)).convert("P", palette=Image.ADAPTIVE) for s in snaps]
    buf = io.BytesIO()
    frames[0].save(buf, format="GIF", save_all=True, append_images=frames[1:],
                   duration=max(20, round(1000 / fps)), loop=0)
    write_atomically(path, buf.getvalue())
    return len(frames)


def _write_mp4(sim: TaskSim, snaps: list[dict], path: Path, fps: float) -> int:
    """MP4 through matplotlib's ffmpeg writer, to a temporary name renamed on success."""
    import os

    from matplotlib.animation import FFMpegWriter

    from ..fileio import folders_to_make, refuse_read_only

    refuse_read_only(path)
    for folder in folders_to_make(path.parent, path):
        folder.mkdir(exist_ok=True)
    fig, ax = _figure(sim)
    tmp = path.with_name(f".{path.name}.tmp.mp4")
    writer = FFMpegWriter(fps=fps)
    try:
        with writer.saving(fig, str(tmp), FRAME_DPI):
            for snap in snaps:
                ax.clear()
                draw_scene(ax, sim, snap)
                writer.grab_frame()
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return len(snaps)


def metric_plot(sim: TaskSim, path: str | Path) -> None:
    """Each recorded metric against simulated time, as a PNG."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8, 4), dpi=100, layout="constrained")  # room for every label
    ax = fig.add_subplot(1, 1, 1)
    if sim.history:
        t = np.array([h["step"] for h in sim.history]) * sim.dt
        for key in sim.history[0]:
            if key != "step":
                ax.plot(t, [h[key] for h in sim.history], label=key)
        ax.legend(fontsize=9)
    ax.set_xlabel("time [s]", fontsize=10)
    ax.tick_params(labelsize=9)
    ax.grid(alpha=0.3)
    ax.set_title(f"{sim.name}: metrics over time", fontsize=11)
    _save_png(_to_rgb(fig), path)


def force_field(sim: TaskSim, robot: int = 0, grid: int = 25) -> tuple[np.ndarray, np.ndarray]:
    """(points (g*g, 2), total virtual force there) for `robot` as if it stood at each grid point.

    The force is the robot's current behaviour (the schemas of its FSM state) evaluated with the
    targets it perceived last step, the other robots where they are, walls and obstacles.
    """
    from .schemas import Percepts

    pc = sim.last_percepts
    if pc is None:
        raise ValueError("force_field: step the simulation at least once first")
    a = sim.arena
    xs = np.linspace(a.x_min, a.x_max, grid + 2)[1:-1]
    ys = np.linspace(a.y_min, a.y_max, grid + 2)[1:-1]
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


def quiver_plot(sim: TaskSim, path: str | Path, robot: int = 0, grid: int = 25) -> None:
    """The paper's Fig. 4: arrows of the total virtual force on `robot` over the field, as a PNG."""
    from matplotlib.patches import Circle

    pts, force = force_field(sim, robot, grid)
    fig, ax = _figure(sim, width=7.0)
    draw_scene(ax, sim, snapshot(sim))
    mag = np.linalg.norm(force, axis=1)
    unit = force / np.maximum(mag, 1e-12)[:, None]
    shown = np.minimum(mag, sim.robot.a_max)  # the robot cannot use more than a_max anyway
    ax.quiver(pts[:, 0], pts[:, 1], unit[:, 0], unit[:, 1], shown, cmap="viridis", pivot="mid",
              scale=grid * 1.3, width=0.003, zorder=3)
    state = sim.states_by_robot()[robot]
    ax.set_title(f"total virtual force on robot {robot} ({state}), t={sim.step_count * sim.dt:.1f} s",
                 fontsize=8)
    ax.add_patch(Circle(tuple(sim.pos[robot]), sim.robot.radius * 1.6, fill=False, ec="black",
                        lw=2, zorder=7))
    _save_png(_to_rgb(fig), path)
