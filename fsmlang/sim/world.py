"""2-D physics of disc robots in a walled arena: neighbour search, repulsion, integration, contacts.

State lives in numpy arrays across robots; every function here is pure (arrays in, arrays out), so a
step is reproducible from its inputs. Units: metres, seconds, m/s, m/s^2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from scipy.spatial import cKDTree

from .fields import neighbour_radius, repulsive_force

DENSE_MAX_ROBOTS = 48  # below this many robots all pairs are tested directly; above, cKDTree pays
CONTACT_PASSES = 6  # overlap-resolution sweeps per step; each removes most of the remaining overlap
CONTACT_TOL = 1e-9  # [m] overlap below which a contact counts as resolved
CONTACT_SLACK = 0.05  # [m] contact sweeps test only pairs within 2R + this (re-found after robots
#                      have drifted half of it), instead of every pair of the repulsion search
_FILTER_REL = 1e-9  # relative margin of the pair pre-filters, far above float rounding (~1e-16)
FILTER_MIN_PAIRS = 256  # fewer pairs than this skip the pre-filters (they would cost more than save)


@dataclass(frozen=True)
class RobotSpec:
    """Every robot is the same disc: radius [m], top speed [m/s], top acceleration [m/s^2]."""

    radius: float = 0.15
    v_max: float = 0.5
    a_max: float = 1.0

    def __post_init__(self) -> None:
        for name in ("radius", "v_max", "a_max"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"RobotSpec.{name} must be a positive finite number, got {value!r}")


@dataclass(frozen=True)
class Arena:
    """Axis-aligned walled rectangle [x_min, x_max] x [y_min, y_max] with static disc obstacles."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float
    obstacles: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))  # rows (x, y, radius)

    def __post_init__(self) -> None:
        if not (self.x_max > self.x_min and self.y_max > self.y_min):
            raise ValueError("Arena: x_max > x_min and y_max > y_min are required")
        obs = np.asarray(self.obstacles, float).reshape(-1, 3)
        object.__setattr__(self, "obstacles", obs)

    @property
    def size(self) -> tuple[float, float]:
        """(width, height) [m]."""
        return self.x_max - self.x_min, self.y_max - self.y_min


@dataclass(frozen=True)
class RepulsionGains:
    """Ge & Cui repulsion parameters shared by robots, walls and obstacles."""

    eta: float = 0.02  # [m^2/s^2] gain η (force ~ η / distance^2)
    rho_0: float = 0.5  # [m] influence distance ρ_0


class Pairs(NamedTuple):
    """Candidate robot pairs (i < j) from one neighbour search."""

    i: np.ndarray
    j: np.ndarray


def search_radius(robot: RobotSpec, gains: RepulsionGains) -> float:
    """Centre-to-centre radius the pair search needs: 2R + ρ_0 + (2 v_max)² / (2 a_max)."""
    return 2.0 * robot.radius + neighbour_radius(gains.rho_0, 2.0 * robot.v_max, robot.a_max)


