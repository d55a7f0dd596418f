"""`fsmlang draw FILE [--target T] -o out.svg|out.png`: a picture of an LTS.

Graphviz lays it out when its `dot` program is installed; otherwise networkx places the states and
matplotlib draws them, so the verb works on a bare Python installation.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..report.picture import ENGINES

FORMATS = ("svg", "png")


def register(parser: argparse.ArgumentParser) -> None:
    """The verb's arguments."""
    parser.add_argument("file", metavar="FILE", help="an FSP file (.fsp or .lts)")
    parser.add_argument("--target", "-t", metavar="T",
                        help="the process or composite to draw (default: LTSA's choice)")
    parser.add_argument("-o", "--output", required=True, metavar="OUT",
                        help="the picture to write; its suffix (.svg or .png) picks the format")
    parser.add_argument("--engine", choices=ENGINES, default="auto",
                        help="layout engine: graphviz, python (networkx + matplotlib), or auto "
                             "(graphviz when installed)")


def run(args: argparse.Namespace) -> int:
    """Compile the target, draw it, and write the picture atomically."""
    from ..diagnostics import UsageError
    from ..fileio import write_atomically
    from ..report.picture import picture

    out = Path(args.output)
    fmt = out.suffix.lower().lstrip(".")
    if fmt not in FORMATS:
        raise UsageError(f"-o {out}: the picture must end in .svg or .png")
    if not Path(args.file).is_file():
        raise UsageError(f"{args.file}: no such file")
    if not out.parent.is_dir():
        raise UsageError(f"-o {out}: folder {out.parent} does not exist")
    from .. import compile_lts

    lts = compile_lts(Path(args.file), target=args.target)
    write_atomically(out, picture(lts, fmt, args.engine))
    return 0
