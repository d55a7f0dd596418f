"""The small-team fast paths agree bit for bit with the general code they stand in for.

DenseField against world.neighbour_pairs + world.total_repulsion, CommandPlan against one
Behaviour.command per state, and TeamController's (state, code) table against its masked look-up.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmlang.controller.runtime import TeamController
from fsmlang.model.lts import lts_from_labelled
from fsmlang.sim.commands import CommandPlan
from fsmlang.sim.dense import DenseField
from fsmlang.sim.schemas import Percepts, behaviours_from_table
from fsmlang.sim.world import (
    Arena,
    RepulsionGains,
    RobotSpec,
    neighbour_pairs,
    search_radius,
    total_repulsion,
)

ROBOT, GAINS = RobotSpec(), RepulsionGains()


def _world(rng: np.random.Generator, n: int, side: float, crowd: float):
    """n robots in a `side` x `side` arena, packed into its central `crowd` fraction, at speeds up
    to v_max (some pairs approach fast enough to be 'unavoidable')."""
    arena = Arena(0.0, side, 0.0, side)
    lo, hi = side * (0.5 - crowd / 2), side * (0.5 + crowd / 2)
    pos = rng.uniform(max(lo, ROBOT.radius), min(hi, side - ROBOT.radius), (n, 2))
    angle = rng.uniform(0, 2 * np.pi, n)
    speed = rng.uniform(0, ROBOT.v_max, n)
    vel = speed[:, None] * np.stack([np.cos(angle), np.sin(angle)], 1)
    return arena, pos, vel


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 48), side=st.sampled_from([2.0, 4.0, 10.0]),
       crowd=st.sampled_from([0.2, 0.6, 1.0]), compiled=st.booleans())
def test_dense_field_is_the_general_search_and_repulsion(seed, n, side, crowd, compiled):
    arena, pos, vel = _world(np.random.default_rng(seed), n, side, crowd)
    pairs, rep = DenseField(n, arena, ROBOT, GAINS, compiled=compiled)(pos, vel)
    want_pairs = neighbour_pairs(pos, search_radius(ROBOT, GAINS))
    want = total_repulsion(pos, vel, want_pairs, arena, ROBOT, GAINS)
    assert np.array_equal(pairs.i, want_pairs.i) and np.array_equal(pairs.j, want_pairs.j)
    assert _same_bits(rep.force, want.force.astype(float))  # world: int zeros when no term
    assert np.array_equal(rep.unavoidable, want.unavoidable)


@pytest.mark.parametrize("compiled", [False, True])
def test_dense_field_takes_the_saturated_path_and_still_agrees(compiled):
    arena = Arena(0.0, 4.0, 0.0, 4.0)
    pos = np.array([[1.0, 1.0], [1.32, 1.0], [3.0, 3.0]])  # robots 0 and 1 nearly touching ...
    vel = np.array([[0.5, 0.0], [-0.5, 0.0], [0.0, 0.0]])  # ... closing at 1 m/s: cannot stop
    pairs, rep = DenseField(3, arena, ROBOT, GAINS, compiled=compiled)(pos, vel)
    want = total_repulsion(pos, vel, neighbour_pairs(pos, search_radius(ROBOT, GAINS)), arena,
                           ROBOT, GAINS)
    assert rep.unavoidable.tolist() == [1, 1, 0] == want.unavoidable.tolist()
    assert _same_bits(rep.force, want.force.astype(float))  # world: int zeros when no term


def _percepts(rng: np.random.Generator, n: int, moving: tuple[str, ...]) -> Percepts:
    pc = Percepts(rng.normal(size=(n, 2)), rng.normal(size=(n, 2)), 0.5, 0.15,
                  rng.normal(size=(n, 2)), rng.normal(size=(n, 2)), np.zeros((0, 3)),
                  (np.zeros(0, np.intp), np.zeros(0, np.intp)))
    for t in ("a", "b", "c"):
        pc.targets[t] = rng.normal(size=(n, 2))
    for t in moving:
        pc.target_vel[t] = rng.normal(size=(n, 2))
    return pc


TABLE = {  # three attract states (one class), two formation states (one class), and loners
    "A": [(1.0, "attract", {"target": "a", "alpha_p": 0.5, "alpha_v": 0.7}), (1.0, "repel", {})],
    "B": [(1.0, "attract", {"target": "b", "alpha_p": 0.5, "alpha_v": 0.7}), (1.0, "repel", {})],
    "C": [(1.0, "attract", {"target": "c", "alpha_p": 0.5, "alpha_v": 0.7}), (1.0, "repel", {})],
    "D": [(1.0, "attract", {"target": "a", "alpha_p": 0.9, "alpha_v": 0.7})],  # other gains
    "F1": [(2.0, "maintain_formation", {"slot": "a", "speed": 0.4, "dead_zone": 0.05,
                                         "controlled_zone": 0.5}), (0.5, "noise", {"speed": 0.3})],
    "F2": [(2.0, "maintain_formation", {"slot": "b", "speed": 0.4, "dead_zone": 0.05,
                                         "controlled_zone": 0.5}), (0.5, "noise", {"speed": 0.3})],
    "OFF": [(1.0, "stop", {})],
}


def test_command_classes_group_states_that_differ_only_in_their_aim():
    plan = CommandPlan(tuple(TABLE), behaviours_from_table(TABLE))
    assert [cls.states for cls in plan.classes] == [(0, 1, 2), (3,), (4, 5), (6,)]


@pytest.mark.parametrize("whole", [False, True])
@pytest.mark.parametrize("moving", [(), ("a",), ("a", "b", "c")])
@pytest.mark.parametrize("seed", range(4))
def test_command_plan_is_one_command_per_state(moving, seed, whole):
    rng = np.random.default_rng(seed)
    n = 30 if whole else 12
    behaviours = behaviours_from_table(TABLE)
    names = tuple(TABLE)
    plan = CommandPlan(names, behaviours)
    states = rng.integers(0, len(names), n)
    if seed == 3:  # some classes empty, one state alone
        states = np.where(states < 3, states, 1)
    rows = np.arange(30) if whole else rng.permutation(30)[:n]  # a group's rows among 30 robots
    pc = _percepts(rng, 30, moving)
    got = np.full((30, 2), np.nan)
    plan.write(pc, states, None if whole else rows, got)
    want = np.full((30, 2), np.nan)
    for s, name in enumerate(names):
        pick = rows[states == s]
        if len(pick):
            want[pick] = behaviours[name].command(pc, pick)
    assert _same_bits(got, want)
    assert set(pc.targets) == {"a", "b", "c"} and set(pc.target_vel) == set(moving)


def _masked_step(team: TeamController, r: np.ndarray) -> np.ndarray:
    """The table-free rule: the first enabled and released column, else stay."""
    live = team.enabled_table[team.states] & r
    fired = live.any(axis=1)
    first = live.argmax(axis=1)
    return np.where(fired, team.next_table[team.states, first], team.states)


@settings(max_examples=40, deadline=None)
@given(data=st.data(), k=st.sampled_from([1, 3, 8, 9, 12]), states=st.integers(1, 6))
def test_team_controller_table_fires_the_first_enabled_released_action(data, k, states):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    labels = [f"a{i}" for i in range(k)]
    transitions = [(s, labels[a], int(rng.integers(states)))
                   for s in range(states) for a in range(k) if rng.random() < 0.5]
    lts = lts_from_labelled("P", [f"S{s}" for s in range(states)], transitions, extra_actions=labels)
    team = TeamController(lts, 9)
    assert team._jump is not None
    team.states[:] = rng.integers(0, states, 9)
    for _ in range(5):
        r = rng.random((9, len(team.releasers))) < 0.4
        want = _masked_step(team, r)
        assert np.array_equal(team.step(r), want) and np.array_equal(team.states, want)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 30), side=st.sampled_from([1.5, 3.0, 10.0]),
       crowd=st.sampled_from([0.3, 1.0]))
def test_compiled_move_is_integrate_then_resolve_contacts(seed, n, side, crowd):
    from fsmlang.sim.world import integrate, resolve_contacts

    rng = np.random.default_rng(seed)
    arena, pos, vel = _world(rng, n, side, crowd)  # crowded ones overlap and touch the walls
    acc = rng.normal(0, 2.0, (n, 2))
    field = DenseField(n, arena, ROBOT, GAINS, compiled=True)
    pairs, _ = field(pos, vel)
    moved = field.move(pos, vel, acc, 0.1, pairs)  # from 256 pairs on, the sweeps narrow them
    want = resolve_contacts(*integrate(pos, vel, acc, 0.1, ROBOT), pairs, arena, ROBOT)
    assert _same_bits(moved[0], want[0]) and _same_bits(moved[1], want[1])


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(49, 400), crowd=st.sampled_from([0.3, 1.0]),
       spaced=st.booleans())
def test_compiled_repulsion_of_large_teams_is_total_repulsion(seed, n, crowd, spaced):
    """Large teams' cKDTree pairs through the compiled field loop: total_repulsion's force bit for
    bit (saturated terms too: most packed worlds have some; spaced ones have none), and None
    (numpy's job) when the arena has obstacles."""
    from fsmlang.sim import densejit
    from fsmlang.sim.dense import compiled_repulsion

    rng = np.random.default_rng(seed)
    arena, pos, vel = _world(rng, n, float(np.sqrt(n * 1.25)), crowd)
    if spaced:  # a jittered 0.5 m grid at up to 0.2 m/s: repulsion in force, none saturated
        side = int(np.ceil(np.sqrt(n)))
        pos = 0.5 + 0.5 * np.stack(np.divmod(np.arange(n), side), 1) + rng.uniform(-0.03, 0.03,
                                                                                  (n, 2))
        vel *= 0.4
    pairs = neighbour_pairs(pos, search_radius(ROBOT, GAINS))
    got = compiled_repulsion(pos, vel, pairs, arena, ROBOT, GAINS, densejit)
    want = total_repulsion(pos, vel, pairs, arena, ROBOT, GAINS)
    assert not spaced or not want.unavoidable.any()
    assert _same_bits(got.force, want.force.astype(float))  # world: int zeros when no term
    assert np.array_equal(got.unavoidable, want.unavoidable)
    with_obstacles = Arena(arena.x_min, arena.x_max, arena.y_min, arena.y_max, [[1.0, 1.0, 0.3]])
    assert compiled_repulsion(pos, vel, pairs, with_obstacles, ROBOT, GAINS, densejit) is None


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(49, 400), crowd=st.sampled_from([0.3, 1.0]))
def test_compiled_move_of_large_teams_is_integrate_then_resolve_contacts(seed, n, crowd):
    """Large teams' cKDTree pairs (mostly >= 256: the sweeps narrow them) through the compiled
    move: numpy's integrate then resolve_contacts, bit for bit."""
    from fsmlang.sim import densejit
    from fsmlang.sim.dense import compiled_move
    from fsmlang.sim.world import integrate, resolve_contacts

    rng = np.random.default_rng(seed)
    arena, pos, vel = _world(rng, n, float(np.sqrt(n * 1.25)), crowd)
    acc = rng.normal(0, 2.0, (n, 2))
    pairs = neighbour_pairs(pos, search_radius(ROBOT, GAINS))
    moved = compiled_move(pos, vel, acc, 0.1, pairs, arena, ROBOT, densejit)
    want = resolve_contacts(*integrate(pos, vel, acc, 0.1, ROBOT), pairs, arena, ROBOT)
    assert _same_bits(moved[0], want[0]) and _same_bits(moved[1], want[1])
    with_obstacles = Arena(arena.x_min, arena.x_max, arena.y_min, arena.y_max, [[1.0, 1.0, 0.3]])
    assert compiled_move(pos, vel, acc, 0.1, pairs, with_obstacles, ROBOT, densejit) is None


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 20), sizes=st.lists(st.integers(1, 30),
                                                                              min_size=1, max_size=3))
