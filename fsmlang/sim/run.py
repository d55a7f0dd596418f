"""run_simulation: one checked, seeded run of a task, with metrics, trace and pictures written atomically."""

from __future__ import annotations

import io
import json
import math
import sys
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..diagnostics import UsageError
from ..fileio import write_atomically
from .env import check_count, make_task
from .render import snapshot
from .sizes import MAX_FRAMES, check_growth, check_run, check_steps
from .tasks.base import TaskSim, load_spec
from .tasks.registry import SHAPES, get_task


class ProgressBar:
    """A one-line progress bar on stderr, shown only when asked or when stderr is a terminal."""

    def __init__(self, total: int, enabled: bool | None = None, label: str = "simulate") -> None:
        self.total = max(1, total)
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self.label = label
        self._shown = -1

    def update(self, done: int) -> None:
        """Redraw when the whole percentage changes."""
        if not self.enabled:
            return
        pct = int(100 * done / self.total)
        if pct != self._shown:
            self._shown = pct
            bar = "#" * (pct // 4) + "-" * (25 - pct // 4)
            sys.stderr.write(f"\r{self.label} [{bar}] {pct:3d}% {done}/{self.total} steps")
            sys.stderr.flush()

    def close(self) -> None:
        """End the line."""
        if self.enabled and self._shown >= 0:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _check_finite(name: str, value) -> None:
    """Refuse a float argument that is NaN or infinite (UsageError naming it)."""
    if isinstance(value, float) and not math.isfinite(value):
        raise UsageError(f"{name} must be a finite number, got {value!r}")


def _draw_field(sim, gif: Path, attracted_only: bool, show=frozenset()) -> bool:
    """Draw `<stem>_field.png` for an attracted robot (or robot 0); False when none was attracted."""
    from .render import attracting_robot, quiver_plot

    robot = attracting_robot(sim)
    if robot is None and attracted_only:
        return False
    quiver_plot(sim, gif.with_name(gif.stem + "_field.png"), robot=robot or 0, show=show)
    return True


RENDER_SUFFIXES = (".gif", ".mp4", ".png")
DEFAULT_FPS = 10  # frames per second of an animation
MAX_DURATION = 20.0  # [s] an animation lasts the simulated time, at most this (then time-lapsed)


def _frame_count(steps: int, fps: float, duration: float | None) -> int:
    """How many frames an animation of the run holds, or UsageError past MAX_FRAMES."""
    shown = min(steps * TaskSim.dt, MAX_DURATION) if duration is None else duration
    k = max(2, round(fps * shown))
    if k > MAX_FRAMES:
        raise UsageError(f"--fps {fps:g} for {shown:g} s is {k:,} frames, more than the {MAX_FRAMES:,} "
                         "an animation may hold; lower --fps or --duration")
    return min(k, steps + 1)


def _frame_steps(steps: int, dt: float, fps: float, duration: float | None) -> list[int]:
    """The steps an animation shows: fps * duration frames, evenly spaced in simulated time."""
    duration = min(steps * dt, MAX_DURATION) if duration is None else duration
    k = max(2, round(fps * duration))
    return sorted({int(round(x)) for x in np.linspace(0, steps, k)})


def _rounded(value):
    """Metrics without float noise (82.80000000000001 is 82.8): floats to 10 significant digits."""
    if isinstance(value, float):
        return float(f"{value:.10g}") if math.isfinite(value) else value
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_rounded(v) for v in value]
    return value


def run_simulation(task: str, spec=None, robots: int | None = None, steps: int | None = None,
                   seed: int = 0, shape: str | None = None, out_dir: str | Path | None = None,
                   render_path: str | Path | None = None, progress: bool = False,
                   team=None, params: dict | None = None, fps: float = DEFAULT_FPS,
                   duration: float | None = None, show=frozenset()) -> dict:
    """Run a registered task for `steps` fixed steps; return its metrics.

    `spec`: a spec file or LTS (soccer: up to two, field player and goal keeper), default the shipped
    specs; `team`: [(spec, count)] for a mixed team; `params`: the task's registry parameters
    (kinematics, sensor_noise, fov, policy, obstacles, ...). `out_dir`: writes metrics.json and
    trace.jsonl (state changes per robot). `render_path`: .gif or .mp4 (an animation of `fps` frames
    a second lasting `duration` seconds, frames evenly spaced in simulated time) plus
    `<stem>_metrics.png` and `<stem>_field.png` (the force quiver) beside it, or .png (the last frame);
    `show`: what the pictures add (render.DISPLAY_OPTIONS: field of view, sensing range, robot IDs).
    Bad arguments raise UsageError; a spec that does not fit the task's bindings lists what is off.
    """
    info = get_task(task)
    steps, seed, kind = _checked_arguments(info.steps, robots, steps, seed, shape, render_path, fps,
                                           duration)
    show = _checked_show(show)
    if show and render_path is None:
        raise UsageError("--show draws on the pictures: give --render FILE.gif, .mp4 or .png too")
    params = dict(params or {})
    if shape is not None:
        params["shape"] = shape
    if team is not None:
        team = [(load_spec(s), int(k)) for s, k in team]
    size = robots if robots is not None else (sum(k for _, k in team) if team else
                                              info.fixed_robots or info.robots)
    frames = _frame_count(steps, fps, duration) if kind in (".gif", ".mp4") else int(kind == ".png")
    check_run("simulate", task, check_count("robots", size), {**info.defaults(), **params}, frames)
    sim = make_task(task, spec, robots, seed, team=team, **params)
    if kind == ".mp4":
        from .render import check_mp4

        check_mp4()
    shown = set(_frame_steps(steps, sim.dt, fps, duration)) if kind in (".gif", ".mp4") else set()
    bar = ProgressBar(steps, True if progress else None, f"simulate {task}")
    try:
        recording = _recorded_run(sim, steps, kind, shown, render_path, bar, show)
    finally:
        bar.close()
    metrics = _rounded({"task": task, **sim.metrics(), "steps": sim.step_count, "seed": seed})
    if out_dir is not None:
        _write_run_files(Path(out_dir), metrics, sim.trace)
    if render_path is not None:
        _write_pictures(sim, Path(render_path), kind, recording, fps, bar.enabled or progress, show)
    return metrics