@lru_cache(maxsize=64)
def _all_pairs(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Every pair i < j of n robots (cached: the dense search reuses it each step)."""
    i, j = np.triu_indices(n, 1)
    i.flags.writeable = False
    j.flags.writeable = False
    return i, j


def neighbour_pairs(pos: np.ndarray, radius: float) -> Pairs:
    """All robot pairs whose centres are within `radius`; dense for few robots, cKDTree otherwise."""
    n = len(pos)
    if n < 2:
        empty = np.zeros(0, dtype=np.intp)
        return Pairs(empty, empty)
    if n <= DENSE_MAX_ROBOTS:
        i, j = _all_pairs(n)
        d = pos.take(j, axis=0) - pos.take(i, axis=0)
        keep = np.einsum("ij,ij->i", d, d) <= radius * radius
        return Pairs(i[keep], j[keep])
    ij = cKDTree(pos).query_pairs(radius, output_type="ndarray")
    return Pairs(ij[:, 0].astype(np.intp), ij[:, 1].astype(np.intp))


def _columns(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The x and y columns of an (n, 2) array as two contiguous 1-D arrays (fast to gather)."""
    t = np.ascontiguousarray(a.T)
    return t[0], t[1]


def _slots(rows: np.ndarray) -> np.ndarray:
    """Flat (x, y) slots 2r, 2r + 1 of each robot r in `rows`: np.bincount over them with the
    raveled (k, 2) weights sums each column in the order np.bincount(rows, w[:, c]) does."""
    out = np.empty(2 * len(rows), dtype=np.intp)
    x = out[0::2]
    np.multiply(rows, 2, out=x)
    np.add(x, 1, out=out[1::2])
    return out


def _pair_distances(pos: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Centre distances |pos[j] - pos[i]| of pairs, from 1-D column gathers (a pre-filter: may differ
    from the einsum distances of the field code by float rounding)."""
    x, y = _columns(pos)
    dx = x.take(j)
    dx -= x.take(i)
    dy = y.take(j)
    dy -= y.take(i)
    dx *= dx
    dy *= dy
    dx += dy
    return np.sqrt(dx, out=dx)


def pairs_in_field(pos: np.ndarray, vel: np.ndarray, pairs: Pairs, robot: RobotSpec,
                   gains: RepulsionGains) -> Pairs:
    """The pairs whose Ge & Cui repulsion can be non-zero (or saturated) now: approaching, and with
    ρ_s − ρ_m < ρ_0 possible; a superset by a margin, so leaving the others out changes no force.

    Excluded pairs satisfy either (v_i − v_j)·(p_j − p_i) < 0 by a margin (receding: v_RO < 0), or
    ρ_s >= ρ_0 + |v_i − v_j|² / (2 a_max) by a margin (ρ_m <= that bound, so ρ_s − ρ_m >= ρ_0).
    """
    i, j = pairs
    if len(i) == 0:
        return Pairs(i, j)
    x, y = _columns(pos)
    vx, vy = _columns(vel)
    dx = x.take(j)
    dx -= x.take(i)
    dy = y.take(j)
    dy -= y.take(i)
    ux = vx.take(i)
    ux -= vx.take(j)
    uy = vy.take(i)
    uy -= vy.take(j)
    dot = ux * dx
    dot += uy * dy  # (v_i - v_j)·(p_j - p_i)
    dx *= dx
    dy *= dy
    d2 = dx
    d2 += dy  # |p_j - p_i|²
    ux *= ux
    uy *= uy
    s2 = ux
    s2 += uy  # |v_i - v_j|²
    # |u||d| <= (s2 + d2) / 2, so this margin dwarfs the rounding of v_RO = u·d/|d|
    keep = dot > -_FILTER_REL * (s2 + d2)
    reach = s2
    reach *= (1.0 + _FILTER_REL) / (2.0 * robot.a_max)
    reach += 2.0 * robot.radius + gains.rho_0 + _FILTER_REL  # >= 2R + ρ_0 + ρ_m, by the margin
    reach *= reach
    keep &= d2 < reach
    sel = np.flatnonzero(keep)
    return Pairs(i.take(sel), j.take(sel))


def _wall_contacts(pos: np.ndarray, arena: Arena, radius: float, reach: float):
    """Nearest wall points within `reach` of each robot surface: (robot index, point, surface gap)."""
    gaps = np.empty((len(pos), 4))
    gaps[:, 0] = pos[:, 0] - arena.x_min
    gaps[:, 1] = arena.x_max - pos[:, 0]
    gaps[:, 2] = pos[:, 1] - arena.y_min
    gaps[:, 3] = arena.y_max - pos[:, 1]
    gaps -= radius
    rows, walls = np.nonzero(gaps < reach)
    points = pos[rows]
    wall_xy = np.array([arena.x_min, arena.x_max, arena.y_min, arena.y_max])[walls]
    axis = walls // 2  # walls 0, 1 fix x; walls 2, 3 fix y
    points[np.arange(len(rows)), axis] = wall_xy
    return rows, points, gaps[rows, walls]


def _obstacle_contacts(pos: np.ndarray, obstacles: np.ndarray, radius: float, reach: float):
    """Obstacle centres within `reach` of each robot surface: (robot index, centre, surface gap)."""
    if len(obstacles) == 0:
        return np.zeros(0, np.intp), np.zeros((0, 2)), np.zeros(0)
    d = np.linalg.norm(pos[:, None, :] - obstacles[None, :, :2], axis=2)
    gaps = d - radius - obstacles[None, :, 2]
    rows, cols = np.nonzero(gaps < reach)
    return rows, obstacles[cols, :2], gaps[rows, cols]


class RepulsionResult(NamedTuple):
    """Total Ge & Cui repulsion on each robot and how many of its terms were 'unavoidable'."""

    force: np.ndarray  # (n, 2) [m/s^2]
    unavoidable: np.ndarray  # (n,) int: pairs/walls/obstacles in the saturated case this step


def total_repulsion(pos: np.ndarray, vel: np.ndarray, pairs: Pairs, arena: Arena,
                    robot: RobotSpec, gains: RepulsionGains) -> RepulsionResult:
    """Ge & Cui repulsion from other robots, walls and obstacles, summed per robot.

    Robot pairs are computed once: with equal η and a_max the pair force is antisymmetric. A robot with
    any unavoidable term gets full braking, a_max away from the sum of those directions.
    """
    n = len(pos)
    reach = neighbour_radius(gains.rho_0, 2.0 * robot.v_max, robot.a_max)
    # Pairs out of the field add exact zeros to the sums, so dropping them changes no bit of the result.
    i, j = pairs
    if len(i) >= FILTER_MIN_PAIRS:
        i, j = pairs_in_field(pos, vel, pairs, robot, gains)
    wr, wp, wg = _wall_contacts(pos, arena, robot.radius, reach)
    orow, op, og = _obstacle_contacts(pos, arena.obstacles, robot.radius, reach)
    p_j = pos.take(j, axis=0)
    d_ij = p_j - pos.take(i, axis=0)
    rho_pair = np.sqrt(np.einsum("ij,ij->i", d_ij, d_ij)) - 2.0 * robot.radius
    # One field evaluation for all terms: robot pairs (from i's side), then walls, then obstacles.
    rows = np.concatenate([i, wr, orow])
    static = len(wr) + len(orow)
    rep = repulsive_force(pos.take(rows, axis=0), vel.take(rows, axis=0),
                          np.concatenate([p_j, wp, op]),
                          np.concatenate([vel.take(j, axis=0), np.zeros((static, 2))]),
                          np.concatenate([rho_pair, wg, og]), gains.eta, gains.rho_0, robot.a_max)
    k = len(i)
    idx = np.concatenate([rows, j])
    f = np.concatenate([rep.force, -rep.force[:k]])  # the pair force is antisymmetric
    hit = np.concatenate([rep.unavoidable, rep.unavoidable[:k]])
    force = np.bincount(_slots(idx), f.ravel(), 2 * n).reshape(n, 2)
    hits = np.flatnonzero(hit)
    unavoidable = np.bincount(idx.take(hits), minlength=n)
    if len(hits):
        braking = np.bincount(_slots(idx.take(hits)), f.take(hits, axis=0).ravel(),
                              2 * n).reshape(n, 2)
        sat = unavoidable > 0
        b = braking[sat]
        norms = np.sqrt(np.einsum("ij,ij->i", b, b))[:, None]
        force[sat] = np.where(norms > 1e-12, b / np.maximum(norms, 1e-12), 0.0) * robot.a_max
    return RepulsionResult(force, unavoidable)


def sq_norms(x: np.ndarray) -> np.ndarray:
    """Squared Euclidean norms of the rows of an (..., 2) array: x0² + x1², the bits of
    add.reduce(x * x, axis=-1) and of einsum (squares are never -0.0), column by column."""
    a, b = x[..., 0], x[..., 1]
    out = a * a
    out += b * b
    return out


def row_norms(x: np.ndarray) -> np.ndarray:
    """Euclidean norms along the last axis, the bits of np.linalg.norm(x, axis=-1) on a float
    array (sqrt of add.reduce of the squares), without its argument handling."""
    if x.ndim == 2 and x.shape[1] == 2:  # column by column: x0² + x1², what the reduce sums
        out = sq_norms(x)
        return np.sqrt(out, out=out)
    return np.sqrt(np.add.reduce(x * x, axis=-1))


def clip_norm(x: np.ndarray, limit: float) -> np.ndarray:
    """Rows of `x` scaled down to norm <= limit (direction kept); `x` itself when no row is over
    (scaling by 1.0 changes no bit)."""
    n = np.sqrt(sq_norms(x))
    over = n > limit
    if not np.count_nonzero(over):
        return x
    scale = np.where(over, limit / np.maximum(n, 1e-300), 1.0)
    return x * scale[:, None]


def integrate(pos: np.ndarray, vel: np.ndarray, acc: np.ndarray, dt: float,
              robot: RobotSpec) -> tuple[np.ndarray, np.ndarray]:
    """Semi-implicit Euler with |a| <= a_max and |v| <= v_max; returns new (pos, vel)."""
    acc = clip_norm(acc, robot.a_max)  # callers zero non-finite commands (and count them)
    vel = clip_norm(vel + acc * dt, robot.v_max)
    return pos + vel * dt, vel


def integrate_unicycle(pos: np.ndarray, vel: np.ndarray, facing: np.ndarray, acc: np.ndarray,
                       dt: float, robot: RobotSpec, turn_rate: float
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Differential-drive (unicycle) step: the wanted velocity v + a dt (|a| <= a_max) turns the
    unit facing vector by at most turn_rate dt toward it, and the robot moves along its facing only,
    at the wanted velocity's component on it (reversing allowed), |speed| <= v_max.
    Returns new (pos, vel, facing); a robot with no wish keeps its facing. Angles are compared and
    turned through dot and cross products (IEEE +, *, /, sqrt: the same bits on every CPU, unlike
    numpy's SIMD-dispatched arctan2, sin and cos)."""
    acc = clip_norm(acc, robot.a_max)
    want = vel + acc * dt
    wx, wy, fx, fy = want[:, 0], want[:, 1], facing[:, 0], facing[:, 1]
    speed_wanted = np.sqrt(wx * wx + wy * wy)
    # turn toward the wanted direction, or toward its opposite when reversing is the shorter turn
    back = fx * wx + fy * wy < 0.0
    sign = np.where(back, -1.0, 1.0)
    tx, ty = sign * wx, sign * wy  # the target direction, within 90 degrees of the facing
    wish = speed_wanted > 1e-9
    norm = np.where(wish, speed_wanted, 1.0)
    tx, ty = tx / norm, ty / norm
    cos_max, sin_max = math.cos(turn_rate * dt), math.sin(turn_rate * dt)
    reached = fx * tx + fy * ty >= cos_max  # the target lies within one step's turn
    turn = np.where(fx * ty - fy * tx >= 0.0, sin_max, -sin_max)  # counter-clockwise when positive
    rx, ry = fx * cos_max - fy * turn, fx * turn + fy * cos_max
    nx = np.where(wish, np.where(reached, tx, rx), fx)
    ny = np.where(wish, np.where(reached, ty, ry), fy)
    length = np.sqrt(nx * nx + ny * ny)  # a rotation drifts the unit length by rounding
    h = np.stack([nx / length, ny / length], 1)
    speed = np.clip(wx * h[:, 0] + wy * h[:, 1], -robot.v_max, robot.v_max)
    vel = speed[:, None] * h
    return pos + vel * dt, vel, h


def in_view(facing: np.ndarray, offsets: np.ndarray, fov: float) -> np.ndarray:
    """Whether each offset (k, 2) lies within +-fov/2 degrees of its unit facing vector ((k, 2) or
    (2,)): cos(angle) >= cos(fov/2) as a dot product, with IEEE +, *, sqrt only, so every CPU decides
    alike (an arctan2 differs in its last bit between numpy's SIMD kernels). An offset of zero is seen."""
    dx, dy = offsets[:, 0], offsets[:, 1]
    along = facing[..., 0] * dx + facing[..., 1] * dy
    return along >= math.cos(math.radians(fov / 2.0)) * np.sqrt(dx * dx + dy * dy)


def facing_of(vel: np.ndarray, facing: np.ndarray) -> np.ndarray:
    """Unit facing vectors of holonomic robots: their velocity's direction, or `facing` when still."""
    vx, vy = vel[:, 0], vel[:, 1]
    speed2 = vx * vx + vy * vy
    moving = speed2 > 1e-12
    if not np.count_nonzero(moving):
        return facing
    out = facing.copy()
    out[moving] = vel[moving] / np.sqrt(speed2[moving])[:, None]
    return out


@lru_cache(maxsize=16)
def _wall_bounds(n: int, x_lo: float, y_lo: float, x_hi: float, y_hi: float
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Wall bounds of robot centres as full read-only (n, 2) arrays (broadcasting a (2,) row costs
    numpy a short loop per robot); cached, as a run asks for the same ones every step."""
    lo = np.empty((n, 2))
    lo[:] = (x_lo, y_lo)
    hi = np.empty((n, 2))
    hi[:] = (x_hi, y_hi)
    lo.flags.writeable = False
    hi.flags.writeable = False
    return lo, hi


def resolve_contacts(pos: np.ndarray, vel: np.ndarray, pairs: Pairs, arena: Arena,
                     robot: RobotSpec) -> tuple[np.ndarray, np.ndarray]:
    """Push overlapping robots apart, out of obstacles and inside the walls; cancel closing speeds.

    `pairs` must contain every pair that can touch now (the pre-move search radius covers the move).
    Invariant on return: robots lie inside the walls; overlaps are below CONTACT_TOL after the sweeps
    converge (crowds may need all CONTACT_PASSES sweeps). From FILTER_MIN_PAIRS pairs on, the sweeps
    test only `close`, the pairs within 2R + CONTACT_SLACK when found; no other pair can touch while
    every robot has drifted less than half the slack since, and beyond that `close` is found again
    (same pairs touch, same order).
    """
    pos = pos.copy()
    vel = vel.copy()
    r = robot.radius
    n = len(pos)
    all_i, all_j = pairs
    obstacles = arena.obstacles
    lo, hi = _wall_bounds(n, arena.x_min + r, arena.y_min + r, arena.x_max - r, arena.y_max - r)
    anchor = None  # positions when `close` was found
    within = 2.0 * r + CONTACT_SLACK
    narrow = len(all_i) >= FILTER_MIN_PAIRS  # else every pair is swept
    i, j = all_i, all_j
    for _ in range(CONTACT_PASSES):
        moved = False
        if narrow:
            if anchor is not None:
                away = pos - anchor
                drift = float(np.sqrt(np.max(np.einsum("ij,ij->i", away, away))))
            if anchor is None or 2.0 * drift * (1.0 + _FILTER_REL) >= CONTACT_SLACK - _FILTER_REL:
                close = np.flatnonzero(_pair_distances(pos, all_i, all_j) < within + _FILTER_REL)
                i, j = all_i.take(close), all_j.take(close)
                anchor = pos.copy()
        if len(i):
            d = pos.take(j, axis=0) - pos.take(i, axis=0)
            dist = np.sqrt(np.add.reduce(d * d, axis=1))
            over = 2.0 * r - dist
            touch = (over > CONTACT_TOL).nonzero()[0]
            if len(touch):
                moved = True
                ti, tj, dist_t, ov = i.take(touch), j.take(touch), dist.take(touch), over.take(touch)
                dd = d.take(touch, axis=0)
                if dist_t.min() > 1e-12:  # no coincident centres: the division alone
                    normal = dd / dist_t[:, None]
                else:
                    normal = np.where(dist_t[:, None] > 1e-12,
                                      dd / np.maximum(dist_t, 1e-12)[:, None], np.array([1.0, 0.0]))
                push = (0.5 * ov[:, None] * normal).ravel()
                si, sj = _slots(ti), _slots(tj)
                pos += (np.bincount(sj, push, 2 * n) - np.bincount(si, push, 2 * n)).reshape(n, 2)
                closing = np.einsum("ij,ij->i", vel.take(ti, axis=0) - vel.take(tj, axis=0),
                                    normal)
                dv = (np.where(closing > 0, 0.5 * closing, 0.0)[:, None] * normal).ravel()
                vel -= (np.bincount(si, dv, 2 * n) - np.bincount(sj, dv, 2 * n)).reshape(n, 2)
        if len(obstacles):
            d = pos[:, None, :] - obstacles[None, :, :2]
            dist = np.linalg.norm(d, axis=2)
            over = r + obstacles[None, :, 2] - dist
            rows, cols = np.nonzero(over > CONTACT_TOL)
            if len(rows):
                moved = True
                normal = d[rows, cols] / np.maximum(dist[rows, cols], 1e-12)[:, None]
                np.add.at(pos, rows, over[rows, cols][:, None] * normal)
                into = np.einsum("ij,ij->i", vel[rows], normal)
                np.add.at(vel, rows, -np.minimum(into, 0.0)[:, None] * normal)
        clamped = np.minimum(np.maximum(pos, lo), hi)  # np.clip's result, without its overhead
        hit = clamped != pos
        if hit.any():
            vel = np.where(hit, 0.0, vel)
            pos = clamped
        if not moved:
            break
    return pos, vel


def wander_directions(direction: np.ndarray, timer: np.ndarray, rng: np.random.Generator,
                      dt: float, persistence: float) -> tuple[np.ndarray, np.ndarray]:
    """Noise schema state: each robot keeps a random unit heading for `persistence` seconds [s]."""
    timer = timer - dt
    renew = timer <= 0.0
    k = np.count_nonzero(renew)
    if k:
        angle = rng.uniform(0.0, 2.0 * np.pi, k)
        direction = direction.copy()
        direction[renew] = np.stack([np.cos(angle), np.sin(angle)], 1)
        timer = timer.copy()
        timer[renew] = persistence
    return direction, timer


def probe_repulsion(points: np.ndarray, vel: np.ndarray, others: np.ndarray,
                    others_vel: np.ndarray, arena: Arena, robot: RobotSpec,
                    gains: RepulsionGains) -> np.ndarray:
    """Ge & Cui repulsion a robot moving at `vel` would feel at each of `points` (k, 2) from robots at
    `others`, the walls and the obstacles; for force maps such as the paper's Fig. 4."""
    k = len(points)
    vel = np.broadcast_to(np.asarray(vel, float), (k, 2))
    reach = neighbour_radius(gains.rho_0, 2.0 * robot.v_max, robot.a_max)
    force = np.zeros((k, 2))
    if len(others):
        rows, cols = np.nonzero(np.ones((k, len(others)), bool))
        gap = np.linalg.norm(points[rows] - others[cols], axis=1) - 2.0 * robot.radius
        rep = repulsive_force(points[rows], vel[rows], others[cols], others_vel[cols], gap,
                              gains.eta, gains.rho_0, robot.a_max)
        np.add.at(force, rows, rep.force)
    for rows, pts, gap in (_wall_contacts(points, arena, robot.radius, reach),
                           _obstacle_contacts(points, arena.obstacles, robot.radius, reach)):
        rep = repulsive_force(points[rows], vel[rows], pts, 0.0, gap, gains.eta, gains.rho_0,
                              robot.a_max)
        np.add.at(force, rows, rep.force)
    return force
