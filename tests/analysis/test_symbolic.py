"""The symbolic engine agrees with a plain explicit BFS on generated compositions, and on known models."""

from __future__ import annotations

import csv
import math
import sys
from collections import deque
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fsmlang.analysis.symbolic import SYMBOLIC_THRESHOLD, choose_engine, symbolic_check
from fsmlang.diagnostics import StateExplosionError, UsageError
from fsmlang.model.lts import LTS, lts_from_labelled, make_lts

REPO = Path(__file__).resolve().parents[2]
CORPUS = REPO / ".." / "shared" / "corpus"
sys.path.insert(0, str(REPO))
from benchmarks.models import diners  # noqa: E402 (after the path set-up / importorskip above)

ERROR = -1


# ---- a tiny reference: explicit BFS over tuples of local states ----------------------------------

def _joint_moves(components: list[LTS]):
    """The function giving (label, successor or ERROR) for every joint alternative from a state."""
    labels: dict[str, list[int]] = {}
    for i, c in enumerate(components):
        for a in c.alphabet:
            labels.setdefault(a, []).append(i)
    tables = [c.out_table() for c in components]

    def moves(state):
        """(label, successor or ERROR) for every joint alternative from `state`."""
        out = []
        for i, table in enumerate(tables):
            for a, d in table[state[i]]:
                if a == 0:
                    out.append(("tau", ERROR if d == ERROR else state[:i] + (d,) + state[i + 1:]))
        for label, members in labels.items():
            combos = [()]
            for i in members:
                a = components[i].actions.index(label)
                targets = [d for b, d in tables[i][state[i]] if b == a]
                combos = [c + ((i, d),) for c in combos for d in targets]
            for combo in combos:
                if not combo:
                    continue
                if any(d == ERROR for _, d in combo):
                    out.append((label, ERROR))
                    continue
                nxt = list(state)
                for i, d in combo:
                    nxt[i] = d
                out.append((label, tuple(nxt)))
        return out

    return moves


def _end_test(components: list[LTS]):
    """The function saying whether a joint state is the composite's END (LTSA's rule)."""
    def terminates(c):  # LTSA's endseq > 0
        return bool(c.end_states) and min(c.end_states) > 0

    term_alpha = {a for c in components if terminates(c) for a in c.alphabet}
    other_alpha = {a for c in components if not terminates(c) for a in c.alphabet}
    can_end = any(c.end_states for c in components) and other_alpha <= term_alpha

    def is_end(state):
        return can_end and all(s == min(c.end_states) for c, s in zip(components, state) if c.end_states)

    return is_end


def reference(components: list[LTS]) -> dict:
    """States, transitions, shortest deadlock/ERROR distances of ||components, by explicit BFS."""
    moves = _joint_moves(components)
    is_end = _end_test(components)
    start = (0,) * len(components)
    dist = {start: 0}
    queue = deque([start])
    transitions = ends = 0
    deadlock = error = None
    while queue:
        s = queue.popleft()
        succ = moves(s)
        transitions += len(succ)
        if not succ:
            if is_end(s):
                ends += 1
            elif deadlock is None:
                deadlock = dist[s]
        for _, d in succ:
            if d == ERROR:
                if error is None:
                    error = dist[s] + 1
            elif d not in dist:
                dist[d] = dist[s] + 1
                queue.append(d)
    return {
        "states": len(dist) - max(0, ends - 1),
        "transitions": transitions,
        "layers": max(dist.values()) + 1,
        "deadlock": deadlock,
        "error": error,
        "moves": moves,
        "is_end": is_end,
    }


def replay(ref: dict, trace: tuple[str, ...]) -> set:
    """The states (ERROR included) reachable from the start along `trace`."""
    current = {ref["start"]}
    for label in trace:
        current = {d for s in current if s != ERROR for a, d in ref["moves"](s) if a == label}
    return current


# ---- generated compositions ----------------------------------------------------------------------

POOL = ("a", "b", "c", "d")


