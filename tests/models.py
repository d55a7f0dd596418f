"""Small models built with the LTS operators (no parser), shared by the model and analysis tests."""

from __future__ import annotations

from fsmlang.model import ops
from fsmlang.model.lts import LTS, lts_from_labelled

PHIL = lts_from_labelled("PHIL", [f"P{i}" for i in range(7)], [
    (0, "sitdown", 1), (1, "right.get", 2), (2, "left.get", 3), (3, "eat", 4),
    (4, "left.put", 5), (5, "right.put", 6), (6, "arise", 0)])
FORK = lts_from_labelled("FORK", ["F0", "F1"], [(0, "get", 1), (1, "put", 0)])


def diners_components(n: int) -> list[LTS]:
    """phil[i]:PHIL and {phil[i].left, phil[(i-1+n)%n].right}::FORK, made with prefix and share."""
    comps = []
    for i in range(n):
        comps.append(ops.prefix(PHIL, f"phil.{i}"))
        comps.append(ops.share(FORK, [f"phil.{i}.left", f"phil.{(i - 1 + n) % n}.right"]))
    return comps
