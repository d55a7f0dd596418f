"""The immutable labelled transition system (LTSA's CompactState) and the paper's automaton view of it."""

from __future__ import annotations

import operator
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import field
from itertools import islice

from ..diagnostics import Span
from ..records import record, seal

TAU = "tau"
ERROR = -1  # the error state's number in every export, as in LTSA


@record(eq=False)
class LTS:
    """A finite labelled transition system with integer states.

    Invariants (checked in __post_init__):
      * states are 0..n-1, state 0 is the start state; ERROR (-1) is not counted in `state_names`;
      * `actions[0] == "tau"`; every transition's action index is < len(actions);
      * `transitions` are sorted (src, action, dst) and free of duplicates;
      * `end_states` are states where the process terminated successfully (FSP's END).

    `actions` is the whole alphabet, including actions on no transition (alphabet extension);
    `alphabet` is the visible part, without tau, in `actions` order.
    """

    name: str
    state_names: tuple[str, ...]
    actions: tuple[str, ...]
    transitions: tuple[tuple[int, int, int], ...]
    end_states: frozenset[int] = frozenset()
    # Where each state was defined (None where unknown), for positioned findings.
    state_spans: tuple[Span | None, ...] | None = field(default=None, repr=False)
    # Where each transition's prefix was written, keyed by (src, action, dst).
    transition_spans: Mapping[tuple[int, int, int], Span] | None = field(default=None, repr=False)
    # Where the process itself was defined.
    span: Span | None = field(default=None, repr=False)
    # Actions hidden at this level are already tau; this records a property's alphabet role.
    is_property: bool = False

    def __post_init__(self) -> None:
        n = len(self.state_names)
        if n == 0:
            raise ValueError(f"LTS {self.name}: must have at least one state")
        if not self.actions or self.actions[0] != TAU:
            raise ValueError(f"LTS {self.name}: actions[0] must be 'tau'")
        if len(set(self.actions)) != len(self.actions):
            raise ValueError(f"LTS {self.name}: duplicate actions")
        na = len(self.actions)
        if _well_formed(self.transitions, n, na):
            return self._check_end_states(n)
        prev = None
        for t in self.transitions:  # (the first faulty transition, for the message)
            s, a, d = t
            if not (0 <= s < n) or not (-1 <= d < n) or not (0 <= a < na):
                raise ValueError(f"LTS {self.name}: transition {t} out of range")
            if prev is not None and t <= prev:
                raise ValueError(f"LTS {self.name}: transitions must be sorted and unique")
            prev = t
        self._check_end_states(n)

    def _check_end_states(self, n: int) -> None:
        for e in self.end_states:
            if not 0 <= e < n:
                raise ValueError(f"LTS {self.name}: end state {e} out of range")

    # ---- sizes -------------------------------------------------------------------------------
    @property
    def n_states(self) -> int:
        """Number of states, ERROR excluded (LTSA's 'States:')."""
        return len(self.state_names)

    @property
    def n_transitions(self) -> int:
        """Number of transitions, those into ERROR included (LTSA's 'Transitions:')."""
        return len(self.transitions)

    @property
    def alphabet(self) -> tuple[str, ...]:
        """The visible actions, tau excluded, in action-index order."""
        return self.actions[1:]

    @property
    def has_error(self) -> bool:
        """Whether some transition leads to ERROR."""
        return any(d == ERROR for _, _, d in self.transitions)

    # ---- navigation --------------------------------------------------------------------------
    def successors(self, state: int) -> list[tuple[str, int]]:
        """(action, next state) pairs leaving `state`, in action-index order."""
        return [(self.actions[a], d) for s, a, d in self.transitions if s == state]

    def out_table(self) -> list[list[tuple[int, int]]]:
        """For each state, its (action index, target) pairs: the adjacency the searches use."""
        table: list[list[tuple[int, int]]] = [[] for _ in range(self.n_states)]
        for s, a, d in self.transitions:
            table[s].append((a, d))
        return table

    def state_name(self, state: int) -> str:
        """The state's name; 'ERROR' for -1."""
        return "ERROR" if state == ERROR else self.state_names[state]

    def iter_labelled(self) -> Iterator[tuple[int, str, int]]:
        """Transitions as (src, action name, dst)."""
        for s, a, d in self.transitions:
            yield s, self.actions[a], d

    def with_name(self, name: str) -> LTS:
        """The same LTS under another name."""
        return LTS(name, self.state_names, self.actions, self.transitions, self.end_states,
                   self.state_spans, self.transition_spans, self.span, self.is_property)

    def with_end_states(self, end_states: frozenset[int]) -> LTS:
        """The same LTS with other END states."""
        return LTS(self.name, self.state_names, self.actions, self.transitions, frozenset(end_states),
                   self.state_spans, self.transition_spans, self.span, self.is_property)

    def to_digraph(self):
        """A networkx MultiDiGraph of the LTS (ERROR as node -1 when reachable); edges carry 'action'."""
        import networkx as nx

        g = nx.MultiDiGraph(name=self.name)
        g.add_nodes_from(range(self.n_states))
        if self.has_error:
            g.add_node(ERROR)
        for s, a, d in self.transitions:
            g.add_edge(s, d, action=self.actions[a])
        return g

    def to_json(self) -> dict:
        """The export shape `fsmlang lts --format json` prints."""
        return {
            "name": self.name,
            "states": list(self.state_names),
            "initial": 0,
            "alphabet": list(self.alphabet),
            "transitions": [[s, self.actions[a], d] for s, a, d in self.transitions],
            "final": sorted(self.end_states) if self.end_states else [0],
        }


