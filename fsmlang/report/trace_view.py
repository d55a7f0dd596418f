"""A counterexample on a drawing: the states and steps a trace takes, and the part of a large LTS
around it (the trace's states and those a few steps off it), numbered as in the whole LTS."""

from __future__ import annotations

from collections import deque

from ..model.lts import ERROR, LTS, TAU
from .dot import Highlight
from .tracefile import Trace


def _tau_closure(out: list[list[tuple[str, int]]], state: int) -> list[int]:
    """`state` and every state its tau steps reach, nearest first."""
    seen = [state]
    queue = deque([state])
    while queue:
        s = queue.popleft()
        for a, d in out[s] if s >= 0 else ():
            if a == TAU and d not in seen:
                seen.append(d)
                queue.append(d)
    return seen


def replay(lts: LTS, actions) -> tuple[list[tuple[int, int]], list[int]]:
    """The steps (source, target) and states a trace takes in `lts` from its start; actions the LTS
    does not have (hidden in this view) are skipped and tau steps are taken where needed. UsageError
    names the first step the LTS cannot take."""
    from ..diagnostics import UsageError

    out: list[list[tuple[str, int]]] = [[] for _ in range(lts.n_states)]
    for s, a, d in lts.iter_labelled():
        out[s].append((a, d))
    alphabet = set(lts.alphabet)
    cur, states, steps = 0, [0], []
    for k, action in enumerate(actions, start=1):
        if action not in alphabet:
            continue
        for s in _tau_closure(out, cur):
            d = next((d for a, d in (out[s] if s >= 0 else ()) if a == action), None)
            if d is not None:
                if s != cur:
                    steps.append((cur, s))
                steps.append((s, d))
                states += [s, d]
                cur = d
                break
        else:
            raise UsageError(f"the trace does not fit {lts.name}: step {k}, {action}, is not possible "
                             f"in state {lts.state_name(cur)}")
        if cur == ERROR:
            break
    return steps, states


def trace_highlight(lts: LTS, trace: Trace) -> Highlight:
    """The marks of `trace` (then its cycle) on `lts`: its steps, its states, and where it ends."""
    steps, states = replay(lts, (*trace.actions, *trace.cycle))
    last = states[-1]
    stuck = trace.check == "deadlock" and last >= 0 and not any(s == last for s, _, _ in lts.transitions)
    return Highlight(frozenset(steps), frozenset(states), last, stuck)


def neighbourhood(lts: LTS, hl: Highlight, radius: int) -> tuple[LTS, Highlight]:
    """The sub-LTS of the trace's states and of those up to `radius` steps after them (what could
    have happened instead), with the highlight moved onto it; drawn states keep their numbers in the
    whole LTS."""
    near: dict[int, set[int]] = {}
    for s, _, d in lts.transitions:
        near.setdefault(s, set()).add(d)
    keep = {0, *hl.states}
    frontier = set(keep)
    for _ in range(radius):
        frontier = {n for s in frontier for n in near.get(s, ())} - keep
        keep |= frontier
    order = sorted(s for s in keep if s >= 0)
    new = {old: i for i, old in enumerate(order)}
    new[ERROR] = ERROR
    trans = sorted({(new[s], a, new[d]) for s, a, d in lts.transitions if s in new and d in new})
    sub = LTS(f"{lts.name} (around the trace)", tuple(lts.state_names[o] for o in order), lts.actions,
              tuple(trans), frozenset(new[e] for e in lts.end_states if e in new))
    moved = Highlight(frozenset((new[s], new[d]) for s, d in hl.edges),
                      frozenset(new[s] for s in hl.states),
                      new.get(hl.last) if hl.last is not None else None, hl.stuck, tuple(order))
    return sub, moved
