"""Small teams: the neighbour search and the Ge & Cui repulsion over every robot pair and wall at once.

At a few dozen robots a step's cost is the number of numpy calls, not their size, so this evaluates
the field on every pair (i < j) and on all four walls of every robot, with index arrays built once;
terms out of reach get an infinite surface distance, which makes them exact zeros. The forces are
those of world.neighbour_pairs + world.total_repulsion bit for bit: the same terms are non-zero and
every robot's sum adds them in the same order (a zero term leaves a sum's bits unchanged).
"""

from __future__ import annotations

import numpy as np

from .fields import _EPS, neighbour_radius, repulsive_force
from .kernels import compiled_kernels, kernel_for
from .world import (
    _FILTER_REL,
    CONTACT_PASSES,
    CONTACT_SLACK,
    CONTACT_TOL,
    FILTER_MIN_PAIRS,
    Arena,
    Pairs,
    RepulsionGains,
    RepulsionResult,
    RobotSpec,
    _slots,
    search_radius,
)


def compiled_move(pos: np.ndarray, vel: np.ndarray, acc: np.ndarray, dt: float, pairs: Pairs,
                  arena: Arena, robot: RobotSpec, kernel=None) -> tuple[np.ndarray, np.ndarray] | None:
    """world.integrate then world.resolve_contacts by the compiled loop `kernel` (the loaded one
    by default), same bits; None without a kernel or with obstacles (numpy's job then)."""
    kernel = compiled_kernels() if kernel is None else kernel
    if kernel is None or len(arena.obstacles):
        return None
    a = arena
    return kernel.move(np.ascontiguousarray(pos, dtype=np.float64),
                       np.ascontiguousarray(vel, dtype=np.float64),
                       np.ascontiguousarray(acc, dtype=np.float64), dt, robot.a_max, robot.v_max,
                       robot.radius, pairs.i, pairs.j, a.x_min, a.x_max, a.y_min, a.y_max,
                       CONTACT_PASSES, CONTACT_TOL, len(pairs.i) >= FILTER_MIN_PAIRS,
                       2.0 * robot.radius + CONTACT_SLACK, CONTACT_SLACK, _FILTER_REL)


def compiled_repulsion(pos: np.ndarray, vel: np.ndarray, pairs: Pairs, arena: Arena,
                       robot: RobotSpec, gains: RepulsionGains, kernel=None) -> RepulsionResult | None:
    """world.total_repulsion by the compiled field loop `kernel` (the loaded one by default), same
    bits; None without a kernel or with obstacles (numpy's job then)."""
    kernel = compiled_kernels() if kernel is None else kernel
    if kernel is None or len(arena.obstacles):
        return None
    a = arena
    # an infinite search radius keeps every given pair in reach, as total_repulsion takes them
    force, unavoidable, _, _ = kernel.dense_field(
        np.ascontiguousarray(pos, dtype=np.float64), np.ascontiguousarray(vel, np.float64),
        pairs.i, pairs.j, a.x_min, a.x_max, a.y_min, a.y_max, robot.radius, np.inf,
        neighbour_radius(gains.rho_0, 2.0 * robot.v_max, robot.a_max), gains.eta, gains.rho_0,
        robot.a_max, _EPS, _FILTER_REL)
    return RepulsionResult(force, unavoidable)


