"""The LTS a verb works on: a target of an FSP spec, or the automaton of an Aldebaran `.aut` file.

Shared by `draw`, `lts`, `equiv` and `animate`, so each reads `.aut` files (mCRL2, CADP) as it reads
specs, and `--long-names` means the same everywhere.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

from ..model.lts import LTS


@dataclass
class Target:
    """What was loaded: the LTS, its name, the spec's program (None for an .aut file)."""

    lts: LTS
    name: str
    program: object | None = None
    path: str = ""


def is_aut(path: str | Path) -> bool:
    """Whether the file is an Aldebaran automaton: its suffix, or its first word `des (`."""
    import stat

    from ..model.aut import AUT_SUFFIX, is_aut_text

    p = Path(path)
    if p.suffix.lower() == AUT_SUFFIX:
        return True
    try:
        if not stat.S_ISREG(p.stat().st_mode):
            return False  # a pipe (`<(...)`) is read once, by the loader: peeking would consume it
    except OSError:
        return False
    from ..diagnostics import SourceError
    from ..fileio import read_limited

    try:  # never a blocking open: a FIFO without a writer must not hang the verb
        head = read_limited(p)[:64].decode("utf-8", "replace")
    except SourceError:
        return False  # the loader reports the unreadable file, with its reason
    return is_aut_text(head)


def target_name(program, target: str | None, path: str) -> str:
    """The target to use: the one named (checked), else the file's default."""
    from ..diagnostics import UsageError, did_you_mean

    name = target or program.targets()[0].name
    if name not in program.target_names():
        hint = did_you_mean(name, program.target_names())
        raise UsageError(f"{path}: no process or composite named '{name}'"
                         + (f"; {hint}" if hint else f" (targets: {', '.join(program.target_names())})"))
    return name


def load_target(path: str | Path, target: str | None = None, *, long_names: bool = False,
                max_states: int | None = None) -> Target:
    """The LTS of `target` in the spec at `path` (or the automaton of an .aut file).

    `long_names` names composite states by the components' path-like state names instead of LTSA's
    local names and numbers.
    """
    from ..diagnostics import FsmlangError, UsageError
    from ..loading import load

    if is_aut(path):
        from ..model.aut import read_aut

        lts = read_aut(path)
        if target is not None and target != lts.name:
            raise UsageError(f"{path}: an .aut file holds one automaton, {lts.name}; "
                             f"there is no target '{target}' in it")
        return Target(lts, lts.name, None, str(path))
    loaded = load(path)
    prog = loaded.program
    name = target_name(prog, target, str(path))
    try:
        if long_names:
            from ..limits import active, within
            from ..model.compose import Product, explore, materialise

            limits = active().with_states(max_states)
            with within(limits):
                system = prog.system(name)
                if isinstance(system, Product):
                    product = replace(system, long_names=True)
                    graph = explore(product, record_edges=True, limits=limits)
                    return Target(materialise(graph, product.name), name, prog, str(path))
        return Target(prog.compile(name, max_states=max_states), name, prog, str(path))
    except FsmlangError as e:
        if getattr(e, "source", None) is None:
            e.source = loaded.text
        raise


def load_components(path: str | Path, target: str | None = None) -> tuple[str, list[LTS]]:
    """The target's name and its components as `components` lists them, without composing them
    (a composite too large to explore still shows its parts)."""
    from ..diagnostics import FsmlangError
    from ..loading import load
    from ..model.compose import Product

    if is_aut(path):
        t = load_target(path, target)
        return t.name, [t.lts]
    loaded = load(path)
    name = target_name(loaded.program, target, str(path))
    try:
        system = loaded.program.system(name)
        if isinstance(system, Product):
            return name, list(system.components)
        return name, [loaded.program.compile(name)]
    except FsmlangError as e:
        if getattr(e, "source", None) is None:
            e.source = loaded.text
        raise


def components(t: Target) -> list[LTS]:
    """The components of a composite target as LTSA's Draw window lists them; a process alone."""
    from ..model.compose import Product

    if t.program is None:
        return [t.lts]
    system = t.program.system(t.name)
    return list(system.components) if isinstance(system, Product) else [t.lts]
