"""A group's motor commands in one evaluation per kind of behaviour, not one per FSM state.

States whose behaviours are the same weighted schemas up to the percept each schema aims at
(ACQUIRE_RED and DELIVER_BLUE both attract to a target and repel) form one class: each step its
robots are evaluated together, each aiming at its own state's percept (gathered into one array per
aimed term). Schemas are row-wise (a robot's output reads only its own row), so the result is bit
for bit the one of evaluating every state on its own; it only costs fewer numpy calls.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .schemas import Behaviour, Percepts, behaviour


@dataclass(frozen=True)
class _Aimed:
    """One aimed term of a class: the synthetic percept its merged schema reads, and per state of
    the class (in `CommandClass.states` order) the percept it stands for."""

    key: str
    percepts: tuple[str, ...]
    still_is_zero: bool


@dataclass(frozen=True)
class CommandClass:
    """States evaluated together: their state indices, the merged behaviour, its aimed terms."""

    states: tuple[int, ...]
    merged: Behaviour
    aimed: tuple[_Aimed, ...]
    slot: np.ndarray  # per state of the spec: its position in `states`, or -1 when not in the class
    clamped: np.ndarray  # slot with -1 as 0 (an index for every state)


def _signature(b: Behaviour) -> tuple | None:
    """What two behaviours must share to merge (None: unhashable parameters, never merged)."""
    key = tuple((w, s.family()) for w, s in b.terms)
    try:
        hash(key)
    except TypeError:
        return None
    return key


def _classes(state_names: Sequence[str], behaviours: Mapping[str, Behaviour]) -> list[CommandClass]:
    """The command classes of a spec's states, in order of their first state."""
    groups: dict[object, list[int]] = {}
    for s, name in enumerate(state_names):
        sig = _signature(behaviours[name])
        groups.setdefault(("alone", s) if sig is None else sig, []).append(s)
    out = []
    for k, members in enumerate(groups.values()):
        first = behaviours[state_names[members[0]]]
        terms, aimed = [], []
        for t, (w, schema) in enumerate(first.terms):
            names = tuple(dict(behaviours[state_names[s]].terms[t][1].params).get(schema.aim)
                          for s in members) if schema.aim else ()
            if schema.aim and len(set(names)) > 1:
                key = f"\0class{k}.term{t}"  # never a task's percept name
                aimed.append(_Aimed(key, names, schema.still_is_zero))
                schema = schema.aimed_at(key)
            terms.append((w, schema))
        slot = np.full(len(state_names), -1, dtype=np.intp)
        slot[members] = np.arange(len(members))
        out.append(CommandClass(tuple(members), behaviour(first.name, *terms), tuple(aimed), slot,
                                np.maximum(slot, 0)))
    return out


def _rows(stacked: np.ndarray, picks: np.ndarray, robots: np.ndarray | None, n: int) -> np.ndarray:
    """An (n, 2) percept: row robots[k] is stacked[picks[k]] (robots None: row k, for every k)."""
    if robots is None:
        return stacked.take(picks, axis=0)
    out = np.empty((n, 2))
    out[robots] = stacked.take(picks, axis=0)
    return out


class CommandPlan:
    """Writes each robot's acceleration for its current state, one evaluation per class."""

    def __init__(self, state_names: Sequence[str], behaviours: Mapping[str, Behaviour]) -> None:
        self.state_names = tuple(state_names)
        self.behaviours = behaviours
        self.classes = _classes(self.state_names, behaviours)
        self.class_of_state = np.full(len(self.state_names), -1, dtype=np.intp)
        for c, cls in enumerate(self.classes):
            self.class_of_state[list(cls.states)] = c
        self._robots = np.arange(0)  # _arange's kept 0..n-1

    def write(self, pc: Percepts, states: np.ndarray, rows: np.ndarray | None,
              acc: np.ndarray) -> None:
        """acc[rows[k]] = command of robot rows[k] in state states[k] (rows None: robot k)."""
        for cls, local in self._split(states):
            robots = local if rows is None else rows.take(local)
            if not cls.aimed:
                acc[robots] = cls.merged.command(pc, robots)
                continue
            if not self._gather(pc, cls, states, local, robots, rows is None):  # mixed moving and
                self._per_state(pc, cls, states, local, robots, acc)  # still targets
                continue
            try:
                acc[robots] = cls.merged.command(pc, robots)
            finally:
                for a in cls.aimed:
                    pc.targets.pop(a.key, None)
                    pc.target_vel.pop(a.key, None)

    def _split(self, states: np.ndarray) -> list[tuple[CommandClass, np.ndarray]]:
        """(class, the positions k whose states[k] are in it, increasing) of each class in use, from
        one stable sort of the positions by class (not a comparison and a search per class)."""
        if len(self.classes) == 1:
            return [(self.classes[0], np.arange(len(states)))]
        cls_of = self.class_of_state.take(states)
        order = cls_of.argsort(kind="stable")  # by class; within one, in increasing position
        out, lo = [], 0
        for cls, count in zip(self.classes, np.bincount(cls_of, minlength=len(self.classes)).tolist()):
            if count:
                out.append((cls, order[lo:lo + count]))
                lo += count
        return out

    def _arange(self, n: int) -> np.ndarray:
        """0, 1, ..., n - 1 (kept: the same n comes back every step; never written to)."""
        if len(self._robots) != n:
            self._robots = np.arange(n)
        return self._robots

    def _gather(self, pc: Percepts, cls: CommandClass, states: np.ndarray, local: np.ndarray,
                robots: np.ndarray, whole: bool) -> bool:
        """Put each aimed term's per-robot percept rows under its synthetic key; False (nothing put)
        when some of its percepts move and others have no velocity and the schema tells them apart.

        `whole`: states[k] is robot k's, for every robot; each robot then reads its row of its own
        state's percept (a robot of another class, of this class's first state's: never read), so
        the rows come from one take, with no scatter into an empty array."""
        n = len(pc.pos)
        whole = whole and len(states) == n
        if whole:
            picks = cls.clamped.take(states)
            picks *= n
            picks += self._arange(n)  # row of the stacked percepts each robot reads
        else:
            picks = cls.slot.take(states.take(local))
            picks *= n
            picks += robots
        vels = pc.target_vel
        for a in cls.aimed:
            moving = [p in vels for p in a.percepts] if vels else [False]
            if any(moving) and not all(moving) and not a.still_is_zero:
                for b in cls.aimed:
                    pc.targets.pop(b.key, None)
                    vels.pop(b.key, None)
                return False
            pc.targets[a.key] = _rows(np.concatenate([pc.targets[p] for p in a.percepts]), picks,
                                      None if whole else robots, n)
            if any(moving):
                zero = np.zeros((n, 2))
                vels[a.key] = _rows(np.concatenate([vels.get(p, zero) for p in a.percepts]), picks,
                                    None if whole else robots, n)
        return True

    def _per_state(self, pc: Percepts, cls: CommandClass, states: np.ndarray, local: np.ndarray,
                   robots: np.ndarray, acc: np.ndarray) -> None:
        """The class's robots state by state, through their own behaviours."""
        st = states.take(local)
        for s in cls.states:
            pick = (st == s).nonzero()[0]
            if len(pick):
                r = robots.take(pick)
                acc[r] = self.behaviours[self.state_names[s]].command(pc, r)
