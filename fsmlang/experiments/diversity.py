"""Behavioural diversity of a team: Balch's simple and hierarchic social entropy from state traces.

Balch (Autonomous Robots 8(3), 2000) measures how diverse a team is by splitting it into groups of
robots that behave alike:

* simple social entropy of a partition: ``H = -sum_i p_i log2 p_i``, p_i the fraction of robots in
  group i (0 for one group, log2 N for N singletons);
* hierarchic social entropy: ``S = integral_0^inf H(h) dh``, where at level h robots whose
  behavioural difference is at most h share a group (single-linkage clustering, so the groups are the
  connected components of the graph "difference <= h").

Behavioural difference used here: the total-variation distance between two robots' state-occupancy
distributions, i.e. half the L1 distance between the fractions of the run each robot spent in each FSM
state. Why this one: it is a metric (so single linkage on it is well defined) with values in [0, 1],
it reads as "the share of the run one robot would have to spend differently to behave like the
other", it needs no state ordering or weighting, and robots running different specs are compared over
the union of their states (a red and a blue specialist differ by the time spent on their colours).
It ignores *when* a state was occupied: two robots with the same time fractions count as identical.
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


def team_diversity(trace: Iterable[Mapping], initial_states: Sequence[str], steps: int,
                   spec_of_robot: Sequence[str]) -> dict[str, float]:
    """The diversity columns of one run: hierarchic entropy of the traces, simple entropy by spec."""
    _, occ = occupancy_from_trace(trace, initial_states, steps)
    return {"social_entropy": hierarchic_social_entropy(behavioural_differences(occ)),
            "caste_entropy": simple_social_entropy(spec_of_robot)}
