"""Behavioural diversity of a team: Balch's simple and hierarchic social entropy from state traces.

Balch (Autonomous Robots 8(3), 2000) measures how diverse a team is by splitting it into groups of
robots that behave alike:

* simple social entropy of a partition: ``H = -sum_i p_i log2 p_i``, p_i the fraction of robots in
  group i (0 for one group, log2 N for N singletons);
* hierarchic social entropy: ``S = integral_0^inf H(h) dh``, where at level h robots whose
  behavioural difference is at most h share a group (single-linkage clustering, so the groups are the
  connected components of the graph "difference <= h").

Two behavioural differences, under their own names:

* ``social_entropy`` (Balch's sense: difference of *policies*): the distance between two robots'
  controllers is the fraction of situations in which they choose different behaviours, each
  situation weighted by how often the team's robots met it in the run (sim/situations.py;
  ``social_entropy_uniform`` weighs every situation alike, ones perception never produces included).
  A situation is a current state (any state of the team's specs) and a truth value for every
  releaser of the team's specs; a controller's choice there is the state it moves to under its
  releaser policy (or stays in; a controller without that state is "elsewhere"), and with the fair
  policy a distribution over those, compared by total variation. Identical specs are at distance 0
  whatever they happened to meet; a red and a blue specialist differ wherever one would collect and
  the other not.
* ``occupancy_entropy`` (the earlier measure, a difference of *outcomes*): the total-variation
  distance between two robots' state-occupancy distributions (the fractions of the run spent in each
  state). Robots running one spec differ by what they met, so identical HOM_FOR robots score > 0.

Both are metrics in [0, 1], so single linkage on them is well defined.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping, Sequence

import numpy as np

from ..diagnostics import UsageError


def simple_social_entropy(labels: Sequence[object]) -> float:
    """Balch's simple social entropy (bits) of the partition that gives robot i the group labels[i].

    >>> simple_social_entropy(["a", "a", "b", "b"])
    1.0
    """
    if len(labels) == 0:
        return 0.0
    _, counts = np.unique(np.asarray([str(x) for x in labels]), return_counts=True)
    p = counts / counts.sum()
    return float(max(0.0, -(p * np.log2(p)).sum()))  # max: -0.0 for one group


def occupancy_from_trace(trace: Iterable[Mapping], initial_states: Sequence[str], steps: int,
                         state_names: Sequence[str] | None = None) -> tuple[tuple[str, ...], np.ndarray]:
    """Per robot, the fraction of `steps` spent in each state: (state names, (robots, states) array).

    `trace` holds the simulator's state changes ({"step": k, "robot": r, "to": s, ...}): from step k on
    robot r is in s (the behaviour of s acts in step k); before its first change a robot is in
    initial_states[r]. Rows sum to 1. Columns: `state_names` if given, else every state seen, sorted.
    """
    if steps < 1:
        raise UsageError(f"occupancy needs at least one step, got {steps}")
    n = len(initial_states)
    changes: list[list[tuple[int, str]]] = [[] for _ in range(n)]
    for entry in trace:
        r, k = int(entry["robot"]), int(entry["step"])
        if not 0 <= r < n:
            raise UsageError(f"trace names robot {r}, but the team has {n} robots")
        changes[r].append((k, str(entry["to"])))
    seen = set(initial_states) | {s for per in changes for _, s in per}
    names = tuple(sorted(seen)) if state_names is None else tuple(state_names)
    column = {s: i for i, s in enumerate(names)}
    missing = seen - set(column)
    if missing:
        raise UsageError(f"trace has states {sorted(missing)} outside the given state names")
    counts = np.zeros((n, len(names)))
    for r in range(n):
        state, since = initial_states[r], 0
        # invariant: robot r has been in `state` from step `since` up to the next change
        for k, new in sorted(changes[r], key=lambda c: c[0]):
            k = min(max(k, 0), steps)
            counts[r, column[state]] += k - since
            state, since = new, k
        counts[r, column[state]] += steps - since
    return names, counts / steps


def behavioural_differences(occupancy: np.ndarray) -> np.ndarray:
    """The (robots, robots) total-variation distances between rows of an occupancy matrix.

    >>> behavioural_differences(np.array([[1.0, 0.0], [0.5, 0.5]])).tolist()
    [[0.0, 0.5], [0.5, 0.0]]
    """
    occ = np.asarray(occupancy, dtype=float)
    if occ.ndim != 2:
        raise UsageError(f"occupancy must be a (robots, states) matrix, got shape {occ.shape}")
    return 0.5 * np.abs(occ[:, None, :] - occ[None, :, :]).sum(axis=2)


def _checked_differences(differences: np.ndarray) -> np.ndarray:
    d = np.asarray(differences, dtype=float)
    if d.ndim != 2 or d.shape[0] != d.shape[1]:
        raise UsageError(f"behavioural differences must be a square matrix, got shape {d.shape}")
    if not np.isfinite(d).all() or (d < 0).any():
        raise UsageError("behavioural differences must be finite and >= 0")
    if not np.allclose(d, d.T) or np.any(np.diag(d) != 0):
        raise UsageError("behavioural differences must be symmetric with a zero diagonal")
    return d


def entropy_profile(differences: np.ndarray) -> list[tuple[float, float, float]]:
    """H(h) as pieces (h_from, h_to, H) on which it is constant; beyond the last piece H is 0.

    Single linkage (scipy.cluster.hierarchy) gives the merge heights; between two consecutive heights
    the partition, hence H, does not change. At a merge height the merge has happened (<= h).
    """
    from scipy.cluster.hierarchy import fcluster, linkage
    from scipy.spatial.distance import squareform

    d = _checked_differences(differences)
    n = len(d)
    if n < 2:
        return []
    tree = linkage(squareform(d, checks=False), method="single")
    heights = np.unique(tree[:, 2])
    levels = [0.0] + [float(h) for h in heights if h > 0]
    pieces = []
    for lo, hi in itertools.pairwise(levels):
        groups = fcluster(tree, lo, criterion="distance")
        pieces.append((lo, hi, simple_social_entropy(groups)))
    return pieces


def hierarchic_social_entropy(differences: np.ndarray) -> float:
    """Balch's hierarchic social entropy S = integral of H(h) dh, exact over the piecewise-constant H.

    >>> round(hierarchic_social_entropy(np.array([[0, 1.0], [1.0, 0]])), 6)
    1.0
    """
    return float(sum((hi - lo) * h for lo, hi, h in entropy_profile(differences)))


MAX_EXACT_RELEASERS = 14  # up to this many releasers every truth assignment is a situation
SAMPLED_VALUATIONS = 8192  # beyond, this many assignments drawn with a fixed seed


def _valuations(k: int) -> np.ndarray:
    """(m, k) bool rows: every truth assignment of k releasers, or a fixed sample of them."""
    if k <= MAX_EXACT_RELEASERS:
        codes = np.arange(1 << k)
        return ((codes[:, None] >> np.arange(k)) & 1).astype(bool)
    return np.random.default_rng(0).random((SAMPLED_VALUATIONS, k)) < 0.5


def _choices(table, policy: str, states: Sequence[str], releasers: Sequence[str],
             where: np.ndarray, valuations: np.ndarray) -> np.ndarray:
    """(situations, outcomes) probabilities of the next state; outcomes are `states` + elsewhere.

    Situation i is state `states[where[i]]` with the releasers `valuations[i]` (columns `releasers`).
    """
    from ..controller.runtime import NOT_ENABLED

    m, n_out = len(valuations), len(states) + 1
    out = np.zeros((m, n_out))
    cols = [releasers.index(r) for r in table.releasers]
    own = {name: k for k, name in enumerate(table.state_names)}
    nxt = np.array(table.next_state, dtype=np.intp).reshape(len(table.state_names), len(cols))
    for si, s in enumerate(states):
        sel = np.flatnonzero(where == si)
        if len(sel) == 0:
            continue
        block = np.zeros((len(sel), n_out))
        if s not in own:
            block[:, -1] = 1.0  # this controller is never in s
            out[sel] = block
            continue
        row = nxt[own[s]]
        live = valuations[sel][:, cols] & (row != NOT_ENABLED)  # (m_s, k_c)
        target = np.array([states.index(table.state_names[d]) if d >= 0 else si for d in row],
                          dtype=np.intp)
        count = live.sum(axis=1)
        block[count == 0, si] = 1.0  # nothing fires: it stays
        if policy == "fair":
            weight = live / np.maximum(count, 1)[:, None]
            for j in range(len(cols)):
                np.add.at(block, (np.arange(len(sel)), np.full(len(sel), target[j])), weight[:, j])
        else:  # spec order: the first true enabled releaser in the controller's own order
            first = live.argmax(axis=1)
            fired = count > 0
            block[np.flatnonzero(fired), target[first[fired]]] = 1.0
        out[sel] = block
    return out


def _situation_rows(states: list[str], releasers: list[str], situations
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """(state index per situation, (m, k) valuations over `releasers`, weights or None = uniform).

    Uniform: every state with every truth assignment (state-major). Visited (a
    sim.situations.Situations): its rows, a releaser it does not record counted false."""
    if situations is None:
        vals = _valuations(len(releasers))
        return np.repeat(np.arange(len(states)), len(vals)), np.tile(vals, (len(states), 1)), None
    for s in situations.states:
        if s not in states:
            states.append(s)  # met but in no controller: every controller is "elsewhere"
    vals = np.zeros((len(situations.states), len(releasers)), dtype=bool)
    for j, r in enumerate(releasers):
        if r in situations.releasers:
            vals[:, j] = situations.valuations[:, situations.releasers.index(r)]
    where = np.array([states.index(s) for s in situations.states], dtype=np.intp)
    return where, vals, np.asarray(situations.weights, float)


def policy_differences(specs: Sequence, policy: str = "spec-order", situations=None) -> np.ndarray:
    """(robots, robots) fraction of situations in which two robots' controllers choose differently.

    `specs[i]` is robot i's LTS (or controller table); robots on one spec are at distance 0.
    `situations`: None weighs every (state, releaser valuation) alike; a sim.situations.Situations
    weighs each by how often the team met it (an empty one gives distance 0: nothing was met).
    """
    from ..controller.table import ControllerTable, controller_table

    distinct = list({id(x): x for x in specs}.values())
    tables = [x if isinstance(x, ControllerTable) else controller_table(x) for x in distinct]
    states: list[str] = []
    releasers: list[str] = []
    for t in tables:
        states += [s for s in t.state_names if s not in states]
        releasers += [r for r in t.releasers if r not in releasers]
    where, vals, weights = _situation_rows(states, releasers, situations)
    choice = [_choices(t, policy, states, releasers, where, vals) for t in tables]
    d = np.zeros((len(tables), len(tables)))
    total = None if weights is None else float(weights.sum())
    for i, j in itertools.combinations(range(len(tables)), 2):
        differ = 0.5 * np.abs(choice[i] - choice[j]).sum(axis=1)
        if weights is None:
            d[i, j] = d[j, i] = differ.mean()
        else:
            d[i, j] = d[j, i] = float(differ @ weights) / total if total else 0.0
    index = {id(x): k for k, x in enumerate(distinct)}
    which = np.array([index[id(x)] for x in specs], dtype=np.intp)
    return d[np.ix_(which, which)]


def team_diversity(trace: Iterable[Mapping], initial_states: Sequence[str], steps: int,
                   spec_of_robot: Sequence[str], controllers: Sequence | None = None,
                   policy: str = "spec-order", situations=None) -> dict[str, float]:
    """The diversity columns of one team's run: Balch's hierarchic entropy of the controllers
    (`controllers[i]`: robot i's LTS) over the situations the team met (`situations`, a
    sim.situations.Situations; social_entropy) and over every situation alike
    (social_entropy_uniform), the same over state occupancy, and the simple entropy by spec."""
    _, occ = occupancy_from_trace(trace, initial_states, steps)
    out = {"occupancy_entropy": hierarchic_social_entropy(behavioural_differences(occ)),
           "caste_entropy": simple_social_entropy(spec_of_robot)}
    if controllers is not None:
        uniform = hierarchic_social_entropy(policy_differences(controllers, policy))
        out["social_entropy"] = uniform if situations is None else \
            hierarchic_social_entropy(policy_differences(controllers, policy, situations))
        out["social_entropy_uniform"] = uniform
    return out
