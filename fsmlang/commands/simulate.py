"""`fsmlang simulate foraging|soccer|formation [--spec FILE] ...`: a seeded potential-field run."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

TASKS = ("foraging", "soccer", "formation")
SHAPES = ("line", "column", "diamond", "wedge")


def register(parser: argparse.ArgumentParser) -> None:
    """The verb's arguments."""
    parser.add_argument("task", metavar="TASK", help=f"one of: {', '.join(TASKS)}")
    parser.add_argument("--spec", action="append", metavar="FILE",
                        help="FSP spec driving the robots (default: the paper's); soccer takes "
                             "two, --spec forward.fsp --spec goalkeeper.fsp, placed by their states")
    parser.add_argument("--robots", type=int, metavar="N", help="team size (soccer: 10)")
    parser.add_argument("--steps", type=int, metavar="N",
                        help="fixed time steps (default: foraging 3000, soccer a full match, "
                             "formation 3000)")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="random seed (default 0)")
    parser.add_argument("--shape", choices=SHAPES, default="wedge", help="formation shape")
    parser.add_argument("--out", metavar="DIR", help="write DIR/metrics.json and DIR/trace.jsonl")
    parser.add_argument("--render", metavar="FILE.gif|FILE.png",
                        help="animated GIF of the run, with FILE_metrics.png and FILE_field.png; "
                             "or a .png of the run's last moment")
    parser.add_argument("--progress", action="store_true", help="progress bar on stderr")


def run(args: argparse.Namespace) -> int:
    """Run the simulation, print the metrics as JSON; exit 0, or 2 on bad input."""
    from ..diagnostics import FsmlangError
    from ..sim import run_simulation

    spec = None
    if args.spec:
        spec = args.spec[0] if len(args.spec) == 1 else args.spec
    try:
        metrics = run_simulation(args.task, spec=spec, robots=args.robots, steps=args.steps,
                                 seed=args.seed, shape=args.shape, out_dir=args.out,
                                 render_path=args.render, progress=args.progress)
    except FsmlangError as e:
        if getattr(e, "source", None) is None and args.spec and len(args.spec) == 1:
            try:  # lets the CLI print the caret under each position
                e.source = Path(args.spec[0]).read_text(encoding="utf-8", errors="replace")
            except OSError:
                pass
        raise
    print(json.dumps(metrics, indent=2, sort_keys=True), file=sys.stdout)
    return 0
