"""The seed paper's Table 1 for one process: States #, the alphabet, the transitions, the state names."""

from __future__ import annotations

from collections.abc import Iterator, Sequence

from ..model.lts import LTS


def render_table(lts: LTS, order: Sequence[int] | None = None) -> str:
    """Table 1's column for `lts`: integer states as fsmlang (and LTSA) number them, ERROR as -1
    (or as `order` numbers them: see table_lines)."""
    return "\n".join(table_lines(lts, order)) + "\n"


def table_lines(lts: LTS, order: Sequence[int] | None = None) -> Iterator[str]:
    """The lines of render_table one by one, so a large LTS is written without one string of it all.

    `order` lists LTSA's state numbers in the order the table numbers them (0 first: the start);
    the transitions are then listed by their new source, each state's in alphabet order, as the
    paper's Table 1 lists them."""
    new = list(range(lts.n_states))
    if order is not None:
        for i, old in enumerate(order):
            new[old] = i
    yield from (f"Process {lts.name}", f"States # {lts.n_states}", "Alphabet")
    yield from (f"  {a}" for a in lts.alphabet)
    yield "Transitions"
    moves = lts.transitions if order is None else \
        sorted(lts.transitions, key=lambda t: (new[t[0]], t[1]))
    yield from (f"  {new[s]} {lts.actions[a]} {new[d] if d >= 0 else d}" for s, a, d in moves)
    yield "States"
    names = lts.state_names if order is None else [lts.state_names[old] for old in order]
    yield from (f"  {i} = {name}" for i, name in enumerate(names))


def split_names(text: str) -> list[str]:
    """State names from a comma-separated list; a comma inside brackets (a composite's `(A,B)`)
    belongs to its name."""
    out, depth, cur = [], 0, []
    for ch in text:
        depth += ch in "([" and 1 or (-1 if ch in ")]" else 0)
        if ch == "," and depth == 0:
            out.append("".join(cur).strip())
            cur = []
        else:
            cur.append(ch)
    out.append("".join(cur).strip())
    return [n for n in out if n]


def state_order(lts: LTS, names: Sequence[str]) -> list[int]:
    """LTSA's numbers of the states in the order `names` gives (the states it leaves out follow,
    in LTSA's order); UsageError for a name that is no state, a repeated one, or a first name that
    is not the start state (state 0 is the start in Table 1 and LTSA alike)."""
    from ..diagnostics import UsageError, did_you_mean

    index = {n: i for i, n in enumerate(lts.state_names)}
    chosen: list[int] = []
    for n in names:
        if n not in index:
            hint = did_you_mean(n, index)
            raise UsageError(f"--order: {lts.name} has no state {n!r}"
                             + (f"; {hint}" if hint else f" (its states: {', '.join(index)})"))
        if index[n] in chosen:
            raise UsageError(f"--order: {n} is given twice")
        chosen.append(index[n])
    if chosen and chosen[0] != 0:
        raise UsageError(f"--order: state 0 is the start state, {lts.state_names[0]}: begin with it")
    return chosen + [i for i in range(lts.n_states) if i not in chosen]