class DenseField:
    """Pairs within the search radius and total repulsion for `n` robots in an arena without
    obstacles (world.total_repulsion handles obstacles)."""

    def __init__(self, n: int, arena: Arena, robot: RobotSpec, gains: RepulsionGains,
                 compiled: bool | None = None) -> None:
        self.n, self.arena, self.robot, self.gains = n, arena, robot, gains
        self.compiled = compiled  # the compiled loop: always, never, or (None) once earned
        i, j = np.triu_indices(n, 1)
        self.i, self.j = i.astype(np.intp), j.astype(np.intp)
        k = self.k = len(i)
        robots = np.repeat(np.arange(n), 4)  # wall terms robot by robot, walls 0..3 (x_min, x_max,
        walls = np.tile(np.arange(4), n)  # y_min, y_max): the order world._wall_contacts finds them
        axis = walls // 2  # walls 0, 1 fix x; walls 2, 3 fix y
        self.rows = np.concatenate([self.i, robots])  # the robot each term pushes
        # the other point of each term, as flat indices into [pos.ravel(), x_min, x_max, y_min, y_max]
        other = np.empty((k + 4 * n, 2), dtype=np.intp)
        other[:k, 0], other[:k, 1] = 2 * self.j, 2 * self.j + 1
        wall_pts = np.stack([2 * robots, 2 * robots + 1], 1)
        wall_pts[np.arange(4 * n), axis] = 2 * n + walls
        other[k:] = wall_pts
        self.other = other.ravel()
        # its velocity, as flat indices into [vel.ravel(), 0]: walls stand still
        other_vel = np.full((k + 4 * n, 2), 2 * n, dtype=np.intp)
        other_vel[:k] = other[:k]
        self.other_vel = other_vel.ravel()
        self.wall_xy = np.array([arena.x_min, arena.x_max, arena.y_min, arena.y_max])
        # surface gap to wall w: coordinate * sign + offset - R (x - x_min or x_max - x, exactly)
        self.wall_coord = 2 * robots + axis
        self.sign = np.array([1.0, -1.0, 1.0, -1.0])[walls]
        self.offset = np.array([-arena.x_min, arena.x_max, -arena.y_min, arena.y_max])[walls]
        self.idx = np.concatenate([self.rows, self.j])  # pair forces act on i, and reversed on j
        self.slots = _slots(self.idx)
        r = search_radius(robot, gains)
        self.radius2 = r * r  # as world.neighbour_pairs squares it
        self.reach = neighbour_radius(gains.rho_0, 2.0 * robot.v_max, robot.a_max)
        self.zero_vel = np.zeros(1)
        self.self_x, self.self_y = 2 * self.rows, 2 * self.rows + 1  # flat x, y of each term's robot
        self.other_x, self.other_y = self.other[0::2].copy(), self.other[1::2].copy()
        self.other_vx, self.other_vy = self.other_vel[0::2].copy(), self.other_vel[1::2].copy()

    def fits(self, n: int, arena: Arena) -> bool:
        """Whether this field was built for `n` robots in this very arena."""
        return n == self.n and arena is self.arena

    def __call__(self, pos: np.ndarray, vel: np.ndarray) -> tuple[Pairs, RepulsionResult]:
        """(pairs within the search radius, total repulsion) at these positions and velocities.

        Column by column (1-D arrays cost numpy less than (k, 2) ones), with fields.repulsive_force's
        arithmetic element for element; the force is then evaluated only on the terms in force (the
        others are exact zeros, which leave every sum's bits unchanged). Without the compiled loop,
        a step with a saturated ('unavoidable') term goes through _all_terms, the plain evaluation."""
        n, k, robot, g = self.n, self.k, self.robot, self.gains
        kernel = kernel_for(self.compiled)
        if kernel is not None:
            a = self.arena
            force, unavoidable, i, j = kernel.dense_field(
                np.ascontiguousarray(pos, dtype=np.float64), np.ascontiguousarray(vel, np.float64),
                self.i, self.j, a.x_min, a.x_max, a.y_min, a.y_max, robot.radius, self.radius2,
                self.reach, g.eta, g.rho_0, robot.a_max, _EPS, _FILTER_REL)
            return Pairs(i, j), RepulsionResult(force, unavoidable)
        flat = pos.ravel()
        ext = np.concatenate([flat, self.wall_xy])
        px, py = flat.take(self.self_x), flat.take(self.self_y)
        dx = ext.take(self.other_x)
        dx -= px
        dy = ext.take(self.other_y)
        dy -= py  # p_obs - p (0 across a wall's normal)
        sq = dx * dx
        sq += dy * dy  # the bits of add.reduce(d * d) and einsum: squares are never -0.0
        keep = sq[:k] <= self.radius2
        kept = keep.nonzero()[0]
        pairs = Pairs(self.i.take(kept), self.j.take(kept))
        norm = np.sqrt(sq)
        # terms in reach: pairs from the search, walls within `reach` (world's terms); the others
        # are left out of the field below, as an infinite surface distance would leave them
        in_reach = np.empty(k + 4 * n, dtype=bool)
        in_reach[:k] = keep
        rho = np.empty(k + 4 * n)
        np.subtract(norm[:k], 2.0 * robot.radius, out=rho[:k])
        gap = rho[k:]
        flat.take(self.wall_coord, out=gap)
        gap *= self.sign
        gap += self.offset
        gap -= robot.radius
        np.less(gap, self.reach, out=in_reach[k:])
        # n_RO = d / |d| (0 for |d| <= eps), as fields._unit_and_norm divides
        if np.count_nonzero(norm <= _EPS):
            inv = (norm > _EPS) / np.maximum(norm, _EPS)
        else:
            inv = 1.0 / norm
        nx, ny = dx * inv, dy * inv
        vflat = vel.ravel()
        ext_v = np.concatenate([vflat, self.zero_vel])
        rx = vflat.take(self.self_x)
        rx -= ext_v.take(self.other_vx)
        ry = vflat.take(self.self_y)
        ry -= ext_v.take(self.other_vy)  # v - v_obs
        v_ro = rx * nx
        v_ro += ry * ny
        v_ro += 0.0  # einsum's sum starts from +0.0: (-0.0) + (-0.0) comes out +0.0
        rho_m = np.maximum(v_ro, 0.0)
        rho_m *= rho_m
        rho_m /= 2.0 * robot.a_max  # fields.stopping_distance
        gap = rho - rho_m
        approaching = v_ro > 0.0
        approaching &= in_reach
        if np.count_nonzero(approaching & (gap <= 0.0)):
            return self._all_terms(pos, vel)
        active = approaching & (gap > 0.0)
        active &= gap < g.rho_0
        sel = active.nonzero()[0]
        if len(sel) == 0:
            return pairs, RepulsionResult(np.zeros((n, 2)), np.zeros(n, dtype=np.intp))
        gs, vs, rs = gap.take(sel), v_ro.take(sel), rho.take(sel)
        nxs, nys = nx.take(sel), ny.take(sel)
        gs *= gs  # safe_gap**2 on active terms: the gap itself
        k1 = -g.eta / gs * (1.0 + vs / robot.a_max)
        k2 = g.eta * vs / (rs * robot.a_max * gs)
        fx = k1 * nxs
        fx += k2 * (rx.take(sel) - vs * nxs)
        fy = k1 * nys
        fy += k2 * (ry.take(sel) - vs * nys)
        m = np.count_nonzero(active[:k])  # the first m terms of sel are pairs: they push j back
        idx = np.concatenate([self.rows.take(sel), self.j.take(sel[:m])])
        force = np.empty((n, 2))
        force[:, 0] = np.bincount(idx, np.concatenate([fx, -fx[:m]]), n)
        force[:, 1] = np.bincount(idx, np.concatenate([fy, -fy[:m]]), n)
        return pairs, RepulsionResult(force, np.zeros(n, dtype=np.intp))

    def move(self, pos: np.ndarray, vel: np.ndarray, acc: np.ndarray, dt: float,
             pairs: Pairs) -> tuple[np.ndarray, np.ndarray] | None:
        """world.integrate then world.resolve_contacts in compiled code (same bits), or None when
        the compiled loop is not loaded."""
        return compiled_move(pos, vel, acc, dt, pairs, self.arena, self.robot,
                             kernel_for(self.compiled))

    def _all_terms(self, pos: np.ndarray, vel: np.ndarray) -> tuple[Pairs, RepulsionResult]:
        """__call__'s result from fields.repulsive_force on every term (and its saturation rule)."""
        n, k, robot = self.n, self.k, self.robot
        flat = pos.ravel()
        p_self = pos.take(self.rows, axis=0)
        p_other = np.concatenate([flat, self.wall_xy]).take(self.other).reshape(-1, 2)
        d = p_other[:k] - p_self[:k]
        d2 = np.add.reduce(d * d, axis=1)  # einsum's bits: squares are never -0.0
        keep = d2 <= self.radius2
        pairs = Pairs(self.i[keep], self.j[keep])
        rho = np.empty(k + 4 * n)
        near = rho[:k]
        np.sqrt(d2, out=near)
        near -= 2.0 * robot.radius
        np.copyto(near, np.inf, where=~keep)  # out of the search: no term (world's pairs lack it)
        gap = flat.take(self.wall_coord)
        gap *= self.sign
        gap += self.offset
        gap -= robot.radius
        np.copyto(rho[k:], np.where(gap < self.reach, gap, np.inf))
        v_other = np.concatenate([vel.ravel(), self.zero_vel]).take(self.other_vel).reshape(-1, 2)
        g = self.gains
        rep = repulsive_force(p_self, vel.take(self.rows, axis=0), p_other, v_other, rho, g.eta,
                              g.rho_0, robot.a_max)
        f = np.concatenate([rep.force, -rep.force[:k]])  # the pair force is antisymmetric
        force = np.bincount(self.slots, f.ravel(), 2 * n).reshape(n, 2)
        if not rep.unavoidable.any():
            return pairs, RepulsionResult(force, np.zeros(n, dtype=np.intp))
        hit = np.concatenate([rep.unavoidable, rep.unavoidable[:k]])
        hits = np.flatnonzero(hit)
        idx = self.idx.take(hits)
        unavoidable = np.bincount(idx, minlength=n)
        braking = np.bincount(_slots(idx), f.take(hits, axis=0).ravel(), 2 * n).reshape(n, 2)
        sat = unavoidable > 0
        b = braking[sat]
        norms = np.sqrt(np.einsum("ij,ij->i", b, b))[:, None]
        force[sat] = np.where(norms > 1e-12, b / np.maximum(norms, 1e-12), 0.0) * robot.a_max
        return pairs, RepulsionResult(force, unavoidable)
