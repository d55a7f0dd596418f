"""run_simulation: one checked, seeded run of a task, with metrics, trace and pictures written atomically."""

from __future__ import annotations

import io
import json
import math
import sys
from pathlib import Path

from ..diagnostics import UsageError
from ..fileio import write_atomically
from .env import DEFAULT_STEPS, check_count, check_task, make_task
from .render import MAX_FRAMES, snapshot

SHAPES = ("line", "column", "diamond", "wedge")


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
    if isinstance(value, float) and not math.isfinite(value):
        raise UsageError(f"{name} must be a finite number, got {value!r}")


def _draw_field(sim, gif: Path, attracted_only: bool) -> bool:
    """Draw `<stem>_field.png` for an attracted robot (or robot 0); False when none was attracted."""
    from .render import attracting_robot, quiver_plot

    robot = attracting_robot(sim)
    if robot is None and attracted_only:
        return False
    quiver_plot(sim, gif.with_name(gif.stem + "_field.png"), robot=robot or 0)
    return True


def run_simulation(task: str, spec=None, robots: int | None = None, steps: int | None = None,
                   seed: int = 0, shape: str = "wedge", out_dir: str | Path | None = None,
                   render_path: str | Path | None = None, progress: bool = False) -> dict:
    """Run `task` ("foraging" | "soccer" | "formation") for `steps` fixed steps; return its metrics.

    `spec`: a spec file or LTS (soccer: up to two, forward and goal keeper), default the paper's.
    `out_dir`: writes metrics.json and trace.jsonl (state changes per robot). `render_path`: an
    animated GIF, plus `<stem>_metrics.png` and `<stem>_field.png` (the force quiver) beside it.
    Bad arguments raise UsageError; a spec that does not fit the task's bindings lists what is off.
    """
    check_task(task)
    for name, value in (("robots", robots), ("steps", steps), ("seed", seed)):
        _check_finite(name, value)
    if shape not in SHAPES:
        raise UsageError(f"unknown formation shape {shape!r}; choose one of {', '.join(SHAPES)}")
    steps = DEFAULT_STEPS[task] if steps is None else check_count("steps", steps)
    seed = check_count("seed", seed, 0)
    if render_path is not None and Path(render_path).suffix.lower() not in (".gif", ".png"):
        raise UsageError(f"--render needs a .gif (the run) or .png (its last moment) file name, "
                         f"got {str(render_path)!r}")
    snapshot_only = render_path is not None and Path(render_path).suffix.lower() == ".png"
    if snapshot_only:  # one picture of the end of the run, drawn after it
        final_png, render_path = Path(render_path), None
    sim = make_task(task, spec, robots, seed, shape)
    every = max(1, steps // MAX_FRAMES)
    frames = [snapshot(sim)] if render_path is not None else []
    field_drawn = False  # the force map is drawn once, in the run's second half, on an attracted robot
    bar = ProgressBar(steps, True if progress else None, f"simulate {task}")
    try:
        for k in range(1, steps + 1):
            sim.step()
            if render_path is not None and k % every == 0:
                frames.append(snapshot(sim))
                if not field_drawn and 2 * k >= steps:
                    field_drawn = _draw_field(sim, Path(render_path), attracted_only=True)
            if k % 50 == 0 or k == steps:
                bar.update(k)
    finally:
        bar.close()
    metrics = {"task": task, **sim.metrics(), "steps": sim.step_count, "seed": seed}
    if out_dir is not None:
        out = Path(out_dir)
        write_atomically(out / "metrics.json",
                           (json.dumps(metrics, indent=2, sort_keys=True) + "\n").encode())
        lines = io.StringIO()
        for entry in sim.trace:
            lines.write(json.dumps(entry) + "\n")
        write_atomically(out / "trace.jsonl", lines.getvalue().encode())
    if snapshot_only:
        from .render import scene_image

        scene_image(sim, snapshot(sim), final_png)
    if render_path is not None:
        from .render import metric_plot, write_gif

        path = Path(render_path)
        if bar.enabled:  # the bar has ended; say what the wait that follows is for
            sys.stderr.write(f"simulate {task}: rendering {len(frames)} frames to {path} ...\n")
            sys.stderr.flush()
        write_gif(sim, frames, path)
        metric_plot(sim, path.with_name(path.stem + "_metrics.png"))
        if not field_drawn:
            _draw_field(sim, path, attracted_only=False)
    return metrics
