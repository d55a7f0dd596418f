"""`fsmlang simulate TASK [--spec FILE | --team SPEC:COUNT,...] [--param NAME=VALUE] ...`: a seeded run."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def register(parser: argparse.ArgumentParser) -> None:
    """The verb's arguments (task names and parameters from the task registry)."""
    from ..sim.tasks.registry import SHAPES, TASK_NAMES

    parser.add_argument("task", metavar="TASK", help=f"one of: {', '.join(TASK_NAMES)}")
    parser.add_argument("--spec", action="append", metavar="FILE",
                        help="FSP spec driving the robots (default: the shipped specs); soccer takes "
                             "two, --spec forward.fsp --spec goalkeeper.fsp, placed by their states")
    parser.add_argument("--team", metavar="SPEC:COUNT,...",
                        help="a mixed team, e.g. specs/spec_for_red.fsp:2,specs/spec_for_blue.fsp:2 "
                             "(soccer: dealt over one side's roles, goal keeper first)")
    parser.add_argument("--robots", type=int, metavar="N", help="team size (soccer: 10)")
    parser.add_argument("--steps", type=int, metavar="N",
                        help="fixed time steps (default: foraging 3000, soccer a full match, "
                             "formation 3000)")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="random seed (default 0)")
    parser.add_argument("--shape", choices=SHAPES, help="formation shape (default wedge)")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="a task parameter: kinematics=unicycle, sensor_noise=0.05, fov=120, "
                             "noise_tau=5, miss_prob=0.1, policy=fair, obstacles=3, soccer "
                             "opponent=paper, ...")
    parser.add_argument("--out", metavar="DIR", help="write DIR/metrics.json and DIR/trace.jsonl")
    parser.add_argument("--render", metavar="FILE",
                        help="FILE.gif or FILE.mp4: an animation of the run, with FILE_metrics.png "
                             "and FILE_field.png; FILE.png: a picture of the last step")
    parser.add_argument("--show", metavar="WHAT", default="",
                        help="with --render: also draw fov (each robot's field of view), range (its "
                             "sensing range) and ids (robot numbers), comma-separated, e.g. fov,ids")
    parser.add_argument("--fps", type=float, default=10.0, metavar="F",
                        help="animation frames per second (default 10)")
    parser.add_argument("--duration", type=float, metavar="SECONDS",
                        help="animation length (default: the simulated time, at most 20 s)")
    parser.add_argument("--progress", action="store_true", help="progress bar on stderr")


def _params(task: str, texts: list[str]) -> dict:
    """--param NAME=VALUE items, each parsed and checked as the sweep's --param is."""
    from ..diagnostics import UsageError
    from ..experiments.grid import parse_params

    out = {}
    for name, values in parse_params(task, texts):
        if len(values) != 1:
            raise UsageError(f"--param {name}: simulate takes one value, got {len(values)}")
        out[name] = values[0]
    return out


def run(args: argparse.Namespace) -> int:
    """Run the simulation, print the metrics as JSON; exit 0, or 2 on bad input."""
    from ..diagnostics import FsmlangError, UsageError
    from ..sim import run_simulation
    from ..sim.tasks.registry import check_task

    check_task(args.task)
    spec = None
    if args.spec:
        spec = args.spec[0] if len(args.spec) == 1 else args.spec
    team = None
    if args.team:
        if args.spec:
            raise UsageError("--spec and --team exclude each other")
        from ..experiments.grid import parse_team

        team = [(m.lts, m.share) for m in parse_team(args.team).members]
    try:
        metrics = run_simulation(args.task, spec=spec, robots=args.robots, steps=args.steps,
                                 seed=args.seed, shape=args.shape, out_dir=args.out,
                                 render_path=args.render, progress=args.progress, team=team,
                                 params=_params(args.task, args.param), fps=args.fps,
                                 duration=args.duration,
                                 show=[w.strip() for w in args.show.split(",") if w.strip()])
    except FsmlangError as e:
        if getattr(e, "source", None) is None and args.spec and len(args.spec) == 1:
            try:  # lets the CLI print the caret under each position
                e.source = Path(args.spec[0]).read_text(encoding="utf-8", errors="replace")
            except OSError:
                pass
        raise
    print(json.dumps(metrics, indent=2, sort_keys=True), file=sys.stdout)
    nan = int(metrics.get("nan_events", 0) or 0)
    if nan:  # the fields produced non-finite commands (zeroed): the run cannot be trusted
        print(f"fsmlang simulate: {nan} motor command{'s' if nan != 1 else ''} came out NaN or "
              "infinite and were zeroed (nan_events); the run is not trustworthy", file=sys.stderr)
        return 1
    return 0
