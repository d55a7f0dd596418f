"""How big a simulation or a sweep may be: every count bounded, and the memory a run's arrays need
estimated before anything is allocated, against `--max-memory` (the limits record in force,
fsmlang.limits: the same default as `check`).

A refusal is a UsageError (exit 2) that names the option and the estimate. The estimates are upper
bounds of what a run keeps at once (its robots' arrays, its attractors, the robots-by-obstacles
distances of one step, the frames an animation holds), from the bytes per item below, measured on
runs of 1,000 to 100,000 robots with some margin: a run they let through fits the budget.
"""

from __future__ import annotations

from collections.abc import Mapping

from ..diagnostics import UsageError
from ..fileio import size_text

__all__ = ["MAX_FRAMES", "MAX_RUNS", "MAX_STEPS", "check_growth", "check_run", "check_steps",
           "check_sweep", "run_bytes"]

MAX_STEPS = 100_000_000  # [steps] a run's length (the defaults are 3,000 to 12,000)
MAX_RUNS = 1_000_000     # runs of one sweep's grid
MAX_FRAMES = 100_000     # frames of one animation (fps x duration)

ROBOT_BYTES = 2_048          # [bytes per robot] its state, sensing, fields and controller arrays
ATTRACTOR_BYTES = 128        # [bytes per attractor] position, colour, holder, the neighbour search
OBSTACLE_PAIR_BYTES = 32     # [bytes per robot and obstacle] one step's gap matrix and its copies
FORMATION_PAIR_BYTES = 40    # [bytes per pair of robots] the formation's slot assignment
FRAME_ROBOT_BYTES = 256      # [bytes per robot and frame] position, heading, state, trail samples
RUN_ROW_BYTES = 4_096        # [bytes per run of a sweep] its grid entry, its row and the bookkeeping


def check_steps(option: str, steps: int) -> int:
    """`steps` if a run may be that long, else UsageError naming `option`."""
    if steps > MAX_STEPS:
        raise UsageError(f"{option} {steps:,} is too many: a run takes at most {MAX_STEPS:,} steps")
    return steps


def run_bytes(task: str, robots: int, params: Mapping[str, object], frames: int = 0) -> int:
    """An upper bound of the bytes one run of `task` keeps at once (see the module's doc)."""
    need = ROBOT_BYTES * robots
    if task == "foraging":
        per_robot = float(params.get("attractors_per_colour_per_robot", 10.0) or 0.0)
        need += int(ATTRACTOR_BYTES * 2 * per_robot * robots)
    if task == "formation":
        need += FORMATION_PAIR_BYTES * robots * robots
    need += OBSTACLE_PAIR_BYTES * robots * int(params.get("obstacles", 0) or 0)  # type: ignore[call-overload]
    need += FRAME_ROBOT_BYTES * robots * frames
    return need


def _budget() -> tuple[int, int]:
    """(the memory budget in force, what this process holds already), in bytes."""
    from ..limits import active, resident

    return active().memory(), resident()


def check_run(verb: str, task: str, robots: int, params: Mapping[str, object],
              frames: int = 0, at_once: int = 1) -> None:
    """UsageError (exit 2) when `at_once` runs of `robots` robots would need more memory than the
    budget leaves, naming --max-memory, the estimate and the largest team that fits."""
    limit, used = _budget()
    need = at_once * run_bytes(task, robots, params, frames)
    if used + need <= limit:
        return
    fits = robots
    while fits > 1 and used + at_once * run_bytes(task, fits, params, frames) > limit:
        fits //= 2
    what = f"{robots:,} robots" + (f" with {frames:,} animation frames" if frames else "")
    runs = f" ({at_once} runs at once, one per worker)" if at_once > 1 else ""
    raise UsageError(
        f"{verb} {task}: {what} need about {size_text(need)} of memory{runs}, past the memory "
        f"budget of {size_text(limit)} ({size_text(used)} in use; --max-memory); use fewer "
        f"robots (about {fits:,} fit){', or fewer frames' if frames else ''}, or raise --max-memory")


def check_growth(task: str, step: int) -> None:
    """UsageError when a running simulation has grown past the memory budget (its trace grows with
    the behaviour changes it records, which no estimate made before the run can know)."""
    limit, used = _budget()
    if used > limit:
        raise UsageError(f"simulate {task}: stopped at step {step:,}: the run holds {size_text(used)}, "
                         f"past the memory budget of {size_text(limit)} (--max-memory); use fewer "
                         "robots or steps, or raise --max-memory")


def check_sweep(task: str, runs: int, largest: int, params: Mapping[str, object],
                at_once: int) -> None:
    """UsageError when a sweep's grid has more than MAX_RUNS runs, when its bookkeeping would need
    more memory than the budget, or when its largest run (`at_once` of them side by side) would."""
    if runs > MAX_RUNS:
        raise UsageError(f"sweep {task}: the grid has {runs:,} runs, more than the {MAX_RUNS:,} one "
                         "sweep may hold; use fewer --seeds, --robots sizes or --param values")
    limit, used = _budget()
    rows = RUN_ROW_BYTES * runs
    if used + rows > limit:
        raise UsageError(f"sweep {task}: the grid's {runs:,} runs need about {size_text(rows)} of "
                         f"memory to keep, past the memory budget of {size_text(limit)} "
                         "(--max-memory); use fewer --seeds, --robots sizes or --param values")
    check_run("sweep", task, largest, params, at_once=at_once)
