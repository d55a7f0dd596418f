"""Ge & Cui (2002) dynamic attractive and repulsive fields, vectorised over robots or robot pairs.

Every function takes arrays of shape (k, 2) (or broadcastable) and returns forces of the same shape;
forces are accelerations of a unit-mass robot [m/s^2]. See /shared/potential-fields.md §1-2.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .kernels import compiled_kernels

_EPS = 1e-12  # [m] or [m/s]: below this a distance or speed counts as zero (direction undefined)


def _norms(x: np.ndarray) -> np.ndarray:
    """Euclidean norms of the rows of `x`, shape (k,)."""
    # x0² + x1² as add.reduce sums it: the bits of einsum's sum (squares are never -0.0)
    if x.ndim >= 2 and x.shape[-1] == 2:
        a, b = x[..., 0], x[..., 1]
        sq = a * a
        sq += b * b
        return np.sqrt(sq, out=sq)
    return np.sqrt(np.add.reduce(x * x, axis=-1))


def _unit_and_norm(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(unit vectors, norms) of the rows of `x`; the unit vector of a zero row is 0."""
    n = _norms(x)
    inv = np.divide(1.0, n, out=np.zeros(n.shape), where=n > _EPS)
    return x * inv[..., None], n


def attractive_force(
    p: np.ndarray, v: np.ndarray, p_tar: np.ndarray, v_tar: np.ndarray,
    alpha_p: float, alpha_v: float, m: float = 2.0, n: float = 2.0,
) -> np.ndarray:
    """F_att = m α_p ‖p_tar−p‖^(m−1) n_RT + n α_v ‖v_tar−v‖^(n−1) n_VRT (Ge & Cui eq. 2), shape (k, 2).

    With m = n = 2 this is the PD law 2α_p(p_tar−p) + 2α_v(v_tar−v); the velocity term is what lets
    a robot track a moving target without lag. A zero distance (or zero relative speed) gives a zero
    term whatever m (or n), instead of 0 * inf.
    """
    if min(alpha_p, alpha_v, m, n) <= 0:
        raise ValueError("attractive_force: alpha_p, alpha_v, m and n must be positive")
    e_pos = np.asarray(p_tar, float) - np.asarray(p, float)
    e_vel = np.asarray(v_tar, float) - np.asarray(v, float)
    if m == 2.0 and n == 2.0 and e_pos.ndim == 2 and e_pos.shape == e_vel.shape \
            and e_pos.shape[1] == 2:
        return _pd_force(e_pos, e_vel, m * alpha_p, n * alpha_v)
    u_pos, d_pos = _unit_and_norm(e_pos)
    u_vel, d_vel = _unit_and_norm(e_vel)
    mag_pos = np.where(d_pos > _EPS, m * alpha_p * _power(d_pos, m - 1.0), 0.0)
    mag_vel = np.where(d_vel > _EPS, n * alpha_v * _power(d_vel, n - 1.0), 0.0)
    return mag_pos[..., None] * u_pos + mag_vel[..., None] * u_vel


def attractive_rows(pos: np.ndarray, vel: np.ndarray, target: np.ndarray,
                    target_vel: np.ndarray | None, rows: np.ndarray, alpha_p: float,
                    alpha_v: float, m: float = 2.0, n: float = 2.0) -> np.ndarray:
    """attractive_force of robots `rows` from their rows of (n, 2) pos, vel, target and target_vel
    (None: a still target); for m = n = 2 one compiled loop gathers and computes them, once loaded
    (the same bits: the same subtractions, then _pd_force's arithmetic)."""
    kernel = compiled_kernels()
    if kernel is None or m != 2.0 or n != 2.0 or min(alpha_p, alpha_v) <= 0:
        v_tar = 0.0 if target_vel is None else target_vel.take(rows, axis=0)  # still: 0.0 - v
        return attractive_force(pos.take(rows, axis=0), vel.take(rows, axis=0),
                                target.take(rows, axis=0), v_tar, alpha_p, alpha_v, m, n)
    target = np.ascontiguousarray(target, dtype=np.float64)
    still = target_vel is None
    return kernel.pd_rows(np.ascontiguousarray(pos, dtype=np.float64),
                          np.ascontiguousarray(vel, dtype=np.float64), target,
                          target if still else np.ascontiguousarray(target_vel, dtype=np.float64),
                          still, np.asarray(rows, dtype=np.intp), m * alpha_p, n * alpha_v, _EPS)


def _pd_force(e_pos: np.ndarray, e_vel: np.ndarray, c_pos: float, c_vel: float) -> np.ndarray:
    """attractive_force for m = n = 2 on (k, 2) rows, column by column with its very arithmetic:
    per term (c d) (x / d), d = |x|, where the general code's where(d > eps, c d, 0) is dropped
    because x / d is then ±0 and (c d) ±0 has the same sign (c d >= 0), so no bit changes."""
    kernel = compiled_kernels()
    if kernel is not None:  # the same arithmetic in one compiled loop
        return kernel.pd_force(np.ascontiguousarray(e_pos), np.ascontiguousarray(e_vel), c_pos,
                               c_vel, _EPS)
    out = np.empty(e_pos.shape)
    for col, (x, c) in enumerate(((e_pos, c_pos), (e_vel, c_vel))):
        a, b = x[:, 0], x[:, 1]
        d = a * a
        d += b * b
        np.sqrt(d, out=d)
        if np.count_nonzero(d <= _EPS):
            inv = (d > _EPS) / np.maximum(d, _EPS)  # np.divide(1, d, where=d > eps) of a zero 0
        else:
            inv = 1.0 / d
        d *= c  # the magnitude c d
        fx = a * inv
        fx *= d
        fy = b * inv
        fy *= d
        if col == 0:
            out[:, 0], out[:, 1] = fx, fy
        else:
            out[:, 0] += fx
            out[:, 1] += fy
    return out