@st.composite
def component(draw, index: int) -> LTS:
    """A small LTS over a subset of POOL, with tau, ERROR and END sometimes."""
    n = draw(st.integers(1, 5))
    alphabet = draw(st.lists(st.sampled_from(POOL), min_size=1, max_size=4, unique=True))
    acts = ["tau", *alphabet]
    dst = st.integers(-1, n - 1) if draw(st.booleans()) else st.integers(0, n - 1)
    trans = draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, len(acts) - 1), dst),
                          max_size=3 * n, unique=True))
    if not draw(st.booleans()):
        trans = [t for t in trans if t[1] != 0]  # often no tau at all
    ends = draw(st.sets(st.integers(0, n - 1), max_size=1)) if draw(st.integers(0, 3)) == 0 else set()
    return make_lts(f"P{index}", [f"s{k}" for k in range(n)], acts, trans, ends,
                    is_property=draw(st.booleans()))


@st.composite
def composition(draw) -> list[LTS]:
    k = draw(st.integers(2, 4))
    return [draw(component(i)) for i in range(k)]


def check_against_reference(components: list[LTS], backend: str | None = None) -> None:
    ref = reference(components)
    ref["start"] = (0,) * len(components)
    got = symbolic_check(components, count_transitions=True, backend=backend)
    assert got.states == ref["states"]
    assert got.transitions == ref["transitions"]
    assert got.layers == ref["layers"]
    assert got.deadlock == (ref["deadlock"] is not None)
    assert got.error == (ref["error"] is not None)
    if got.deadlock:
        assert len(got.deadlock_trace) == ref["deadlock"]
        ends = replay(ref, got.deadlock_trace)
        assert any(s != ERROR and not ref["moves"](s) and not ref["is_end"](s) for s in ends)
    else:
        assert got.deadlock_trace is None
    if got.error:
        assert len(got.error_trace) == ref["error"]
        assert ERROR in replay(ref, got.error_trace)
        culprit = next(c for c in components if c.name == got.error_component)
        assert culprit.has_error and got.error_is_property == culprit.is_property
    else:
        assert got.error_trace is None and got.error_component is None


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(composition())
def test_symbolic_matches_reference_bfs(components):
    check_against_reference(components)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(composition())
def test_autoref_backend_matches_reference_bfs(components):
    check_against_reference(components, backend="autoref")


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(composition())
def test_without_traces_same_verdicts(components):
    full = symbolic_check(components)
    bare = symbolic_check(components, want_trace=False)
    assert (bare.states, bare.deadlock, bare.error, bare.layers) == (
        full.states, full.deadlock, full.error, full.layers)
    assert bare.deadlock_trace is None and bare.error_trace is None


# ---- hand-made cases -----------------------------------------------------------------------------

def test_handshake_deadlock_trace_and_state():
    # P = (a->b->P), Q = (a->c->Q) with c, b shared crosswise: after a both wait for each other.
    p = lts_from_labelled("P", ["P0", "P1"], [(0, "a", 1), (1, "b", 0)], extra_actions=["c"])
    q = lts_from_labelled("Q", ["Q0", "Q1"], [(0, "a", 1), (1, "c", 0)], extra_actions=["b"])
    got = symbolic_check([p, q])
    assert got.states == 2
    assert got.deadlock_trace == ("a",)
    assert got.deadlock_state == ("P1", "Q1")


def test_property_violation_names_the_property():
    proc = lts_from_labelled("PROC", ["0", "1"], [(0, "up", 1), (1, "up", 0)])
    prop = LTS("SAFE", ("0",), ("tau", "up", "down"), ((0, 1, 0), (0, 2, -1)), is_property=True)
    downer = lts_from_labelled("D", ["0", "1"], [(0, "up", 1), (1, "down", 1)])
    got = symbolic_check([proc, prop, downer])
    assert got.error_trace == ("up", "down")
    assert got.error_component == "SAFE" and got.error_is_property


def test_terminated_composition_is_no_deadlock():
    p = lts_from_labelled("P", ["0", "E"], [(0, "go", 1)], end_states=[1])
    q = lts_from_labelled("Q", ["0", "E"], [(0, "go", 1)], end_states=[1])
    got = symbolic_check([p, q])
    assert not got.deadlock and got.states == 2