def _checked_show(show) -> frozenset[str]:
    """The display options asked for, each one of render.DISPLAY_OPTIONS (UsageError otherwise)."""
    from .render import DISPLAY_OPTIONS

    show = frozenset(show)
    bad = sorted(show - set(DISPLAY_OPTIONS))
    if bad:
        raise UsageError(f"--show {bad[0]!r}: not a display option; choose from "
                         f"{', '.join(DISPLAY_OPTIONS)}")
    return show


def _checked_arguments(default_steps: int, robots, steps, seed, shape, render_path, fps,
                       duration) -> tuple[int, int, str | None]:
    """The run's steps and seed and the suffix of the picture asked for (None: no picture), every
    argument checked first (UsageError names the first that is off)."""
    for name, value in (("robots", robots), ("steps", steps), ("seed", seed), ("fps", fps),
                        ("duration", duration)):
        _check_finite(name, value)
    if shape is not None and shape not in SHAPES:
        raise UsageError(f"unknown formation shape {shape!r}; choose one of {', '.join(SHAPES)}")
    steps = default_steps if steps is None else check_steps("--steps", check_count("steps", steps))
    seed = check_count("seed", seed, 0)
    if not fps > 0 or (duration is not None and not duration > 0):
        raise UsageError("--fps and --duration must be positive numbers")
    kind = None if render_path is None else Path(render_path).suffix.lower()
    if kind is not None and kind not in RENDER_SUFFIXES:
        raise UsageError(f"--render needs a .gif, .mp4 or .png file name, got {str(render_path)!r}")
    return steps, seed, kind


@dataclass
class _Recording:
    """What a run keeps for its pictures: the animation's frames, the recent positions (the
    trails), and whether the force map was already drawn."""

    frames: list
    recent: deque
    field_drawn: bool


def _recorded_run(sim, steps: int, kind: str | None, shown: set[int], render_path,
                  bar: ProgressBar, show=frozenset()) -> _Recording:
    """Step `sim` `steps` times, keeping a frame at each step in `shown` and the trails' samples."""
    # recent positions for the pictures' trails: TRAIL_SECONDS of them, ten samples a trail
    from .render import TRAIL_SECONDS

    keep = max(1, round(TRAIL_SECONDS / sim.dt))
    every = max(1, keep // 10)
    recent: deque = deque(maxlen=keep // every + 1)
    frames = [snapshot(sim)] if 0 in shown else []
    field_drawn = kind == ".png"  # the force map is drawn once, in the run's second half
    for k in range(1, steps + 1):
        sim.step()
        if kind is not None and k % every == 0:
            recent.append(sim.pos.copy())
        if k in shown:
            frames.append(snapshot(sim, list(recent)[:-1] if k % every == 0 else list(recent)))
            if not field_drawn and 2 * k >= steps:
                field_drawn = _draw_field(sim, Path(render_path), attracted_only=True, show=show)
        if k % 50 == 0 or k == steps:
            bar.update(k)
            check_growth(sim.name, k)
    return _Recording(frames, recent, field_drawn)


def _write_run_files(out: Path, metrics: dict, trace) -> None:
    """metrics.json (the metrics and the platform they were computed on) and trace.jsonl (one state
    change a line) in `out`, each written atomically."""
    from ..provenance import platform_record

    recorded = {**metrics, "platform": platform_record()}
    write_atomically(out / "metrics.json",
                     (json.dumps(recorded, indent=2, sort_keys=True) + "\n").encode())
    lines = io.StringIO()
    for entry in trace:
        lines.write(json.dumps(entry) + "\n")
    write_atomically(out / "trace.jsonl", lines.getvalue().encode())


def _write_pictures(sim, path: Path, kind: str, recording: _Recording, fps: float,
                    verbose: bool, show=frozenset()) -> None:
    """The last frame (.png), or the animation with its metrics plot and force map beside it."""
    from .render import metric_plot, scene_image, write_animation

    if kind == ".png":
        scene_image(sim, snapshot(sim, list(recording.recent)), path, show)
        return
    if verbose:
        sys.stderr.write(f"rendering {len(recording.frames)} frames to {path} ...\n")
        sys.stderr.flush()
    write_animation(sim, recording.frames, path, fps, show)
    metric_plot(sim, path.with_name(path.stem + "_metrics.png"))
    if not recording.field_drawn:
        _draw_field(sim, path, attracted_only=False, show=show)
