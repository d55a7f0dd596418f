"""`fsmlang draw FILE [--target T] -o out.svg|out.png`: a picture of an LTS that a person can read.

Graphviz lays it out when its `dot` program is installed; otherwise networkx places the states and
matplotlib draws them, so the verb works on a bare Python installation. A picture past `--limit`
states is a hairball, so it is refused (exit 2) with what to draw instead: the components (as LTSA's
Draw window shows them), the minimised LTS, a view with only some actions visible, or the
neighbourhood of a counterexample trace. `--trace FILE` marks a trace and the state it ends in.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..report.picture import ENGINES

FORMATS = ("svg", "png")
DRAW_LIMIT = 100  # states: past this a drawing of one LTS stops being readable
SIZE_PROBE = 100_000  # states: composing this far to say how large a refused LTS is takes ~1 s


def register(parser: argparse.ArgumentParser) -> None:
    """The verb's arguments."""
    parser.add_argument("file", metavar="FILE", help="an FSP file (.fsp or .lts), or an .aut automaton")
    parser.add_argument("--target", "-t", metavar="T",
                        help="the process or composite to draw (default: LTSA's choice)")
    parser.add_argument("-o", "--output", required=True, metavar="OUT",
                        help="the picture to write; its suffix (.svg or .png) picks the format")
    parser.add_argument("--engine", choices=ENGINES, default="auto",
                        help="layout engine: graphviz, python (networkx + matplotlib), or auto "
                             "(graphviz when installed)")
    parser.add_argument("--components", action="store_true",
                        help="draw each component of a composite side by side, as LTSA's Draw window")
    parser.add_argument("--minimise", choices=("strong", "weak"),
                        help="draw the LTS reduced by strong or weak bisimulation (LTSA's minimal)")
    parser.add_argument("--expose", metavar="ACTIONS",
                        help="comma-separated actions (or prefixes, e.g. r.1) to keep visible; the "
                             "rest become tau and the LTS is minimised (weak), as LTSA's @{...}")
    parser.add_argument("--hide", metavar="ACTIONS",
                        help="comma-separated actions (or prefixes) to hide, then minimise (weak)")
    parser.add_argument("--trace", metavar="FILE",
                        help="mark a counterexample: a trace file of `check --trace-dir`, or a "
                             "`check --format json` report (its first finding with a trace); a "
                             "large LTS is cut down to the trace and its neighbourhood")
    parser.add_argument("--radius", type=int, default=1, metavar="N",
                        help="with --trace on a large LTS: keep the states up to N steps after "
                             "the trace's states (default 1; 0 draws the trace alone)")
    parser.add_argument("--limit", type=int, default=DRAW_LIMIT, metavar="N",
                        help=f"refuse to draw more than N states (default {DRAW_LIMIT})")
    parser.add_argument("--max-states", type=int, default=None, metavar="N",
                        help="with --minimise, --hide, --expose or --trace: stop composing past N "
                             "states (default: the memory budget); otherwise composing stops past "
                             "--limit")
    parser.add_argument("--long-names", action="store_true",
                        help="name composite states by their components' full path-like names")


def _actions(text: str) -> list[str]:
    return [a.strip() for a in text.split(",") if a.strip()]


def _view(lts, args):
    """The LTS after --hide/--expose (then weak minimisation) and --minimise, each state that
    stands for several of the original's named as the class it is."""
    from ..model import minimise, ops

    steps = []
    if args.expose:
        steps.append(lambda x: minimise.weak_classes(ops.interface(x, _actions(args.expose))))
    if args.hide:
        steps.append(lambda x: minimise.weak_classes(ops.hide(x, _actions(args.hide))))
    if args.minimise == "strong":
        steps.append(minimise.strong_classes)
    elif args.minimise == "weak":
        steps.append(minimise.weak_classes)
    became = list(range(lts.n_states))  # the drawn state each original state became (-1: none)
    for step in steps:
        lts, cls = step(lts)
        became = [cls[c] if c >= 0 else -1 for c in became]
    return class_names(lts, became) if steps else lts


def class_names(lts, became: list[int]):
    """`lts` with each state that several original states became named `N states, e.g. NAME`: its
    name is one member's (the smallest), which alone would read as a meaningful composite state.

    States the tau reduction bypassed (-1) are not counted: they were removed, not merged.
    """
    from collections import Counter
    from dataclasses import replace

    size = Counter(c for c in became if c >= 0)
    names = tuple(f"{size[i]} states, e.g.\n{n}" if size[i] > 1 else n
                  for i, n in enumerate(lts.state_names))
    return replace(lts, state_names=names)


