"""Balch's social entropy: limiting cases, a hand-computed hierarchy, and a brute-force cross-check."""

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import connected_components

from fsmlang.diagnostics import UsageError
from fsmlang.experiments.diversity import (
    behavioural_differences,
    entropy_profile,
    hierarchic_social_entropy,
    occupancy_from_trace,
    simple_social_entropy,
    team_diversity,
)


def h2(*p):
    return -sum(x * math.log2(x) for x in p if x > 0)


@pytest.mark.parametrize("labels, expected", [
    (["A"] * 5, 0.0),                       # identical team
    (list("abcd"), 2.0),                    # N all different: log2 N
    (list("abcdefgh"), 3.0),
    (["x", "x", "y", "y"], 1.0),
    (["x", "x", "x", "y"], h2(0.75, 0.25)),
    ([], 0.0),
])
def test_simple_social_entropy(labels, expected):
    assert simple_social_entropy(labels) == pytest.approx(expected)


def test_identical_team_has_zero_hierarchic_entropy():
    occ = np.tile([0.2, 0.5, 0.3], (6, 1))
    assert hierarchic_social_entropy(behavioural_differences(occ)) == 0.0
    assert entropy_profile(np.zeros((6, 6))) == []


def test_hand_computed_hierarchy_of_three_robots():
    # D(a,b)=0.2, D(a,c)=0.6, D(b,c)=0.8. Single linkage: {a,b} at 0.2, all at 0.6.
    # H = log2 3 on [0, 0.2), H(2/3, 1/3) on [0.2, 0.6), 0 after.
    d = np.array([[0, 0.2, 0.6], [0.2, 0, 0.8], [0.6, 0.8, 0]])
    pieces = entropy_profile(d)
    assert [(lo, hi) for lo, hi, _ in pieces] == [(0.0, 0.2), (0.2, 0.6)]
    assert pieces[0][2] == pytest.approx(math.log2(3))
    assert pieces[1][2] == pytest.approx(h2(2 / 3, 1 / 3))
    expected = 0.2 * math.log2(3) + 0.4 * h2(2 / 3, 1 / 3)  # = 0.31699 + 0.36732
    assert hierarchic_social_entropy(d) == pytest.approx(expected)
    assert expected == pytest.approx(0.684311, abs=1e-6)


def test_two_pairs_at_distance_one_and_identical_twins():
    # Robots 0,1 identical, 2,3 identical, the pairs 1 apart: H = 1 bit on [0, 1).
    occ = np.array([[1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 1.0]])
    assert hierarchic_social_entropy(behavioural_differences(occ)) == pytest.approx(1.0)


def brute_force_entropy(d):
    """S from the definition: H at each level from the components of the graph 'difference <= h'."""
    levels = sorted({0.0, *d[np.triu_indices(len(d), 1)].tolist()})
    total = 0.0
    for lo, hi in itertools.pairwise(levels):
        _, labels = connected_components(d <= lo, directed=False)
        total += (hi - lo) * simple_social_entropy(labels)
    return total


@settings(max_examples=40, deadline=None)
@given(st.integers(2, 7).flatmap(lambda n: st.lists(
    st.lists(st.integers(0, 5), min_size=3, max_size=3), min_size=n, max_size=n)))
def test_hierarchic_entropy_matches_the_definition(counts):
    occ = np.array(counts, dtype=float) + 0.0
    occ[occ.sum(axis=1) == 0] = [1, 0, 0]
    occ /= occ.sum(axis=1, keepdims=True)
    d = behavioural_differences(occ)
    s = hierarchic_social_entropy(d)
    assert s == pytest.approx(brute_force_entropy(d), abs=1e-12)
    assert 0.0 <= s <= math.log2(len(d)) * d.max() + 1e-12
    assert hierarchic_social_entropy(2 * d) == pytest.approx(2 * s)  # S scales with the difference


def test_total_variation_is_half_l1():
    d = behavioural_differences(np.array([[0.5, 0.5, 0.0], [0.0, 0.5, 0.5], [1.0, 0.0, 0.0]]))
    assert d.tolist() == [[0.0, 0.5, 0.5], [0.5, 0.0, 1.0], [0.5, 1.0, 0.0]]


