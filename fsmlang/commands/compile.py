"""`fsmlang compile FILE [--target T] [--format python|json|c] -o OUT`: a controller as standalone code."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

_SUFFIX_FORMAT = {".py": "python", ".json": "json", ".h": "c"}


def register(parser: argparse.ArgumentParser) -> None:
    """The verb's arguments."""
    parser.add_argument("file", metavar="FILE", help="the FSP spec (.fsp or .lts)")
    parser.add_argument("-t", "--target",
                        help="the process or composite to compile (default: the spec's default target)")
    parser.add_argument("-o", "--output", metavar="OUT",
                        help="where to write the code (atomically); standard output when absent or -")
    parser.add_argument("--format", choices=("python", "json", "c"),
                        help="python module, JSON table or C header "
                             "(default: from OUT's suffix .py/.json/.h, else python)")


def _format_of(args: argparse.Namespace) -> str:
    """The requested format, else the one OUT's suffix names, else python."""
    if args.format:
        return args.format
    if args.output and args.output != "-":
        return _SUFFIX_FORMAT.get(Path(args.output).suffix, "python")
    return "python"


def run(args: argparse.Namespace) -> int:
    """Compile the target into code; exit 0, or 2 when the spec cannot be a controller."""
    from .. import loading
    from ..controller import generate, write_atomically
    from ..controller.codegen import SpecOrigin, sha256_of_bytes
    from ..diagnostics import FsmlangError, UsageError

    path = Path(args.file)
    try:
        data = path.read_bytes()
    except OSError as e:
        raise UsageError(f"cannot read {args.file}: {e.strerror or e}") from None
    try:
        lts = loading.load_lts(path, args.target)
        code = generate(lts, _format_of(args), SpecOrigin(path.as_posix(), sha256_of_bytes(data)))
    except FsmlangError as e:
        if getattr(e, "source", None) is None:  # lets the CLI print the caret under each position
            e.source = data.decode("utf-8", errors="replace")
        raise
    if not args.output or args.output == "-":
        sys.stdout.write(code)
    else:
        try:
            write_atomically(args.output, code)
        except OSError as e:
            raise UsageError(f"cannot write {args.output}: {e.strerror or e}") from None
        print(f"fsmlang compile: wrote {args.output} ({_format_of(args)}): {lts.name}, "
              f"{lts.n_states} states, {len(lts.alphabet)} releasers", file=sys.stderr)
    return 0