def _too_big(name: str, n: int | str, limit: int, comps, traced: bool,
             args: argparse.Namespace | None = None, lts=None) -> str:
    """The refusal, naming what to draw instead (with the components' sizes); `n` the number of
    states, or words for it when composing was stopped (`more than 100,000`). What `args` already
    applied is not offered again; for a drawn-but-too-large `lts`, the `--expose` views that fit
    are named with their sizes."""
    parts = ", ".join(f"{c.name} {c.n_states}" for c in comps[:6])
    more = f", ... ({len(comps)} in all)" if len(comps) > 6 else ""
    lines = [f"{name} has {n} states: more than a readable drawing holds (--limit {limit}). "
             "Draw instead:"]
    if len(comps) > 1:
        lines.append(f"  --components       its {len(comps)} components side by side "
                     f"(states: {parts}{more})")
    if traced:
        lines.append("  --radius 0         the trace's own states only")
    weakened = args is not None and bool(args.minimise == "weak" or args.expose or args.hide)
    weak_size = _weak_size(lts) if lts is not None and not weakened else None
    if not weakened and (weak_size is None or weak_size <= limit):
        size = "" if weak_size is None else f": {weak_size} states"
        lines.append(f"  --minimise weak    the LTS reduced by weak bisimulation (LTSA's minimal){size}")
    fits = _exposes_that_fit(lts, limit) if lts is not None else []
    for label, k in fits:
        lines.append(f"  --expose {label:<9} only {label}'s actions visible, minimised: {k} states")
    if not fits:
        lines.append("  --expose A,B       only actions A, B (or prefixes, e.g. r.1) visible, minimised")
    if not traced:
        lines.append("  --trace FILE       a counterexample and its neighbourhood (check --trace-dir "
                     "DIR, or check --format json)")
    lines.append(f"  --limit {n if isinstance(n, int) else 'N'}        all of it anyway")
    return "\n".join(lines)


EXPOSE_PROBE = 20_000  # states: past this, trying each --expose view costs more than it tells
EXPOSE_TRIES = 6  # label prefixes tried


def _weak_size(lts) -> int | None:
    """The states of `lts` minimised (weak), or None past EXPOSE_PROBE states (not tried)."""
    from ..model import minimise

    return minimise.weak(lts).n_states if lts.n_states <= EXPOSE_PROBE else None


def _exposes_that_fit(lts, limit: int) -> list[tuple[str, int]]:
    """(prefix, states) of the `--expose PREFIX` views of `lts` that fit under `limit`: one try per
    label prefix of its actions (`r.1` of `r.1.on`; a plain action is its own), in alphabet order."""
    from ..model import minimise, ops

    if lts.n_states > EXPOSE_PROBE:
        return []
    prefixes: list[str] = []
    for a in lts.actions[1:]:
        p = a.rsplit(".", 1)[0] if "." in a else a
        if p not in prefixes:
            prefixes.append(p)
    out = []
    for p in prefixes[:EXPOSE_TRIES]:
        k = minimise.weak(ops.interface(lts, [p])).n_states
        if k <= limit:
            out.append((p, k))
    return out


def _load_to_draw(args: argparse.Namespace):
    """The target composed only as far as the drawing needs: past --limit states when it is drawn
    as it is (past SIZE_PROBE the refusal names the components), within --max-states when it is
    reduced first."""
    from ..diagnostics import StateExplosionError, UsageError
    from ._target import load_components, load_target

    reduced = bool(args.minimise or args.hide or args.expose or args.trace)
    cap = args.max_states if reduced else max(args.limit, SIZE_PROBE)
    try:
        return load_target(args.file, args.target, long_names=args.long_names, max_states=cap)
    except StateExplosionError as e:
        if reduced or f"more than {cap:,} states" not in e.diagnostics[0].message:
            raise
        name, comps = load_components(args.file, args.target)
        raise UsageError(_too_big(name, f"more than {cap:,}", args.limit, comps, False)) from None


def run(args: argparse.Namespace) -> int:
    """Compile the target, choose what to draw, draw it, and write the picture atomically."""
    from ..diagnostics import UsageError
    from ..fileio import STDIN, write_atomically
    from ..report.picture import components_picture, picture
    from ._target import components, load_components

    out = Path(args.output)
    fmt = out.suffix.lower().lstrip(".")
    if fmt not in FORMATS:
        raise UsageError(f"-o {out}: the picture must end in .svg or .png")
    if args.file != STDIN and not Path(args.file).exists():  # a folder or FIFO: the loader's to explain
        raise UsageError(f"{args.file}: no such file")
    if args.radius < 0 or args.limit <= 0:
        raise UsageError("--radius must be 0 or more and --limit positive")
    if args.components:
        name, parts = load_components(args.file, args.target)
        comps = [_view(c, args) for c in parts]
        if not args.long_names:  # as LTSA's Draw window: named states by name, the others numbered
            from dataclasses import replace

            from ..model.naming import component_state_names

            comps = [replace(c, state_names=component_state_names(c)) for c in comps]
        big = [c for c in comps if c.n_states > args.limit]
        if big:
            raise UsageError(f"component {big[0].name} has {big[0].n_states} states: more than "
                             f"--limit {args.limit}; draw it with -t and --minimise or --expose")
        write_atomically(out, components_picture(name, comps, fmt, args.engine))
        return 0
    t = _load_to_draw(args)
    lts = _view(t.lts, args)
    highlight = None
    if args.trace:
        from ..report.trace_view import neighbourhood, trace_highlight
        from ..report.tracefile import read_trace
        from ._replay import refuse_foreign

        trace = read_trace(args.trace, t.name)
        refuse_foreign(trace, args.trace, t.name, t.lts)  # another target's trace marks nothing true
        highlight = trace_highlight(lts, trace)
        if lts.n_states > args.limit:
            lts, highlight = neighbourhood(lts, highlight, args.radius)
    if lts.n_states > args.limit:
        raise UsageError(_too_big(lts.name, lts.n_states, args.limit, components(t),
                                  bool(args.trace), args, lts))
    from ..diagnostics import Span
    from ..explored import placed_at

    with placed_at(Span.unknown(args.file)):  # (past the time limit: the file is named)
        drawn = picture(lts, fmt, args.engine, highlight)
    write_atomically(out, drawn)
    return 0
