"""The partitioned transition relation of a parallel composition (LTSA's `||`), one conjunct per action.

An action's conjunct mentions only the bits of the components that take part in it, so an image
quantifies and renames those bits alone and leaves every other component untouched: no frame
condition `x' = x` is ever built.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ...model.lts import ERROR, LTS
from .encoding import Encoding

# The largest merged cluster relation [BDD nodes] (see PartitionedRelation._clusters): on dining
# philosophers, 1,000 makes N=20 1.8x slower than 5,000 and 50,000 gains nothing (docs/performance.md).
CLUSTER_NODES = 5_000


@dataclass(frozen=True)
class ActionStep:
    """One global action: its label, the components that take it together, and its BDDs.

    `relation` is over the participants' current and next bits and holds the joint moves in which no
    participant goes to ERROR; `enabled` (current bits) is where the joint step can be taken at all;
    `error_pre` is where it can be taken with some participant going to ERROR; `local_error[k]` is
    where participant k can go to ERROR on it.
    """

    name: str
    participants: tuple[int, ...]
    relation: Any
    enabled: Any
    error_pre: Any
    local_error: tuple[Any, ...]
    cur_to_next: dict[str, str]
    next_vars: tuple[str, ...]
    # Every joint alternative, a participant's move into ERROR marked by its err_next bit (next
    # bits 0): its models per source state are the product of the local alternatives' counts.
    alternatives: Any
    alternative_vars: tuple[str, ...]


@dataclass(frozen=True)
class Cluster:
    """The disjunction of the action steps that share one participant set: the unit of an image."""

    participants: tuple[int, ...]
    relation: Any
    cur_vars: tuple[str, ...]
    next_to_cur: dict[str, str]


def _local_tables(lts: LTS):
    """Per action index of `lts`: its moves (src, dst) to non-ERROR states and its sources into ERROR."""
    moves: dict[int, list[tuple[int, int]]] = {}
    errors: dict[int, set[int]] = {}
    for s, a, d in lts.transitions:
        if d == ERROR:
            errors.setdefault(a, set()).add(s)
        else:
            moves.setdefault(a, []).append((s, d))
    return moves, errors


class PartitionedRelation:
    """The steps and clusters of the composition of `encoding.components`, plus the sets the checks use.

    Invariants: a visible action label is one step whose participants are every component with the
    label in its alphabet (so a component that has the label but no transition on it blocks it);
    each component's tau is a step of its own (tau never synchronises).
    """

    def __init__(self, encoding: Encoding):
        self.encoding = enc = encoding
        mgr = enc.manager
        comps = enc.components
        tables = [_local_tables(lts) for lts in comps]
        # Visible labels in order of first appearance, components in composition order.
        order: dict[str, list[int]] = {}
        for i, lts in enumerate(comps):
            for label in lts.alphabet:
                order.setdefault(label, []).append(i)
        self._local_cache: dict[tuple[int, int], tuple[Any, Any, Any]] = {}
        steps: list[ActionStep] = []
        for i in range(len(comps)):
            if 0 in tables[i][0] or 0 in tables[i][1]:
                steps.append(self._step("tau", ((i, 0),), tables))
        for label, members in order.items():
            pairs = tuple((i, comps[i].actions.index(label)) for i in members)
            steps.append(self._step(label, pairs, tables))
        # Steps that can never fire (a participant lacks the label's transitions) are dropped.
        self.steps: tuple[ActionStep, ...] = tuple(s for s in steps if s.enabled != mgr.false)
        self.clusters: tuple[Cluster, ...] = self._clusters()
        self.enabled = mgr.false
        self.error_pre = mgr.false
        for s in self.steps:
            self.enabled |= s.enabled
            self.error_pre |= s.error_pre
        self.end = self._end_states()

    def _end_states(self) -> Any:
        """LTSA's END rule (Analyser.isEND), for states without successors.

        A terminating component (one with an END state) must be at its END state; the others may
        be anywhere, provided their alphabets lie within the terminating components' alphabets;
        with no terminating component nothing is END.
        """
        enc, mgr = self.encoding, self.encoding.manager
        terminating: set[str] = set()
        others: set[str] = set()
        for lts in enc.components:
            # As fsmlang.model.compose classifies them (LTSA's endseq > 0): a component whose END
            # is its start state counts among the others for the alphabet test.
            (terminating if lts.end_states and min(lts.end_states) > 0 else others).update(lts.alphabet)
        if not any(lts.end_states for lts in enc.components) or not others <= terminating:
            return mgr.false
        end = mgr.true
        for i, lts in enumerate(enc.components):
            if lts.end_states:
                end &= enc.local_state(i, min(lts.end_states))
        return end

    def _local(self, i: int, a: int, tables) -> tuple[Any, Any, Any]:
        """Component i's (moves relation, enabled set, error sources) on its action index a."""
        key = (i, a)
        if key not in self._local_cache:
            enc, mgr = self.encoding, self.encoding.manager
            moves = tables[i][0].get(a, [])
            errors = tables[i][1].get(a, set())
            by_src: dict[int, list[int]] = {}
            for s, d in moves:
                by_src.setdefault(s, []).append(d)
            rel = mgr.false
            for s, dsts in sorted(by_src.items()):
                targets = mgr.false
                for d in dsts:
                    targets |= enc.local_state(i, d, next_state=True)
                rel |= enc.local_state(i, s) & targets
            err = enc.local_set(i, errors)
            enabled = enc.local_set(i, by_src) | err
            self._local_cache[key] = (rel, enabled, err)
        return self._local_cache[key]

    def _step(self, name: str, pairs: tuple[tuple[int, int], ...], tables) -> ActionStep:
        """The joint step of the (component, action index) pairs."""
        mgr = self.encoding.manager
        enc = self.encoding
        rel, enabled, any_error, alternatives = mgr.true, mgr.true, mgr.false, mgr.true
        local_error = []
        for i, a in pairs:
            r, e, x = self._local(i, a, tables)
            rel &= r
            enabled &= e
            any_error |= x
            local_error.append(x)
            flag = mgr.cube({enc.vars[i].err_next: True})
            alternatives &= (r & ~flag) | (x & flag & enc.local_state(i, 0, next_state=True))
        participants = tuple(i for i, _ in pairs)
        cv = [enc.vars[i] for i in participants]
        return ActionStep(
            name=name,
            participants=participants,
            relation=rel,
            enabled=enabled,
            error_pre=enabled & any_error,
            local_error=tuple(local_error),
            cur_to_next={c: n for v in cv for c, n in zip(v.cur, v.nxt)},
            next_vars=tuple(n for v in cv for n in v.nxt),
            alternatives=alternatives,
            alternative_vars=tuple(n for v in cv for n in (*v.nxt, v.err_next)),
        )

    def _clusters(self) -> tuple[Cluster, ...]:
        """Clusters of steps: the fewer images per BFS layer the better, while each stays small.

        Every image costs a relational product and a rename of the whole frontier, so clusters are
        made as wide as CLUSTER_NODES allows: steps are first grouped by their first participant
        (a component's own steps and those it shares with later neighbours), then neighbouring
        groups are merged in composition order while the merged relation has at most
        CLUSTER_NODES nodes (NuSMV's threshold clustering). A step is framed (next bits equal
        current bits) on the cluster's participants it does not move.
        """
        mgr = self.encoding.manager
        groups: dict[int, list[ActionStep]] = {}
        for step in self.steps:
            if step.relation != mgr.false:
                groups.setdefault(step.participants[0], []).append(step)
        out: list[Cluster] = []
        for steps in groups.values():
            union = tuple(sorted({i for step in steps for i in step.participants}))
            rel = mgr.false
            for step in steps:
                rel |= step.relation & self._frame(set(union) - set(step.participants))
            cluster = self._cluster(rel, union)
            if out:
                wider = self._merge(out[-1], cluster)
                if wider.relation.dag_size <= CLUSTER_NODES:
                    out[-1] = wider
                    continue
            out.append(cluster)
        return tuple(out)

    def _merge(self, a: Cluster, b: Cluster) -> Cluster:
        """One cluster doing what a or b does, over both participant sets."""
        union = tuple(sorted(set(a.participants) | set(b.participants)))
        rel = (a.relation & self._frame(set(b.participants) - set(a.participants))) | (
            b.relation & self._frame(set(a.participants) - set(b.participants)))
        return self._cluster(rel, union)

    def _cluster(self, relation: Any, participants: tuple[int, ...]) -> Cluster:
        """The cluster of `relation` over `participants`."""
        cv = [self.encoding.vars[i] for i in participants]
        return Cluster(
            participants=participants,
            relation=relation,
            cur_vars=tuple(c for v in cv for c in v.cur),
            next_to_cur={n: c for v in cv for c, n in zip(v.cur, v.nxt)},
        )

    def _frame(self, components) -> Any:
        """The listed components keep their local states: each next bit equals its current bit."""
        mgr = self.encoding.manager
        frame = mgr.true
        for i in components:
            cv = self.encoding.vars[i]
            for c, n in zip(cv.cur, cv.nxt):
                frame &= mgr.var(c).equiv(mgr.var(n))
        return frame

    def image(self, cluster: Cluster, states: Any) -> Any:
        """The states reached from `states` by one step of `cluster` (current bits)."""
        mgr = self.encoding.manager
        moved = mgr.and_exists(states, cluster.relation, cluster.cur_vars)
        return mgr.rename(moved, cluster.next_to_cur)

    def preimage(self, step: ActionStep, states: Any) -> Any:
        """The states from which one `step` leads into `states` (current bits)."""
        mgr = self.encoding.manager
        shifted = mgr.rename(states, step.cur_to_next)
        return mgr.and_exists(shifted, step.relation, step.next_vars)