def test_counts_past_two_to_the_64_are_exact():
    comps = [lts_from_labelled(f"C{i}", ["0", "1", "2"], [(0, f"x{i}", 1), (1, f"y{i}", 2),
                                                           (2, f"z{i}", 0)]) for i in range(41)]
    got = symbolic_check(comps, want_trace=False)
    assert got.states == 3 ** 41 and got.states > 2 ** 64


@pytest.mark.parametrize("n, states", [(2, 36), (3, 214), (5, 7774), (7, 279934), (8, 6 ** 8)])
def test_dining_philosophers_state_counts(n, states):
    got = symbolic_check(diners(n))
    assert got.states == states
    # Every philosopher sits down and takes the right fork: 2N steps.
    assert len(got.deadlock_trace) == 2 * n
    assert got.deadlock_state == ("2", "1") * n


def test_dining_philosophers_match_ltsa_corpus():
    expected = CORPUS / "expected.tsv"
    if not expected.exists():
        pytest.skip(f"LTSA corpus not present at {expected}")
    with expected.open(encoding="utf-8") as f:
        rows = [r for r in csv.reader((line for line in f if not line.startswith("#")),
                                      delimiter="\t")]
    row = next(r for r in rows if r[0] == "book__chapter6_lts__DiningPhilosophers.lts"
               and r[1] == "DINERS")
    got = symbolic_check(diners(5), count_transitions=True)
    assert (got.states, got.transitions) == (int(row[2]), int(row[3]))
    assert got.deadlock == (row[4] == "DEADLOCK")


def test_node_limit_raises_state_explosion_with_progress():
    with pytest.raises(StateExplosionError) as info:
        symbolic_check(diners(10), max_nodes=2000)
    message = str(info.value)
    assert "2,000" in message and "BFS layers" in message and "reachable states" in message


def far_apart_pairs(n: int) -> list[LTS]:
    """A_0..A_n-1 then B_0..B_n-1, A_i and B_i moving in lock step: 2**n BDD nodes in this order."""
    def flipper(name: str, i: int) -> LTS:
        return lts_from_labelled(name, ["0", "1"], [(0, f"t{i}", 1), (1, f"u{i}", 0)])
    return [flipper(f"A{i}", i) for i in range(n)] + [flipper(f"B{i}", i) for i in range(n)]


def test_memory_cap_raises_state_explosion():
    with pytest.raises(StateExplosionError) as info:
        symbolic_check(far_apart_pairs(26), max_memory=64 * 2 ** 20)
    assert "memory cap of 64 MiB" in str(info.value)


def test_bad_arguments_are_usage_errors():
    with pytest.raises(UsageError):
        symbolic_check([])
    with pytest.raises(UsageError):
        symbolic_check(["P"])
    with pytest.raises(UsageError):
        symbolic_check(diners(2), max_nodes=0)


def test_choose_engine_by_product_of_sizes():
    assert choose_engine(diners(5)) == "explicit"
    assert math.prod(c.n_states for c in diners(9)) > SYMBOLIC_THRESHOLD
    assert choose_engine(diners(9)) == "symbolic"


# ---- against the explicit engine -----------------------------------------------------------------

@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(composition())
def test_symbolic_matches_explicit_engine(components):
    search = pytest.importorskip("fsmlang.analysis.search")
    compose = pytest.importorskip("fsmlang.model.compose")
    explicit = search.search(compose.Product(tuple(components)))
    got = symbolic_check(components, count_transitions=True)
    assert (got.states, got.transitions) == (explicit.states, explicit.transitions)
    assert got.deadlock == (explicit.deadlock_trace is not None)
    if got.deadlock:
        assert len(got.deadlock_trace) == len(explicit.deadlock_trace)
    assert got.error == bool(explicit.violations)
    if got.error:
        assert len(got.error_trace) == min(len(v.trace) for v in explicit.violations)


@pytest.mark.parametrize("n", [3, 5])
def test_dining_philosophers_match_explicit_engine(n):
    search = pytest.importorskip("fsmlang.analysis.search")
    compose = pytest.importorskip("fsmlang.model.compose")
    explicit = search.search(compose.Product(tuple(diners(n))))
    got = symbolic_check(diners(n), count_transitions=True)
    assert (got.states, got.transitions) == (explicit.states, explicit.transitions)
    assert len(got.deadlock_trace) == len(explicit.deadlock_trace)