def test_compiled_foraging_percepts_are_argmin_min_and_the_releaser_rules(seed, n, sizes):
    from fsmlang.sim import densejit

    rng = np.random.default_rng(seed)
    pos = rng.integers(0, 4, (n, 2)).astype(float)  # a small grid: ties and zero distances
    points = tuple(rng.integers(0, 4, (m, 2)).astype(float) for m in sizes)
    status = tuple(np.where(rng.random(m) < 0.4, rng.integers(1, 3, m), 0).astype(np.int8)
                   for m in sizes)
    for s in status:  # every colour keeps a free point
        s[rng.integers(len(s))] = 0
    states = rng.integers(0, 3, n)
    not_reading = rng.random((len(sizes), 3)) < 0.3
    carrying_colour = rng.integers(-1, len(sizes), n).astype(np.int8)
    bin_x, bin_y = rng.integers(0, 4, (2, len(sizes))).astype(float)
    ok, idx, dist, visible, unseen, carrying, close, target = densejit.forage_percepts(
        pos, points, status, not_reading, states, carrying_colour, bin_x, bin_y, 1.5, 1.0, 10**6)
    assert ok
    for c in range(len(sizes)):
        free = np.flatnonzero(status[c] == 0)
        d = np.linalg.norm(pos[:, None, :] - points[c][None, free], axis=2)
        skip = not_reading[c].take(states)
        want_idx = np.where(skip, -1, free.take(d.argmin(axis=1)))
        want_dist = np.where(skip, np.inf, d.min(axis=1))
        assert np.array_equal(idx[c], want_idx) and _same_bits(dist[c], want_dist)
        seen, held = want_dist <= 1.5, carrying_colour == c
        assert np.array_equal(visible[c], seen) and np.array_equal(carrying[c], held)
        assert np.array_equal(unseen[c], ~(seen | held))
        at_bin = np.linalg.norm(pos - (bin_x[c], bin_y[c]), axis=1) <= 1.0
        assert np.array_equal(close[c], held & at_bin)
        want_target = np.where(seen[:, None], points[c][np.maximum(want_idx, 0)], pos)
        assert _same_bits(target[c], want_target)
    # not dense: a colour with no free point, or more robots x free points than the bound
    most = max(np.count_nonzero(s == 0) for s in status)
    gone = (np.ones(sizes[0], np.int8), *status[1:])
    assert not densejit.forage_percepts(pos, points, gone, not_reading, states, carrying_colour,
                                        bin_x, bin_y, 1.5, 1.0, 10**6)[0]
    assert not densejit.forage_percepts(pos, points, status, not_reading, states, carrying_colour,
                                        bin_x, bin_y, 1.5, 1.0, n * most - 1)[0]


