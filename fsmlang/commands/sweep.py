"""`fsmlang sweep TASK --spec FILE [--team SPEC:COUNT,...] --robots 2,4,8 --seeds K --out DIR`: a grid
of seeded simulations on Dask, with results.csv (one row per run, resumable) and a plot."""

from __future__ import annotations

import argparse
import sys


def register(parser: argparse.ArgumentParser) -> None:
    """The verb's arguments (numbers are parsed in run(), so bad ones exit 2 with one line)."""
    from ..sim.tasks.registry import TASK_NAMES

    parser.add_argument("task", metavar="TASK", help=f"one of: {', '.join(TASK_NAMES)}")
    parser.add_argument("--spec", action="append", default=[], metavar="FILE",
                        help="a spec every robot runs (repeat for more configurations; default: "
                             "the task's built-in spec when no --spec or --team is given)")
    parser.add_argument("--team", action="append", default=[], metavar="SPEC:COUNT,...",
                        help="a mixed team (any task), e.g. specs/spec_for_red.fsp:1,"
                             "specs/spec_for_blue.fsp:1; shares are scaled to each --robots size "
                             "(soccer: dealt over one side's five roles, goal keeper first)")
    parser.add_argument("--robots", metavar="N,N,...",
                        help="team sizes, e.g. 2,4,8 (default: the task's, or the team's total)")
    parser.add_argument("--seeds", default="1", metavar="K", help="seeds 0..K-1 (default 1)")
    parser.add_argument("--steps", metavar="N",
                        help="fixed time steps per run (default: foraging 3000, soccer 12000, "
                             "formation 3000)")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=V1,V2",
                        help="sweep a task parameter too (foraging: radius, v_max, a_max, eta, "
                             "rho_0, attractors_per_colour_per_robot, give_up; formation: shape, "
                             "reference, spacing; soccer: opponent; every task: kinematics, "
                             "sensor_noise, noise_tau, sensor_bias, miss_prob, false_rate, "
                             "sensor_range, fov, policy, obstacles)")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="a running Dask scheduler, e.g. tcp://10.0.0.5:8786 (default: a local "
                             "cluster of --workers processes)")
    parser.add_argument("--workers", default="2", metavar="N",
                        help="processes of the local cluster (default 2); 0 runs everything in "
                             "this process, without Dask")
    parser.add_argument("--connect-timeout", default="10", metavar="SECONDS",
                        help="how long to try reaching --scheduler (default 10)")
    parser.add_argument("--metric", metavar="NAME",
                        help="the metric to plot (default: foraging delivered, soccer "
                             "goal_difference, formation mean_position_error)")
    parser.add_argument("--out", required=True, metavar="DIR",
                        help="writes DIR/results.csv and DIR/<metric>_vs_robots.png")
    parser.add_argument("--progress", action="store_true", default=None,
                        help="progress bar on stderr (default: when stderr is a terminal)")


def _timeout(text: str) -> float:
    from ..diagnostics import UsageError

    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"--connect-timeout must be a number of seconds, got {text!r}") from None
    if not value > 0 or value == float("inf"):
        raise UsageError(f"--connect-timeout must be a positive number of seconds, got {text!r}")
    return value


def run(args: argparse.Namespace) -> int:
    """Run the sweep; print what was run and skipped, the files and a summary table; exit 0 or 2."""
    from ..diagnostics import UsageError
    from ..experiments import run_sweep
    from ..experiments.cluster import in_process
    from ..experiments.grid import parse_count

    workers = parse_count("--workers", args.workers, 0)
    if workers == 0 and args.scheduler:
        raise UsageError("--workers 0 (run here) and --scheduler exclude each other")
    result = run_sweep(args.task, args.out, specs=args.spec, teams=args.team, robots=args.robots,
                       seeds=args.seeds, steps=args.steps, params=args.param,
                       scheduler=args.scheduler, workers=max(1, workers),
                       executor=in_process if workers == 0 else None, progress=args.progress,
                       metric=args.metric, connect_timeout=_timeout(args.connect_timeout))
    total = result.ran + result.resumed
    print(f"sweep {args.task}: {total} run{'s' if total != 1 else ''}, {result.ran} run now, "
          f"{result.resumed} already in {result.results_path}")
    print(f"wrote {result.results_path} and {result.plot_path}")
    sys.stdout.write("\n" + result.summary)
    bad = [r for r in result.rows if (r.get("nan_events") or "0") not in ("0", "")]
    if bad:  # some runs produced non-finite commands: their rows cannot be trusted
        print(f"fsmlang sweep: {len(bad)} run{'s' if len(bad) != 1 else ''} had nan_events > 0 "
              f"(motor commands that came out NaN or infinite); see the nan_events column of "
              f"{result.results_path}", file=sys.stderr)
        return 1
    return 0
