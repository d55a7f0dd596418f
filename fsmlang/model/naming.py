"""How a component's state is named inside a composite: as LTSA names it, not by the path to it.

A state the spec names (a local process, with its indices: `WANDER`, `C[2]`, `STOP`, `END`) keeps
that name; a state the spec never names (one between two prefixes, `DELIVER_RED.close_to_red_bin`,
or inside a sequential composition) is named by its number, as LTSA's Draw window numbers it. The
long, path-like names stay on the component's LTS for whoever asks for them (`--long-names`).
"""

from __future__ import annotations

import re

from .lts import LTS

# A path-like name: a '.' outside brackets joins the state a prefix starts from and its action
# (`DELIVER_RED.close_to_red_bin`, `ROBOT_A.a.grab_door`), which is how unnamed states are spelt.
_INDEX = re.compile(r"\[[^\[\]]*\]")

__all__ = ["component_state_names", "is_named_state"]


def is_named_state(name: str) -> bool:
    """Whether `name` is a state the spec names (a local process with its indices, STOP, END, or
    any name an LTS was built with), not the path-like name of a state between prefixes."""
    return "." not in _INDEX.sub("", name)


def component_state_names(lts: LTS, long: bool = False) -> tuple[str, ...]:
    """The names a composite gives `lts`'s states: named states by name, the others by number.

    >>> from fsmlang.model.lts import lts_from_labelled
    >>> p = lts_from_labelled("P", ["P", "P.a", "Q[1]"], [(0, "a", 1), (1, "b", 2), (2, "c", 0)])
    >>> component_state_names(p)
    ('P', '1', 'Q[1]')
    """
    if long:
        return lts.state_names
    return tuple(n if is_named_state(n) else str(i) for i, n in enumerate(lts.state_names))
