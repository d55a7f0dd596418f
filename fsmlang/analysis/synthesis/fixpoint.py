"""The fixpoints of controller synthesis, written once over any arena of state sets.

An arena holds the game's reachable non-ERROR states `all`, its start `init`, and two predecessor
operators over state sets (ERROR belongs to no set):

* `upre(X)`: states whose environment moves (uncontrollable actions and tau) all stay in X: there
  the controller keeps the play in X by disabling its own actions that leave X;
* `cpre(X)`: `upre(X)` where moreover something can happen inside X: a controllable action all of
  whose outcomes lie in X, or some environment move (the environment must move when the controller
  offers nothing);
* `epre(X)`: states with some move into X (the controller cooperating, for reachability of marks).

Sets support `|`, `&`, `minus`, and `same` (numpy boolean vectors in the explicit arena, BDDs in the
symbolic one), so both engines run these very functions and agree by construction.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol


class Arena(Protocol):
    """The operations the fixpoints need (see the module doc)."""

    all: Any
    none: Any
    init: Any

    def upre(self, x: Any) -> Any: ...
    def cpre(self, x: Any) -> Any: ...
    def epre(self, x: Any) -> Any: ...
    def minus(self, a: Any, b: Any) -> Any: ...
    def same(self, a: Any, b: Any) -> bool: ...
    def holds_at_init(self, x: Any) -> bool: ...


def safe_region(arena: Arena) -> Any:
    """νZ. upre(Z): where the controller can avoid ERROR forever (a maximally permissive supervisor)."""
    z = arena.all
    while True:
        nz = arena.upre(z) & arena.all
        if arena.same(nz, z):
            return z
        z = nz


def reach_within(arena: Arena, target: Any, within: Any) -> Any:
    """μY. (target ∩ within) ∪ (within ∩ epre(Y)): states of `within` with a path in it to `target`."""
    y = target & within
    while True:
        ny = y | (within & arena.epre(y))
        if arena.same(ny, y):
            return y
        y = ny


def nonblocking_region(arena: Arena, marked: Any) -> Any:
    """νZ. cpre(Z) ∩ reach_within(marked, Z): safe, never stuck, and a marked state always reachable."""
    z = arena.all
    while True:
        nz = arena.cpre(z) & reach_within(arena, marked, z) & arena.all
        if arena.same(nz, z):
            return z
        z = nz


@dataclass
class Rings:
    """For one liveness goal: the rings of its least fixpoint, each ring's per-assumption X sets."""

    rings: list[Any] = field(default_factory=list)          # Y^1 ⊆ Y^2 ⊆ ... (ring r: rings[r-1])
    stays: list[list[Any]] = field(default_factory=list)   # stays[r-1][i]: X of assumption i in ring r


def gr1_region(arena: Arena, assumptions: Sequence[Any], goals: Sequence[Any],
               within: Any | None = None) -> tuple[Any, list[Rings]]:
    """The winning region of GR(1) (Piterman, Pnueli and Sa'ar 2006) and each goal's rings.

    Z = νZ. ⋀_j μY. ⋁_i νX. (G_j ∩ cpre(Z)) ∪ cpre(Y) ∪ (¬A_i ∩ cpre(X)): from Z the controller
    reaches each goal G_j again and again, unless from some point on an assumption A_i never holds.
    With no assumption, A = {true} (then the ¬A_i part is empty).
    """
    base = arena.all if within is None else within
    assumptions = list(assumptions) or [arena.all]
    z = base
    while True:
        rings_of: list[Rings] = []
        z_before = z
        for g in goals:
            rings = _goal_rings(arena, assumptions, g & base, z, base)
            rings_of.append(rings)
            z = rings.rings[-1] if rings.rings else arena.none
        if arena.same(z, z_before):
            return z, rings_of


def _goal_rings(arena: Arena, assumptions: Sequence[Any], goal: Any, z: Any, base: Any) -> Rings:
    """μY. ⋁_i νX. (goal ∩ cpre(Z)) ∪ cpre(Y) ∪ (¬A_i ∩ cpre(X)), keeping every ring and X."""
    out = Rings()
    y = arena.none
    while True:
        start = ((goal & arena.cpre(z)) | arena.cpre(y)) & base
        ny = arena.none
        stays = []
        for a in assumptions:
            not_a = arena.minus(base, a)
            x = z
            while True:
                nx = start | (not_a & arena.cpre(x) & base)
                if arena.same(nx, x):
                    break
                x = nx
            stays.append(x)
            ny = ny | x
        if arena.same(ny, y):
            return out
        out.rings.append(ny)
        out.stays.append(stays)
        y = ny
