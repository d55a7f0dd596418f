"""Hover: a process's states, transitions and alphabet; which processes share an action; a value."""

from __future__ import annotations

from lsprotocol import types as T

from ..diagnostics import readable
from .analysis import Analysis
from .index import ActionUse, Symbol
from .positions import offsets_range

MAX_LISTED = 40  # alphabet entries and state names shown before "and N more"


def _listed(items) -> str:
    items = list(items)
    shown = ", ".join(items[:MAX_LISTED])
    return shown + (f", and {len(items) - MAX_LISTED} more" if len(items) > MAX_LISTED else "")


def _source_of(analysis: Analysis, s: Symbol, lines: int = 4) -> str:
    text = analysis.text[s.def_start:s.def_end].splitlines()
    shown = "\n".join(text[:lines]) + ("\n..." if len(text) > lines else "")
    return f"```fsp\n{shown}\n```"


def hover(analysis: Analysis, offset: int, sizes: dict[str, tuple[int, int]]) -> T.Hover | None:
    """The hover at `offset`, None where there is nothing to say."""
    index = analysis.index
    occ = index.occurrence_at(offset)
    if occ is not None:
        if occ.symbol is None:
            body = f"**{occ.name}** is not defined in this file"
        else:
            body = _about_symbol(analysis, occ.symbol, sizes)
        return T.Hover(T.MarkupContent(T.MarkupKind.Markdown, readable(body)),
                       offsets_range(index, occ.start, occ.end))
    act = index.action_at(offset)
    if act is not None:
        return T.Hover(T.MarkupContent(T.MarkupKind.Markdown, readable(_about_action(analysis, act))),
                       offsets_range(index, act.start, act.end))
    return None


def _about_symbol(analysis: Analysis, s: Symbol, sizes: dict[str, tuple[int, int]]) -> str:
    head = f"**{s.kind.replace('_', ' ')} {s.name}**"
    if s.container:
        head += f" of {s.container}"
    lines = [head]
    prog = analysis.loaded.program if analysis.loaded else None
    if prog is not None:
        lines.extend(_facts(prog, s, sizes))
    elif analysis.problems:
        lines.append("_(the file has errors: states and values show once it checks)_")
    lines.append(_source_of(analysis, s))
    return "\n\n".join(lines)


def _facts(prog, s: Symbol, sizes: dict[str, tuple[int, int]]) -> list[str]:
    """What the checked program knows of a definition."""
    from ..diagnostics import FsmlangError
    from ..semantics.scope import value_text

    g = prog.globals
    if s.kind == "const" and s.name in g.consts:
        return [f"value: `{value_text(g.consts[s.name])}`"]
    if s.kind == "range" and s.name in g.ranges:
        lo, hi = g.ranges[s.name]
        return [f"value: `{lo}..{hi}` ({hi - lo + 1} values)"]
    if s.kind == "set" and s.name in g.sets:
        return [f"value: `{{{', '.join(g.sets[s.name])}}}`"]
    if s.kind in ("process", "property") and s.name in prog.processes:
        try:
            lts = prog.compile_process(s.name)
        except FsmlangError as e:
            return [f"not compiled: {e.diagnostics[0].message}"]
        shown = list(lts.state_names)
        return [f"{lts.n_states} states, {lts.n_transitions} transitions",
                f"states: {_listed(shown)}", f"alphabet: {{{_listed(sorted(lts.alphabet))}}}"]
    if s.kind == "composite" and s.name in sizes:
        states, transitions = sizes[s.name]
        return [f"{states:,} states, {transitions:,} transitions (explored)"]
    return []


def _about_action(analysis: Analysis, act: ActionUse) -> str:
    """Which processes have the action in their alphabet (they synchronise on it when composed)."""
    label = act.label
    sharing = _sharing(analysis, label)
    lines = [f"**action {label}**"]
    if sharing is None:
        users = sorted({a.container for a in analysis.index.actions if a.label == label and a.container})
        lines.append(f"written in: {_listed(users)}" if users else "written nowhere else")
    elif sharing:
        lines.append(f"in the alphabet of: {_listed(sharing)}")
    else:
        lines.append("in no process's alphabet (an index variable or a label of a composite?)")
    return "\n\n".join(lines)


def _sharing(analysis: Analysis, label: str) -> list[str] | None:
    """The processes whose alphabet holds `label` or a label it prefixes; None without a program."""
    from ..diagnostics import FsmlangError

    if analysis.loaded is None:
        return None
    prog = analysis.loaded.program
    out = []
    for name in prog.processes:
        try:
            alphabet = prog.compile_process(name).alphabet
        except FsmlangError:
            continue
        if any(a == label or a.startswith(label + ".") for a in alphabet):
            out.append(name)
    return out
