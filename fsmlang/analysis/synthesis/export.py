"""A synthesised controller written as FSP (LTSA's .lts files), so any fsmlang verb can read it back.

Each state becomes a local process named after it (characters FSP names cannot hold become `_`, a
clash gets a numeric suffix), so the states keep their names when the text is compiled again.
"""

from __future__ import annotations

import re

from ...model.lts import ERROR, LTS, TAU, distinct_names

_NOT_NAME = re.compile(r"[^A-Za-z0-9_]+")


def _fsp_names(lts: LTS) -> list[str]:
    """One distinct upper-case FSP name per state, as close to the state's name as FSP allows."""
    bases = []
    for k, name in enumerate(lts.state_names):
        base = _NOT_NAME.sub("_", name).strip("_") or f"S{k}"
        bases.append(base if base[0].isupper() else "S_" + base)
    return distinct_names(bases, taken=("STOP", "ERROR", "END", lts.name))


def to_fsp(lts: LTS) -> str:
    """`C = S0, S0 = (a -> S1 | ...), ... + {unused actions}.`: the controller as an FSP process."""
    names = _fsp_names(lts)
    by_state: dict[int, list[str]] = {}
    used: set[str] = set()
    for s, a, d in lts.transitions:
        action = lts.actions[a]
        used.add(action)
        target = "ERROR" if d == ERROR else names[d]
        by_state.setdefault(s, []).append(f"{action} -> {target}")
    lines = [f"{lts.name} = {names[0]}"]
    for s, name in enumerate(names):
        moves = by_state.get(s)
        lines.append(f"{name} = ({' | '.join(moves)})" if moves else f"{name} = STOP")
    extra = [a for a in lts.alphabet if a != TAU and a not in used]
    tail = " + {" + ", ".join(extra) + "}" if extra else ""
    return f"// synthesised controller {lts.name}\n" + ",\n".join(lines) + tail + ".\n"