class LazyMapping(Mapping):
    """A read-only mapping made by `make()` on its first use, then that mapping's answers.

    For a table most uses never read: LTS.transition_spans of an elaborated process (one entry per
    transition) is read only to place a finding, and building it was a tenth of elaborating a
    2 MB spec. Invariant: `make` is a pure function, called once (by each of two threads that ask
    at the same moment, at worst), and the mapping it made is never changed after.
    """

    __slots__ = ("_make", "_made")

    def __init__(self, make: Callable[[], Mapping]):
        self._make: Callable[[], Mapping] | None = make
        self._made: Mapping | None = None

    def _mapping(self) -> Mapping:
        made = self._made
        if made is None:
            make = self._make
            if make is None:  # another thread made it meanwhile
                return self._made  # type: ignore[return-value]
            made = self._made = make()
            self._make = None  # (what it held is freed)
        return made

    def __getitem__(self, key):
        return self._mapping()[key]

    def __iter__(self):
        return iter(self._mapping())

    def __len__(self) -> int:
        return len(self._mapping())

    def __contains__(self, key) -> bool:
        return key in self._mapping()

    def get(self, key, default=None):
        return self._mapping().get(key, default)

    def __repr__(self) -> str:
        return repr(self._mapping())


def _well_formed(transitions: Sequence[tuple[int, int, int]], n: int, na: int) -> bool:
    """The transition invariants of LTS, checked column by column and pair by pair in C loops."""
    if not transitions:
        return True
    columns = list(zip(*transitions))
    if len(columns) != 3:
        return False
    if not all(map(operator.lt, transitions, islice(transitions, 1, None))):
        return False
    # sorted: the first and the last transition bound the sources
    _, acts, dsts = columns
    return (0 <= transitions[0][0] and transitions[-1][0] < n and 0 <= min(acts) and max(acts) < na
            and -1 <= min(dsts) and max(dsts) < n)


def make_lts(
    name: str,
    state_names: Sequence[str],
    actions: Sequence[str],
    transitions: Iterable[tuple[int, int, int]],
    end_states: Iterable[int] = (),
    **meta,
) -> LTS:
    """Build an LTS, adding tau at index 0 when missing and sorting/deduplicating transitions."""
    acts = tuple(actions)
    if not acts or acts[0] != TAU:
        if TAU in acts:
            raise ValueError("tau must be the first action when present")
        acts = (TAU, *acts)
        transitions = [(s, a + 1, d) for s, a, d in transitions]
    return LTS(name, tuple(state_names), acts, tuple(sorted(set(transitions))),
               frozenset(end_states), **meta)