def test_occupancy_from_a_hand_trace():
    # 10 steps. Robot 0: OFF at 0, WANDER from step 0 (fired in step 0), ACQUIRE from 6.
    # Robot 1 never changes: OFF all along.
    trace = [{"step": 0, "robot": 0, "from": "OFF", "to": "WANDER"},
             {"step": 6, "robot": 0, "from": "WANDER", "to": "ACQUIRE"}]
    names, occ = occupancy_from_trace(trace, ["OFF", "OFF"], 10)
    assert names == ("ACQUIRE", "OFF", "WANDER")
    assert occ.tolist() == [[0.4, 0.0, 0.6], [0.0, 1.0, 0.0]]
    names, occ = occupancy_from_trace(trace, ["OFF", "OFF"], 10, ["OFF", "WANDER", "ACQUIRE"])
    assert occ[0].tolist() == [0.0, 0.6, 0.4]


def test_team_diversity_of_two_castes():
    trace = [{"step": 0, "robot": 0, "to": "A"}, {"step": 0, "robot": 1, "to": "B"}]
    out = team_diversity(trace, ["S", "S"], 4, ["RED_FOR", "BLUE_FOR"])
    assert out == {"occupancy_entropy": pytest.approx(1.0), "caste_entropy": pytest.approx(1.0)}


def _forager(name, colours):
    from fsmlang.model.lts import lts_from_labelled

    states, moves = ["OFF", "WANDER"], [(0, "on", 1)]
    for c in colours:
        a, d = len(states), len(states) + 1
        states += [f"ACQUIRE_{c.upper()}", f"DELIVER_{c.upper()}"]
        moves += [(1, f"{c}_visible", a), (a, f"{c}_in_gripper", d), (d, f"close_to_{c}_bin", 1)]
    return lts_from_labelled(name, states, moves)


def test_identical_controllers_are_at_policy_distance_zero_whatever_they_met():
    from fsmlang.experiments.diversity import policy_differences

    hom = _forager("HOM", ["red", "blue"])
    assert not policy_differences([hom] * 4).any()
    assert not policy_differences([hom] * 4, "fair").any()
    # their occupancies differ (one robot found red, the other did not): only the old measure sees it
    trace = [{"step": 0, "robot": 0, "to": "WANDER"}, {"step": 0, "robot": 1, "to": "WANDER"},
             {"step": 2, "robot": 0, "to": "ACQUIRE_RED"}]
    out = team_diversity(trace, ["OFF", "OFF"], 4, ["HOM", "HOM"], [hom, hom])
    assert out["social_entropy"] == 0.0 and out["occupancy_entropy"] > 0.0


def test_policy_distance_counts_the_situations_where_choices_differ():
    from fsmlang.experiments.diversity import policy_differences

    red, blue = _forager("RED", ["red"]), _forager("BLUE", ["blue"])
    d = policy_differences([red, red, blue])
    # states OFF WANDER ACQUIRE_RED DELIVER_RED ACQUIRE_BLUE DELIVER_BLUE: OFF agrees (both fire on
    # or both stay); WANDER differs unless neither colour is visible (3 of 4 combinations); the four
    # colour states each exist in only one of them (differ always)
    assert d[0, 1] == 0.0 and d[0, 2] == pytest.approx((0 + 0.75 + 4) / 6)
    assert hierarchic_social_entropy(d) > 0


@pytest.mark.parametrize("call, message", [
    (lambda: hierarchic_social_entropy(np.zeros((2, 3))), "square"),
    (lambda: hierarchic_social_entropy(np.array([[0, 1], [2, 0]])), "symmetric"),
    (lambda: hierarchic_social_entropy(np.array([[0, -1], [-1, 0]])), ">= 0"),
    (lambda: occupancy_from_trace([{"step": 1, "robot": 5, "to": "A"}], ["S"], 3), "robot 5"),
    (lambda: occupancy_from_trace([], ["S"], 0), "at least one step"),
    (lambda: occupancy_from_trace([{"step": 1, "robot": 0, "to": "Z"}], ["S"], 3, ["S"]), "'Z'"),
])
def test_bad_input_is_a_usage_error(call, message):
    with pytest.raises(UsageError, match=message):
        call()
