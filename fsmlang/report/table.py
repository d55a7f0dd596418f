"""The seed paper's Table 1 for one process: States #, the alphabet, the transitions, the state names."""

from __future__ import annotations

from ..model.lts import LTS


def render_table(lts: LTS) -> str:
    """Table 1's column for `lts`: integer states as fsmlang (and LTSA) number them, ERROR as -1."""
    lines = [f"Process {lts.name}", f"States # {lts.n_states}", "Alphabet"]
    lines += [f"  {a}" for a in lts.alphabet]
    lines.append("Transitions")
    lines += [f"  {s} {lts.actions[a]} {d}" for s, a, d in lts.transitions]
    lines.append("States")
    lines += [f"  {i} = {name}" for i, name in enumerate(lts.state_names)]
    return "\n".join(lines) + "\n"