@pytest.mark.parametrize("compiled", [False, True])
@pytest.mark.parametrize("moving", [False, True])
@pytest.mark.parametrize("seed", range(3))
def test_attraction_of_rows_is_attractive_force_of_the_gathered_rows(compiled, moving, seed,
                                                                     monkeypatch):
    from fsmlang.sim import densejit, kernels
    from fsmlang.sim.fields import attractive_force, attractive_rows

    monkeypatch.setattr(kernels, "_compiled", densejit if compiled else None)
    rng = np.random.default_rng(seed)
    pos, vel, target = (rng.integers(-2, 3, (12, 2)) * 0.5 for _ in range(3))  # zeros and ties
    target[3] = pos[3]  # a robot on its target: the zero-distance rule
    target_vel = rng.normal(0, 1, (12, 2)) if moving else None
    bins = np.broadcast_to(np.array([1.0, -2.0]), (12, 2))  # a bin: one row for every robot
    rows = rng.permutation(12)[:7]
    for aim in (target, bins):
        got = attractive_rows(pos, vel, aim, target_vel, rows, 0.5, 0.7)
        v_tar = 0.0 if target_vel is None else target_vel[rows]
        want = attractive_force(pos[rows], vel[rows], aim[rows], v_tar, 0.5, 0.7)
        assert _same_bits(got, want)


@pytest.mark.parametrize("moving", [(), ("a", "b")])
@pytest.mark.parametrize("seed", range(3))
def test_behaviours_give_the_same_bits_with_the_compiled_loops(moving, seed, monkeypatch):
    from fsmlang.sim import densejit, kernels

    rng = np.random.default_rng(seed)
    pc = _percepts(rng, 30, moving)  # desired speeds on both sides of v_max = 0.5
    pc.vel[:5] = 0.0  # still robots: 0.0 - 0.0 and -0.0 sums
    rows = rng.permutation(30)[:17]
    for name, b in behaviours_from_table(TABLE).items():
        monkeypatch.setattr(kernels, "_compiled", None)
        want = b.command(pc, rows)
        monkeypatch.setattr(kernels, "_compiled", densejit)
        assert _same_bits(b.command(pc, rows), want), name