def _power(d: np.ndarray, e: float) -> np.ndarray:
    """d ** e where d > _EPS (other rows are discarded by the caller); e = 1 is d itself, which is
    what IEEE pow gives, so the PD case (m = n = 2) skips the call."""
    return d if e == 1.0 else np.power(np.maximum(d, _EPS), e)


def stopping_distance(v_ro: np.ndarray, a_max: float) -> np.ndarray:
    """ρ_m = v_RO² / (2 a_max): distance to stop at full deceleration [m] (approaching speeds only)."""
    v = np.maximum(np.asarray(v_ro, float), 0.0)
    return v * v / (2.0 * a_max)


def neighbour_radius(rho_0: float, v_rel_max: float, a_max: float) -> float:
    """Surface distance within which repulsion can act: ρ_0 + v_rel,max² / (2 a_max) [m].

    The field is non-zero while ρ_s − ρ_m < ρ_0, so a search with radius ρ_0 alone misses fast pairs.
    """
    return float(rho_0 + v_rel_max * v_rel_max / (2.0 * a_max))


class Repulsion(NamedTuple):
    """Repulsive forces on the robots and which pairs were in the 'collision unavoidable' case."""

    force: np.ndarray  # (k, 2) [m/s^2], pushes the robot
    unavoidable: np.ndarray  # (k,) bool: v_RO > 0 and ρ_s <= ρ_m; force saturated to -a_max n_RO


def repulsive_force(
    p: np.ndarray, v: np.ndarray, p_obs: np.ndarray, v_obs: np.ndarray, rho_s: np.ndarray,
    eta: float, rho_0: float, a_max: float,
) -> Repulsion:
    """Ge & Cui eq. 4: F_rep1 + F_rep2 on a robot at p from an obstacle at p_obs, shape (k, 2).

    `p_obs` is the obstacle's point nearest to the robot's centre (its centre for discs), `rho_s` the
    surface-to-surface distance. In force: v_RO > 0 and 0 < ρ_s − ρ_m < ρ_0. The undefined case
    (v_RO > 0, ρ_s <= ρ_m: the robot cannot stop in time) saturates at full braking away, a_max along
    −n_RO, and is flagged; the result never holds NaN or inf.
    """
    if min(eta, rho_0, a_max) <= 0:
        raise ValueError("repulsive_force: eta, rho_0 and a_max must be positive")
    n_ro, _ = _unit_and_norm(np.asarray(p_obs, float) - np.asarray(p, float))
    v_rel = np.asarray(v, float) - np.asarray(v_obs, float)
    rho_s = np.asarray(rho_s, float)
    v_ro = np.einsum("...i,...i->...", v_rel, n_ro)  # speed of approach [m/s]
    rho_m = stopping_distance(v_ro, a_max)
    gap = rho_s - rho_m
    approaching = v_ro > 0.0
    unavoidable = approaching & (gap <= 0.0)
    active = approaching & (gap > 0.0) & (gap < rho_0)
    safe_gap = np.where(active, gap, 1.0)
    safe_rho = np.where(active, rho_s, 1.0)
    k1 = np.where(active, -eta / safe_gap**2 * (1.0 + v_ro / a_max), 0.0)
    # v_RO⊥ n_RO⊥ = v_rel − v_RO n_RO: the sideways part of the relative velocity, as a vector.
    across = v_rel - v_ro[..., None] * n_ro
    k2 = np.where(active, eta * v_ro / (safe_rho * a_max * safe_gap**2), 0.0)
    force = k1[..., None] * n_ro + k2[..., None] * across
    force = np.where(unavoidable[..., None], -a_max * n_ro, force)
    return Repulsion(force, unavoidable)


def repulsive_potential(
    rho_s: np.ndarray, v_ro: np.ndarray, eta: float, rho_0: float, a_max: float,
) -> np.ndarray:
    """U_rep (Ge & Cui eq. 3): 0 out of range or receding, η(1/(ρ_s−ρ_m) − 1/ρ_0) in range, inf if
    unavoidable."""
    rho_s = np.asarray(rho_s, float)
    v_ro = np.asarray(v_ro, float)
    gap = rho_s - stopping_distance(v_ro, a_max)
    active = (v_ro > 0) & (gap > 0) & (gap < rho_0)
    u = np.where(active, eta * (1.0 / np.where(active, gap, 1.0) - 1.0 / rho_0), 0.0)
    return np.where((v_ro > 0) & (gap <= 0), np.inf, u)