def lts_from_labelled(
    name: str,
    state_names: Sequence[str],
    labelled: Iterable[tuple[int, str, int]],
    extra_actions: Iterable[str] = (),
    end_states: Iterable[int] = (),
) -> LTS:
    """Build an LTS from (src, action name, dst) triples; actions indexed in order of first use."""
    labelled = list(labelled)
    index: dict[str, int] = {TAU: 0}
    for _, a, _ in labelled:
        index.setdefault(a, len(index))
    for a in extra_actions:
        index.setdefault(a, len(index))
    trans = [(s, index[a], d) for s, a, d in labelled]
    return LTS(name, tuple(state_names), tuple(index), tuple(sorted(set(trans))),
               frozenset(end_states))


@record
class Automaton:
    """The seed paper's M = (K, Σ, δ, s, F) read off an LTS.

    K: state names; Σ: the alphabet (releasers); δ: (state, action) -> set of next states (a function
    when the LTS is deterministic); s: the start state; F: the END states, or {s} when the process never
    terminates (the paper's F = OFF: the robot runs until it is switched off).
    """

    K: tuple[str, ...]
    Sigma: tuple[str, ...]
    delta: Mapping[tuple[str, str], frozenset[str]]
    s: str
    F: frozenset[str]

    @staticmethod
    def of(lts: LTS) -> Automaton:
        """The paper's 5-tuple for `lts`."""
        delta: dict[tuple[str, str], set[str]] = {}
        for s, a, d in lts.iter_labelled():
            delta.setdefault((lts.state_name(s), a), set()).add(lts.state_name(d))
        final = lts.end_states or frozenset({0})
        return Automaton(
            K=lts.state_names,
            Sigma=lts.alphabet,
            delta={k: frozenset(v) for k, v in delta.items()},
            s=lts.state_names[0],
            F=frozenset(lts.state_name(f) for f in final),
        )

    @property
    def is_deterministic(self) -> bool:
        """δ is a function: no (state, action) has two successors."""
        return all(len(v) == 1 for v in self.delta.values())


seal(__name__)  # the records above get their methods, made at once


def unique_state_names(names: Sequence[str]) -> list[str]:
    """Names made unique by a '#k' suffix, the k-th state of one name (k >= 2) marked: two states
    can share an origin (a prefix's fresh states, a controller's copies of one environment state)."""
    seen: dict[str, int] = {}
    out = []
    for n in names:
        k = seen.get(n, 0)
        seen[n] = k + 1
        out.append(n if k == 0 else f"{n}#{k + 1}")
    return out


def ltsa_reachable_order(successors: Sequence[Iterable[int]], start: int = 0) -> list[int]:
    """The states reachable from `start` in LTSA's `EventState.reachable` order.

    Iterative depth-first search with an explicit stack: a state takes the next number when it is
    popped unvisited; its successors not yet numbered (ERROR, -1, never) are then pushed in the order
    given (ascending action, then target), so the last pushed is explored first. Each successor is a
    state or ERROR. All of them are pushed (in C): one numbered already, or ERROR (marked seen from
    the start), is passed over when popped, which leaves the order of the others as it was.
    """
    order: list[int] = []
    seen: set[int] = {ERROR}
    stack = [start]
    while stack:
        v = stack.pop()
        if v in seen:
            continue
        seen.add(v)
        order.append(v)
        stack += successors[v]
    return order


def distinct_names(bases: Iterable[str], taken: Iterable[str] = ()) -> list[str]:
    """Each base name, or base_2, base_3, ... where it is already taken: identifiers for exports
    (FSP local processes, C enumerators) that must not collide, with each other or with `taken`."""
    used = set(taken)
    out = []
    for base in bases:
        cand, k = base, 2
        while cand in used:
            cand, k = f"{base}_{k}", k + 1
        used.add(cand)
        out.append(cand)
    return out
