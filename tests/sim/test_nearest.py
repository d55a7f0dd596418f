"""The kept attractor tree answers as a brute-force search over the free points does."""

import numpy as np
import pytest

from fsmlang.model.lts import lts_from_labelled
from fsmlang.sim.nearest import NearestFreeIndex


def _brute(points, free, queries, bound):
    idx = np.full(len(queries), -1)
    dist = np.full(len(queries), np.inf)
    cand = np.flatnonzero(free)
    if len(cand):
        d = np.linalg.norm(queries[:, None, :] - points[cand][None], axis=2)
        k = np.argmin(d, axis=1)
        near = d[np.arange(len(queries)), k]
        hit = near <= bound
        idx[hit], dist[hit] = cand[k[hit]], near[hit]
    return idx, dist


@pytest.mark.parametrize("fraction", [0.0, 0.05, 0.5, 1.0])
def test_masked_tree_agrees_with_brute_force_while_points_are_taken(fraction):
    rng = np.random.default_rng(4)
    points = rng.uniform(0, 20, (400, 2))
    free = np.ones(400, bool)
    index = NearestFreeIndex(rebuild_fraction=fraction)
    for _ in range(25):
        queries = rng.uniform(0, 20, (300, 2))
        idx, dist = index.query(points, free, queries, 3.0)
        want_idx, want_dist = _brute(points, free, queries, 3.0)
        assert np.array_equal(idx, want_idx)
        assert np.allclose(dist[idx >= 0], want_dist[idx >= 0])
        assert np.all(np.isinf(dist[idx < 0]))
        # take the points the queries found first (clustered, as pick-ups are)
        free[idx[idx >= 0][:15]] = False
    if fraction == 0.0:
        assert index.builds > 10  # every step with a pick-up rebuilt
    if fraction == 1.0:
        assert index.builds == 1  # masking alone, never rebuilt


def test_remembered_answers_of_moving_queries_agree_with_brute_force():
    rng = np.random.default_rng(6)
    points = rng.uniform(0, 15, (300, 2))
    free = np.ones(300, bool)
    walkers = rng.uniform(0, 15, (200, 2))
    index = NearestFreeIndex(capacity=200)
    for step in range(60):
        walkers += rng.normal(0, 0.05, walkers.shape)  # robots drift a few cm a step
        ids = np.sort(rng.choice(200, 150, replace=False))  # a varying subset reads
        idx, dist = index.query(points, free, walkers[ids], 2.0, ids)
        want_idx, want_dist = _brute(points, free, walkers[ids], 2.0)
        assert np.array_equal(idx, want_idx)
        assert np.allclose(dist[idx >= 0], want_dist[idx >= 0])
        free[idx[idx >= 0][:3]] = False
        if step == 30:
            free[:40] = True  # points free again: what was remembered is forgotten
    assert index.searched < 0.6 * 60 * 150  # most answers were kept, not searched


def test_refreed_or_moved_points_force_a_rebuild():
    rng = np.random.default_rng(5)
    points = rng.uniform(0, 10, (200, 2))
    free = np.ones(200, bool)
    free[:50] = False
    index = NearestFreeIndex(rebuild_fraction=1.0)
    queries = rng.uniform(0, 10, (100, 2))
    index.query(points, free, queries, 2.0)
    free[:50] = True  # points the tree never held become free
    assert np.array_equal(index.query(points, free, queries, 2.0)[0],
                          _brute(points, free, queries, 2.0)[0])
    points[60] = queries[0]  # a free point moves onto a query
    idx, dist = index.query(points, free, queries, 2.0)
    assert idx[0] == 60 and dist[0] == 0.0
    assert index.builds == 3


def test_nothing_free_or_nothing_in_range():
    points = np.array([[0.0, 0.0], [5.0, 5.0]])
    index = NearestFreeIndex()
    idx, dist = index.query(points, np.zeros(2, bool), np.zeros((3, 2)), 1.0)
    assert np.all(idx == -1) and np.all(np.isinf(dist))
    idx, dist = index.query(points, np.array([False, True]), np.zeros((1, 2)), 1.0)
    assert idx[0] == -1 and np.isinf(dist[0])


# Entered without a visibility releaser: OFF must search for ACQUIRE_RED, which it leads to.
_BLIND_START = lts_from_labelled(
    "BLIND", ("OFF", "ACQUIRE_RED", "DELIVER_RED", "WANDER"),
    ((0, "on", 1), (1, "red_in_gripper", 2), (2, "close_to_red_bin", 3), (3, "red_visible", 1)))


@pytest.mark.parametrize("spec", [None, _BLIND_START], ids=["HOM_FOR", "BLIND"])
def test_searching_only_robots_that_read_changes_no_trajectory(monkeypatch, spec):
    from fsmlang.sim.tasks import foraging

    def run():
        sim = foraging.Foraging(spec, 150, np.random.default_rng(2), area_per_robot=2.0)
        for _ in range(60):
            sim.step()
        return sim

    gated = run()
    monkeypatch.setattr(foraging.Foraging, "_robots_reading", lambda self, colour: None)
    everyone = run()
    assert gated.trace == everyone.trace and gated.trace
    assert np.array_equal(gated.pos, everyone.pos)
    assert np.array_equal(gated.carrying, everyone.carrying) and (gated.carrying >= 0).any()


def test_a_point_free_again_is_seen_by_remembered_queries():
    # taken A, B before the answer C, and D after it: C is remembered with D's distance as bound
    points = np.array([[0.5, 0.0], [0.7, 0.0], [1.0, 0.0], [1.2, 0.0], [1.5, 0.0]])
    query, ids = np.zeros((1, 2)), np.array([0])
    index = NearestFreeIndex(capacity=1, rebuild_fraction=1.0)
    free = np.ones(5, bool)
    assert index.query(points, free, query, 2.0, ids)[0][0] == 0
    free[[0, 1, 3]] = False
    assert index.query(points, free, query, 2.0, ids)[0][0] == 2
    free[0] = True  # back where it was: the tree stays valid, the remembered answer does not
    assert index.query(points, free, query, 2.0, ids)[0][0] == 0
    assert index.builds == 1
