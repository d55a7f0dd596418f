"""`fsmlang compile FILE [--target T] [--format python|json|c] -o OUT`: a controller as standalone code.

Controllers come from verified specs: the compiled target is checked first (as `fsmlang check -t T`
does) and a target with an error finding is refused with exit 1, unless `--allow-unsafe`.
"""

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
    parser.add_argument("--format", "-f", choices=("python", "json", "c"),
                        help="python module, JSON table or C header "
                             "(default: from OUT's suffix .py/.json/.h, else python)")
    parser.add_argument("--long-names", action="store_true",
                        help="name a composite's states by their components' full path-like names")
    parser.add_argument("--allow-unsafe", action="store_true",
                        help="write the controller even when `fsmlang check` finds an error in the "
                             "target (deadlock, property violation, progress, ...)")


def _check_failures(path: Path, target: str) -> list[str]:
    """The lines of `fsmlang check` that fail `target`: its error findings, in LTSA's words."""
    from ..check import check_file
    from ..report.text import finding_lines

    result = check_file(str(path), target=target)
    lines = []
    for t in result.targets:
        if t.name != target:
            continue
        for f in t.findings:
            if f.severity == "error":
                lines += [f"  {line}" for block in finding_lines(f) for line in block.split("\n")]
    return lines


def _format_of(args: argparse.Namespace) -> str:
    """The requested format, else the one OUT's suffix names, else python."""
    if args.format:
        return args.format
    if args.output and args.output != "-":
        return _SUFFIX_FORMAT.get(Path(args.output).suffix, "python")
    return "python"


def run(args: argparse.Namespace) -> int:
    """Compile the target into code; exit 0, 1 when its check fails (without --allow-unsafe), or 2
    when the spec cannot be a controller."""
    from .. import loading
    from ..controller import generate, write_atomically
    from ..controller.codegen import SpecOrigin, sha256_of_bytes
    from ..diagnostics import FsmlangError, UsageError
    from ..fileio import read_limited
    from ..syntax.source import decode_source
    from ._target import load_target

    path = Path(args.file)
    data = read_limited(path)  # bounded and non-blocking, as the loader reads it
    try:
        if args.long_names:
            lts = load_target(path, args.target, long_names=True).lts
        else:  # the bytes already read, so a pipe (`<(...)`) is read once
            warnings: list = []
            text = decode_source(data, str(path), warnings)
            lts = loading.compile_target(loading.load_text(text, str(path), warnings), args.target)
        code = generate(lts, _format_of(args), SpecOrigin(path.as_posix(), sha256_of_bytes(data)))
    except FsmlangError as e:
        if getattr(e, "source", None) is None:  # lets the CLI print the caret under each position
            e.source = data.decode("utf-8", errors="replace")
        raise
    failures = _check_failures(path, lts.name)
    if failures:
        head = f"fsmlang compile: {lts.name} fails `fsmlang check {args.file} -t {lts.name}`:"
        if not args.allow_unsafe:
            print("\n".join([head, *failures,
                             "refusing to compile an unverified controller; fix the spec, or pass "
                             "--allow-unsafe to compile it anyway"]), file=sys.stderr)
            return 1
        print("\n".join([head, *failures, "compiling it anyway (--allow-unsafe)"]), file=sys.stderr)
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
