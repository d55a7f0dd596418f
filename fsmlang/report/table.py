"""The seed paper's Table 1 for one process: States #, the alphabet, the transitions, the state names."""

from __future__ import annotations

from collections.abc import Iterator

from ..model.lts import LTS


def render_table(lts: LTS) -> str:
    """Table 1's column for `lts`: integer states as fsmlang (and LTSA) number them, ERROR as -1."""
    return "\n".join(table_lines(lts)) + "\n"


def table_lines(lts: LTS) -> Iterator[str]:
    """The lines of render_table one by one, so a large LTS is written without one string of it all."""
    yield from (f"Process {lts.name}", f"States # {lts.n_states}", "Alphabet")
    yield from (f"  {a}" for a in lts.alphabet)
    yield "Transitions"
    yield from (f"  {s} {lts.actions[a]} {d}" for s, a, d in lts.transitions)
    yield "States"
    yield from (f"  {i} = {name}" for i, name in enumerate(lts.state_names))
