"""Fluents and marking as small observer processes composed beside the environment.

An observer takes part in every action of its alphabet and never refuses one, so composing it changes
no behaviour of the environment: it only records, in its local state, whether its fluent holds.
"""

from __future__ import annotations

from collections.abc import Iterable

from ...model.lts import LTS, TAU
from ..ltl import Fluent


def fluent_values(fluent: Fluent) -> tuple[bool, bool]:
    """The fluent's truth in its observer's states 0 and 1 (state 0, the start, is its initial value)."""
    return (fluent.initially, not fluent.initially)


def fluent_observer(fluent: Fluent, alphabet: Iterable[str]) -> LTS:
    """A two-state process recording the fluent, over those of its actions the system has."""
    have = set(alphabet)
    on, off = sorted(fluent.initiating & have), sorted(fluent.terminating & have)
    actions = (TAU, *on, *off)
    index = {a: i for i, a in enumerate(actions)}
    values = fluent_values(fluent)
    holds, fails = values.index(True), values.index(False)
    rows = {(s, index[a], holds) for s in (0, 1) for a in on} | \
        {(s, index[a], fails) for s in (0, 1) for a in off}
    names = tuple(f"{fluent.name}={'T' if v else 'F'}" for v in values)
    return LTS(f"fluent {fluent.name}", names, actions, tuple(sorted(rows)))


def action_fluent(action: str, alphabet: Iterable[str]) -> Fluent:
    """LTSA's reading of an action used as a proposition: true just after it happened."""
    return Fluent(action, frozenset({action}), frozenset(alphabet) - {action})


def marking_fluent(marking: Iterable[str], alphabet: Iterable[str]) -> Fluent:
    """MTSA's marked states as a fluent: true just after a marking action, false after any other."""
    marks = frozenset(marking)
    return Fluent("marked", marks, frozenset(alphabet) - marks)
