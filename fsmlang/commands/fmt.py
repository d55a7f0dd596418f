"""`fsmlang fmt FILE... [--check] [--diff]`: rewrite FSP files in the canonical layout, atomically.

Every layout is checked before it is written: the formatted text must parse to the same AST as the
original. A file keeps its line endings (LF, CRLF or CR) and its UTF-8 byte-order mark; through a
symlink the link's target is rewritten; `-` formats standard input to standard output.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..fileio import write_atomically
from ..syntax.layout import layout

SUFFIXES = (".fsp", ".lts")


def register(parser: argparse.ArgumentParser) -> None:
    """The verb's arguments."""
    parser.add_argument("files", nargs="+", metavar="FILE",
                        help="FSP files, or folders searched for *.fsp and *.lts; - for stdin")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; list the files that would change and exit 1 if any")
    parser.add_argument("--diff", action="store_true",
                        help="write nothing; print a unified diff of the changes")


def spec_files(args: list[str]) -> list[Path]:
    """The files named, folders expanded to their FSP files in sorted order."""
    out: list[Path] = []
    for a in args:
        p = Path(a)
        if p.is_dir():
            out += sorted(f for f in p.rglob("*") if f.suffix in SUFFIXES and f.is_file())
        else:
            out.append(p)
    return out


def run(args: argparse.Namespace) -> int:
    """Format each file; 0 when all are (or now are) canonical, 1 when --check finds work, 2 on bad input."""
    import difflib

    from ..diagnostics import FsmlangError, UsageError, render
    from ..fileio import read_limited

    changed: list[str] = []
    bad = False
    paths = ["-" if a == "-" else p for a in args.files for p in ([a] if a == "-" else spec_files([a]))]
    for path in paths:
        name = "<stdin>" if path == "-" else str(path)
        data = None
        try:
            if path == "-":
                data = sys.stdin.buffer.read()
            else:
                data = read_limited(path)
            original, formatted = layout(data, name)
        except FsmlangError as e:
            source = None if data is None else data.decode("utf-8", "replace")
            for d in e.diagnostics:
                print(render(d, source), file=sys.stderr)
            bad = True
            continue
        if path == "-" and not (args.check or args.diff):
            sys.stdout.write(formatted)
            continue
        if formatted == original:
            continue
        changed.append(name)
        if args.diff:
            sys.stdout.writelines(difflib.unified_diff(
                original.splitlines(keepends=True), formatted.splitlines(keepends=True),
                f"{name} (original)", f"{name} (formatted)"))
        if args.check:
            print(f"would reformat {name}")
        elif not args.diff:
            try:
                write_atomically(path, formatted.encode("utf-8"))
            except UsageError as e:  # a read-only file: refused, the others still formatted
                print(f"fsmlang fmt: {e}", file=sys.stderr)
                bad = True
                continue
            print(f"reformatted {name}", file=sys.stderr)
    if bad:
        return 2
    if args.check and changed:
        n = len(changed)
        print(f"{n} file{'s' if n != 1 else ''} would be reformatted", file=sys.stderr)
        return 1
    return 0
