"""`fsmlang fmt FILE... [--check]`: rewrite FSP files in the canonical layout, atomically."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..fileio import write_atomically

SUFFIXES = (".fsp", ".lts")


def register(parser: argparse.ArgumentParser) -> None:
    """The verb's arguments."""
    parser.add_argument("files", nargs="+", metavar="FILE",
                        help="FSP files, or folders searched for *.fsp and *.lts")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; list the files that would change and exit 1 if any")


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
    from ..diagnostics import FsmlangError, render
    from ..format import format_source

    changed: list[Path] = []
    bad = False
    for path in spec_files(args.files):
        try:
            original = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as e:
            print(f"{path}: error: cannot read: {getattr(e, 'strerror', None) or e}",
                  file=sys.stderr)
            bad = True
            continue
        try:
            formatted = format_source(original, str(path))
        except FsmlangError as e:
            for d in e.diagnostics:
                print(render(d, original), file=sys.stderr)
            bad = True
            continue
        if formatted == original:
            continue
        changed.append(path)
        if args.check:
            print(f"would reformat {path}")
        else:
            write_atomically(path, formatted.encode("utf-8"))
            print(f"reformatted {path}", file=sys.stderr)
    if bad:
        return 2
    if args.check and changed:
        n = len(changed)
        print(f"{n} file{'s' if n != 1 else ''} would be reformatted", file=sys.stderr)
        return 1
    return 0
