"""`fsmlang synthesize FILE [--target C] [--engine explicit|symbolic] [-o OUT]`: controllers from goals.

Every `controller ||C = (ENV)~{G}.` of the file (or the one named) is synthesised: a realisable one
is summarised (and written to OUT: .lts/.fsp as FSP, .aut, .json); an unrealisable one gets the
environment's counter-strategy, printed at the goal's line. Exit 0 all realisable, 1 one is not,
2 bad input.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

FORMATS = {".lts": "fsp", ".fsp": "fsp", ".aut": "aut", ".json": "json"}


def register(p: argparse.ArgumentParser) -> None:
    """Arguments of `synthesize`."""
    p.add_argument("file", metavar="FILE", help="the FSP spec with controllerSpec and controller")
    p.add_argument("--target", "-t", help="the controller to synthesise (default: every one)")
    p.add_argument("--engine", choices=("explicit", "symbolic"), default="explicit",
                   help="solve the game on explicit states (numpy) or with BDDs (dd)")
    p.add_argument("--output", "-o", metavar="OUT",
                   help="write the controller here (atomically): .lts/.fsp FSP, .aut or .json")


def run(args: argparse.Namespace) -> int:
    """Synthesise, report, write; the exit code (0 realisable, 1 unrealisable, 2 bad input)."""
    from ..analysis.synthesis.lowering import solve
    from ..diagnostics import Diagnostic, FsmlangError, UsageError, did_you_mean, render
    from ..loading import load

    out_format = None
    if args.output:
        out_format = FORMATS.get(Path(args.output).suffix.lower())
        if out_format is None:
            raise UsageError(f"cannot tell the format of {args.output}: use .lts, .fsp, .aut or .json")
    loaded = load(args.file)
    prog = loaded.program
    if not prog.controllers:
        raise UsageError(f"{args.file} defines no controller (controller ||C = (ENV)~{{G}}.)")
    names = list(prog.controllers)
    if args.target is not None:
        if args.target not in prog.controllers:
            hint = did_you_mean(args.target, names)
            raise UsageError(f"no controller named '{args.target}' in {args.file}"
                             + (f"; {hint}" if hint else f" (controllers: {', '.join(names)})"))
        names = [args.target]
    if args.output and len(names) > 1:
        raise UsageError(f"{args.file} defines {len(names)} controllers; name one with --target "
                         "to write it")
    code = 0
    for name in names:
        try:
            result = solve(prog, name, args.engine)
        except FsmlangError as e:
            e.source = loaded.text
            raise
        if not result.realisable:
            code = 1
            cdef = prog.controllers[name]
            span = result.counter.span or cdef.name_span
            d = Diagnostic("error", "unrealisable", f"the controller {name} is unrealisable "
                           f"({result.counter.defeated}): {result.counter.explain()}", span)
            print(render(d, loaded.text))
            continue
        c = result.controller
        print(f"{name}: realisable ({result.kind}, {result.engine} engine): game {result.game_states:,} "
              f"states, {result.winning_states:,} winning; controller {c.n_states} states, "
              f"{c.n_transitions} transitions")
        if args.output:
            _write(args.output, out_format, c)
            print(f"fsmlang synthesize: wrote {args.output}", file=sys.stderr)
    return code


def _write(path: str, out_format: str, lts) -> None:
    """The controller in `out_format`, written atomically."""
    from ..diagnostics import UsageError
    from ..fileio import write_atomically

    if out_format == "fsp":
        from ..analysis.synthesis.export import to_fsp

        text = to_fsp(lts)
    elif out_format == "aut":
        from .lts import to_aut

        text = to_aut(lts)
    else:
        text = json.dumps(lts.to_json(), indent=1) + "\n"
    try:
        write_atomically(path, text)
    except OSError as e:
        raise UsageError(f"cannot write {path}: {e.strerror or e}") from None
