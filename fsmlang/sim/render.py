"""Pictures of runs: animated GIF (robots coloured by FSM state), metric-over-time plot, force quiver.

matplotlib is imported inside the functions and drawn through the Agg canvas (no GUI, no pyplot
state); Pillow assembles the GIF. Files are written atomically (temp file + rename).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..fileio import write_atomically
from .tasks.base import TaskSim
from .world import probe_repulsion

OBJECT_COLOURS = {"red": "#e41a1c", "blue": "#377eb8"}
FRAME_DPI = 80
MAX_FRAMES = 150  # a GIF keeps at most this many frames, evenly spaced over the run


def snapshot(sim: TaskSim) -> dict:
    """What a frame shows, copied out of the world now."""
    snap = {"pos": sim.pos.copy(), "states": sim.states_by_robot(), "step": sim.step_count}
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


# A state named after a colour is drawn in that colour (ACQUIRE_RED light red, DELIVER_RED dark red),
# so that a picture of a foraging run reads at a glance; OFF is grey; other states take NEUTRALS.
_HUES = {"RED": ("#ef9a9a", "#c62828"), "BLUE": ("#90caf9", "#1565c0"),
         "GREEN": ("#a5d6a7", "#2e7d32"), "YELLOW": ("#fff59d", "#f9a825")}
_NEUTRALS = ("#7e57c2", "#26a69a", "#8d6e63", "#ec407a", "#9e9d24", "#5c6bc0", "#ff7043")


def _state_colours(sim: TaskSim) -> dict[str, str]:
    """A colour for every state of the run's specs, stable by name."""
    names: list[str] = []
    for g in sim.groups:
        names += [s for s in g.controller.state_names if s not in names]
    out: dict[str, str] = {}
    k = 0
    for s in names:
        up = s.upper()
        hue = next((h for h in _HUES if h in up.split("_") or up.endswith(h)), None)
        if up == "OFF":
            out[s] = "#9e9e9e"
        elif hue is not None:
            light, dark = _HUES[hue]
            out[s] = dark if "DELIVER" in up or "CARRY" in up else light
        else:
            out[s] = _NEUTRALS[k % len(_NEUTRALS)]
            k += 1
    return out


def _figure(sim: TaskSim, width: float = 6.0):
    from matplotlib.figure import Figure

    w, h = sim.arena.size
    fig = Figure(figsize=(width, max(2.5, (width - 1.6) * h / w + 0.6)), dpi=FRAME_DPI)
    ax = fig.add_axes((0.06, 0.06, 0.68, 0.86))
    ax.set_xlim(sim.arena.x_min, sim.arena.x_max)
    ax.set_ylim(sim.arena.y_min, sim.arena.y_max)
    ax.set_aspect("equal")
    return fig, ax


def draw_scene(ax, sim: TaskSim, snap: dict) -> None:
    """Arena, obstacles, task objects and robots (coloured by state) on a matplotlib Axes."""
    from matplotlib.patches import Circle, Rectangle

    a = sim.arena
    ax.add_patch(Rectangle((a.x_min, a.y_min), a.x_max - a.x_min, a.y_max - a.y_min, fill=False,
                           lw=2, ec="black"))
    for x, y, r in a.obstacles:
        ax.add_patch(Circle((x, y), r, color="#444444"))
    if "attractors" in snap:
        for c, (pts, status) in snap["attractors"].items():
            ax.add_patch(Circle(tuple(sim.bins[c]), 0.6, fill=False, ec=OBJECT_COLOURS[c], lw=2))
            free = status == 0
            ax.scatter(pts[free, 0], pts[free, 1], s=12, c=OBJECT_COLOURS[c], marker="s")
            held = status == 1
            ax.scatter(pts[held, 0], pts[held, 1], s=30, c=OBJECT_COLOURS[c], marker="s",
                       edgecolors="black", zorder=5)
    if "ball" in snap:
        from .tasks.sectors import FIELD_LENGTH, FIELD_WIDTH

        for k in (1, 2):
            ax.axvline(-FIELD_LENGTH / 2 + k * FIELD_LENGTH / 3, color="#cccccc", lw=0.5)
            ax.axhline(-FIELD_WIDTH / 2 + k * FIELD_WIDTH / 3, color="#cccccc", lw=0.5)
        for x in (a.x_min, a.x_max):
            ax.plot([x, x], [-0.25, 0.25], color="gold", lw=5)
        ax.add_patch(Circle(tuple(snap["ball"]), 0.02, color="orange", zorder=6))
    if "slots" in snap:
        ax.scatter(snap["slots"][:, 0], snap["slots"][:, 1], s=20, marker="x", c="black")
    colours = _state_colours(sim)
    team = getattr(sim, "team", None)
    for i, (p, s) in enumerate(zip(snap["pos"], snap["states"])):
        edge = "black" if team is None else ("#003399" if team[i] == 0 else "#990000")
        ax.add_patch(Circle(tuple(p), sim.robot.radius, color=colours.get(s, "grey"), ec=edge,
                            lw=1.0, zorder=4))
    handles = [Circle((0, 0), 1, color=c) for c in colours.values()]
    ax.legend(handles, list(colours), loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=6,
              frameon=False)
    title = f"{sim.name}  t={snap['step'] * sim.dt:.1f} s"
    if "delivered" in snap:
        title += "  delivered " + " ".join(f"{c}:{k}" for c, k in snap["delivered"].items())
    if "goals" in snap:
        title += f"  goals west {snap['goals'][0]} : {snap['goals'][1]} east"
    ax.set_title(title, fontsize=8)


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


def write_gif(sim: TaskSim, snaps: list[dict], path: str | Path, fps: int = 10) -> int:
    """An animated GIF of the recorded snapshots; returns the number of frames written."""
    import io

    from PIL import Image

    if not snaps:
        raise ValueError("write_gif: no frames recorded")
    frames = [Image.fromarray(scene_image(sim, s)).convert("P", palette=Image.ADAPTIVE)
              for s in snaps]
    buf = io.BytesIO()
    frames[0].save(buf, format="GIF", save_all=True, append_images=frames[1:],
                   duration=int(1000 / fps), loop=0)
    write_atomically(path, buf.getvalue())
    return len(frames)


def metric_plot(sim: TaskSim, path: str | Path) -> None:
    """Each recorded metric against simulated time, as a PNG."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6, 3.2), dpi=100)
    ax = fig.add_subplot(1, 1, 1)
    if sim.history:
        t = np.array([h["step"] for h in sim.history]) * sim.dt
        for key in sim.history[0]:
            if key != "step":
                ax.plot(t, [h[key] for h in sim.history], label=key)
        ax.legend(fontsize=7)
    ax.set_xlabel("time [s]")
    ax.set_title(f"{sim.name}: metrics over time", fontsize=9)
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
