"""Source (a path or FSP text) -> checked Program; the front end in three steps: read, parse, index."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .diagnostics import Diagnostic, FsmlangError, UsageError
from .semantics.program import Program

SPEC_SUFFIXES = (".fsp", ".lts")


@dataclass
class Loaded:
    """A spec as read: its path, its text, the program, and warnings found while reading it."""

    path: str
    text: str
    program: Program
    warnings: list[Diagnostic] = field(default_factory=list)


def _looks_like_path(source: str | Path) -> bool:
    """A Path, or a one-line string without '=' (every FSP definition has one), names a file."""
    if isinstance(source, Path):
        return True
    return "\n" not in source and "=" not in source


def read(source: str | Path) -> tuple[str, str, list[Diagnostic]]:
    """(path, text, warnings) of a path or of FSP text given directly."""
    from .syntax.source import read_source

    warnings: list[Diagnostic] = []
    if _looks_like_path(source):
        path = str(source)
        return path, read_source(path, warnings), warnings
    from .diagnostics import normalise_newlines

    text = str(source)
    return "<string>", normalise_newlines(text[1:] if text.startswith("\ufeff") else text), warnings


def load(source: str | Path) -> Loaded:
    """Read, parse and index a spec; errors carry the source text for caret rendering."""
    path, text, warnings = read(source)
    return load_text(text, path, warnings)


def load_text(text: str, path: str, warnings: list[Diagnostic] | None = None) -> Loaded:
    """Parse and index `text` as the contents of `path` (an editor's unsaved buffer, a read file)."""
    from .syntax.parser import parse

    try:
        program = Program.of(parse(text, path))
        if program.controllers:  # `controller ||C = (ENV)~{G}.`: compiled by synthesis
            from .analysis.synthesis.lowering import controller_lts

            program.synthesiser = controller_lts
    except FsmlangError as e:
        e.source = text
        raise
    return Loaded(path, text, program, list(warnings or ()))


def compile_target(loaded: Loaded, target: str | None):
    """The LTS of `target` (default: the file's first default target)."""
    prog = loaded.program
    name = target or prog.targets()[0].name
    if name not in prog.target_names():
        from .diagnostics import did_you_mean

        hint = did_you_mean(name, prog.target_names())
        raise UsageError(f"{loaded.path}: no process or composite named '{name}'"
                         + (f"; {hint}" if hint else f" (targets: {', '.join(prog.target_names())})"))
    try:
        return prog.compile(name)
    except FsmlangError as e:
        e.source = loaded.text
        raise


def load_lts(path: str | Path, target: str | None = None):
    """The LTS of a spec file's `target` (default: its first); UsageError when the file is missing.

    The one door through which controller, sim and experiments get an LTS from a file: they take an
    LTS and never call the parser themselves.
    """
    if not Path(path).exists():  # a pipe (`<(...)`) or FIFO is read; a folder is read_limited's
        raise UsageError(f"spec file {str(path)!r} does not exist")
    return compile_target(load(Path(path)), target)

