"""DenseField's step in compiled code (numba): every pair and wall term in one loop, same bits.

The loop does DenseField.__call__'s arithmetic term by term in the same order (IEEE +, -, *, /, sqrt,
no fused multiply-add: numba compiles without fast-math), and sums each robot's forces in the order
np.bincount does (terms in index order, then the pairs' reactions), so the result is bit for bit
the numpy path's; saturated ('unavoidable') terms follow world.total_repulsion's braking rule.
Imported only once a process has run enough small-team steps to win back numba's import (~0.5 s).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["dense_field", "move"]


@njit(cache=True, nogil=True, inline="always")  # per point: a call would cost more
def _norm2(dx, dy):  # pragma: no cover - compiled
    """sqrt(dx² + dy²) with np.linalg.norm's bits on a 2-vector (squares summed in that order)."""
    dx *= dx
    dy *= dy
    dx += dy
    return np.sqrt(dx)


@njit(cache=True, nogil=True, inline="always")  # per term: a call would cost more
def _wall_geometry(pos, r, w, bounds, radius):  # pragma: no cover - compiled
    """Robot r's term of wall w (x_min, x_max, y_min, y_max): (d = wall point - p, |d|, surface
    gap), as world._wall_contacts and fields.repulsive_force compute them."""
    if w < 2:  # x walls: the other point is (wall, y)
        dx = bounds[w] - pos[r, 0]
        dy = pos[r, 1] - pos[r, 1]
        gap = pos[r, 0]
    else:
        dx = pos[r, 0] - pos[r, 0]
        dy = bounds[w] - pos[r, 1]
        gap = pos[r, 1]
    sq = dx * dx
    sq += dy * dy
    gap *= 1.0 if w % 2 == 0 else -1.0  # x - x_min or x_max - x, exactly
    gap += -bounds[w] if w % 2 == 0 else bounds[w]
    gap -= radius
    return dx, dy, np.sqrt(sq), gap


@njit(cache=True, nogil=True, inline="always")  # per term: a call would cost more
def _out_of_field(pos, vel, i, j, radius, rho_0, a_max, rel):  # pragma: no cover - compiled
    """Whether pair (i, j) is surely receding or out of the field's reach, world.pairs_in_field's
    test (with its arithmetic and margin `rel`): its repulsion is then an exact zero."""
    dx = pos[j, 0] - pos[i, 0]
    dy = pos[j, 1] - pos[i, 1]
    ux = vel[i, 0] - vel[j, 0]
    uy = vel[i, 1] - vel[j, 1]
    dot = ux * dx
    dot += uy * dy
    d2 = dx * dx
    d2 += dy * dy
    s2 = ux * ux
    s2 += uy * uy
    if not dot > -rel * (s2 + d2):
        return True
    reach = s2 * ((1.0 + rel) / (2.0 * a_max))
    reach += 2.0 * radius + rho_0 + rel
    reach *= reach
    return not d2 < reach


@njit(cache=True, nogil=True, inline="always")  # per term: a call would cost more
def _term_force(dx, dy, norm, rho, rx, ry, eta, rho_0, a_max, eps):  # pragma: no cover - compiled
    """fields.repulsive_force of one approaching term in reach: (0 none, 1 in force, 2 saturated,
    fx, fy), with its arithmetic."""
    inv = 0.0 if norm <= eps else 1.0 / norm
    nx = dx * inv
    ny = dy * inv
    v_ro = rx * nx
    v_ro += ry * ny
    v_ro += 0.0  # einsum's sum starts from +0.0
    rho_m = v_ro if v_ro > 0.0 else 0.0
    rho_m *= rho_m
    rho_m /= 2.0 * a_max
    g = rho - rho_m
    if not v_ro > 0.0:
        return 0, 0.0, 0.0
    if g <= 0.0:  # unavoidable: full braking away, a_max along -n_RO
        return 2, -a_max * nx, -a_max * ny
    if not g < rho_0:
        return 0, 0.0, 0.0
    gs = g * g
    k1 = -eta / gs * (1.0 + v_ro / a_max)
    k2 = eta * v_ro / (rho * a_max * gs)
    fx = k1 * nx
    fx += k2 * (rx - v_ro * nx)
    fy = k1 * ny
    fy += k2 * (ry - v_ro * ny)
    return 1, fx, fy


@njit(cache=True, nogil=True)
def _saturate(force, t_row, t_j, t_f, t_sat, m, a_max):  # pragma: no cover - compiled
    """world.total_repulsion's rule for robots with saturated terms, in place: their force is a_max
    along the sum of those terms (np.bincount's order), 0 if that is ~0; returns the counts."""
    n = force.shape[0]
    count = np.zeros(n, np.intp)
    brake = np.zeros((n, 2))
    for q in range(m):
        if t_sat[q]:
            count[t_row[q]] += 1
            brake[t_row[q], 0] += t_f[q, 0]
            brake[t_row[q], 1] += t_f[q, 1]
    for q in range(m):
        if t_sat[q] and t_j[q] >= 0:
            count[t_j[q]] += 1
            brake[t_j[q], 0] += -t_f[q, 0]
            brake[t_j[q], 1] += -t_f[q, 1]
    for r in range(n):
        if count[r] > 0:
            sq = brake[r, 0] * brake[r, 0]
            sq += brake[r, 1] * brake[r, 1]
            norm = np.sqrt(sq)
            for c in range(2):
                force[r, c] = brake[r, c] / norm * a_max if norm > 1e-12 else 0.0
    return count


@njit(cache=True, nogil=True)
def dense_field(pos, vel, ii, jj, x_min, x_max, y_min, y_max, radius, radius2, reach, eta,
                rho_0, a_max, eps, rel):  # pragma: no cover - compiled
    """(force (n, 2), unavoidable (n,), pair i, pair j): world.total_repulsion's force, and of the
    pairs (ii, jj) those within the search (squared distance <= radius2). With radius2 = inf
    every pair counts and pairs out of the field are skipped early (the pair lists then miss them)."""
    n = pos.shape[0]
    k = ii.shape[0]
    keep_i = np.empty(k, np.intp)
    keep_j = np.empty(k, np.intp)
    kept = 0
    # the terms in force, in term order (pairs, then each robot's walls): robot pushed, force,
    # saturated, and for a pair its j (-1 for a wall)
    t_row = np.empty(k + 4 * n, np.intp)
    t_j = np.empty(k + 4 * n, np.intp)
    t_f = np.empty((k + 4 * n, 2))
    t_sat = np.zeros(k + 4 * n, np.bool_)
    m = 0
    every = radius2 == np.inf
    for t in range(k):
        r = ii[t]
        o = jj[t]
        if every and _out_of_field(pos, vel, r, o, radius, rho_0, a_max, rel):
            continue  # kept, and exerts no force (nor saturates)
        dx = pos[o, 0] - pos[r, 0]
        dy = pos[o, 1] - pos[r, 1]
        sq = dx * dx
        sq += dy * dy
        if not sq <= radius2:
            continue
        keep_i[kept] = r
        keep_j[kept] = o
        kept += 1
        norm = np.sqrt(sq)
        kind, fx, fy = _term_force(dx, dy, norm, norm - 2.0 * radius, vel[r, 0] - vel[o, 0],
                                   vel[r, 1] - vel[o, 1], eta, rho_0, a_max, eps)
        if kind:
            t_row[m], t_j[m], t_f[m, 0], t_f[m, 1], t_sat[m] = r, o, fx, fy, kind == 2
            m += 1
    bounds = (x_min, x_max, y_min, y_max)
    for r in range(n):
        for w in range(4):
            dx, dy, norm, gap = _wall_geometry(pos, r, w, bounds, radius)
            if not gap < reach:
                continue
            kind, fx, fy = _term_force(dx, dy, norm, gap, vel[r, 0] - 0.0, vel[r, 1] - 0.0, eta,
                                       rho_0, a_max, eps)
            if kind:
                t_row[m], t_j[m], t_f[m, 0], t_f[m, 1], t_sat[m] = r, -1, fx, fy, kind == 2
                m += 1
    force = np.zeros((n, 2))
    for q in range(m):  # np.bincount's order: each term on its robot, then the pairs' reactions
        force[t_row[q], 0] += t_f[q, 0]
        force[t_row[q], 1] += t_f[q, 1]
    for q in range(m):
        if t_j[q] >= 0:
            force[t_j[q], 0] += -t_f[q, 0]
            force[t_j[q], 1] += -t_f[q, 1]
    count = _saturate(force, t_row, t_j, t_f, t_sat, m, a_max)
    return force, count, keep_i[:kept].copy(), keep_j[:kept].copy()


@njit(cache=True, nogil=True)
def _clip(x, limit):  # pragma: no cover - compiled
    """world.clip_norm of (n, 2) rows: a row over `limit` scaled by limit / |row|."""
    out = x.copy()
    for r in range(x.shape[0]):
        sq = x[r, 0] * x[r, 0]
        sq += x[r, 1] * x[r, 1]
        norm = np.sqrt(sq)
        if norm > limit:
            scale = limit / (norm if norm > 1e-300 else 1e-300)
            out[r, 0] = x[r, 0] * scale
            out[r, 1] = x[r, 1] * scale
    return out


@njit(cache=True, nogil=True)
def steer(force, desired, vel, rows, v_max, steer_time):  # pragma: no cover - compiled
    """schemas.Behaviour.command's velocity part, in place: force += (world.clip_norm(desired,
    v_max) - vel[rows]) / steer_time, row by row with its arithmetic."""
    clipped = _clip(desired, v_max)
    for t in range(rows.shape[0]):
        r = rows[t]
        force[t, 0] += (clipped[t, 0] - vel[r, 0]) / steer_time
        force[t, 1] += (clipped[t, 1] - vel[r, 1]) / steer_time


@njit(cache=True, nogil=True)
def _contact_pass(pos, vel, ii, jj, radius, tol, dist, dxy):  # pragma: no cover - compiled
    """One of world.resolve_contacts' pair sweeps over pairs (ii, jj), in place; whether any pair
    touched (and so moved)."""
    n = pos.shape[0]
    k = ii.shape[0]
    for t in range(k):  # every pair measured at the pass's start, as numpy does
        dxy[t, 0] = pos[jj[t], 0] - pos[ii[t], 0]
        dxy[t, 1] = pos[jj[t], 1] - pos[ii[t], 1]
        sq = dxy[t, 0] * dxy[t, 0]
        sq += dxy[t, 1] * dxy[t, 1]
        dist[t] = np.sqrt(sq)
    touching = 0
    for t in range(k):
        if 2.0 * radius - dist[t] > tol:
            touching += 1
    if not touching:
        return False
    # pushes: per robot, the sum over its pairs as j minus the sum over its pairs as i
    # (np.bincount's order: pairs in index order), then the same for the closing speeds
    as_j = np.zeros((n, 2))
    as_i = np.zeros((n, 2))
    dv_i = np.zeros((n, 2))
    dv_j = np.zeros((n, 2))
    for t in range(k):
        over = 2.0 * radius - dist[t]
        if not over > tol:
            continue
        d = dist[t]
        if d > 1e-12:
            nx = dxy[t, 0] / d
            ny = dxy[t, 1] / d
        else:
            nx = 1.0
            ny = 0.0
        half = 0.5 * over
        px = half * nx
        py = half * ny
        a, b = ii[t], jj[t]
        as_j[b, 0] += px
        as_j[b, 1] += py
        as_i[a, 0] += px
        as_i[a, 1] += py
        cx = vel[a, 0] - vel[b, 0]
        cy = vel[a, 1] - vel[b, 1]
        closing = cx * nx
        closing += cy * ny
        closing += 0.0  # einsum's sum starts from +0.0
        c = 0.5 * closing if closing > 0 else 0.0
        dv_i[a, 0] += c * nx
        dv_i[a, 1] += c * ny
        dv_j[b, 0] += c * nx
        dv_j[b, 1] += c * ny
    for r in range(n):
        for q in range(2):
            pos[r, q] += as_j[r, q] - as_i[r, q]
            vel[r, q] -= dv_i[r, q] - dv_j[r, q]
    return True


@njit(cache=True, nogil=True)
def _clamp(pos, vel, lo, hi):  # pragma: no cover - compiled
    """Robots inside the walls, in place; a clamped coordinate loses its speed."""
    for r in range(pos.shape[0]):
        for q in range(2):
            p = pos[r, q]
            c = lo[q] if p < lo[q] else p  # np.maximum (a NaN stays NaN)
            c = hi[q] if c > hi[q] else c  # np.minimum
            if c != p:
                vel[r, q] = 0.0
                pos[r, q] = c


@njit(cache=True, nogil=True)
def _drifted(pos, anchor, slack, rel):  # pragma: no cover - compiled
    """world.resolve_contacts' test for finding `close` again: 2 max|pos - anchor| (1 + rel) >=
    slack - rel, false when a distance is NaN (as np.max's NaN compares)."""
    top = 0.0
    for r in range(pos.shape[0]):
        dx = pos[r, 0] - anchor[r, 0]
        dy = pos[r, 1] - anchor[r, 1]
        sq = dx * dx
        sq += dy * dy
        if np.isnan(sq):
            return False
        if r == 0 or sq > top:
            top = sq
    return 2.0 * np.sqrt(top) * (1.0 + rel) >= slack - rel


@njit(cache=True, nogil=True)
def _close(pos, all_i, all_j, limit):  # pragma: no cover - compiled
    """The pairs (in order) whose centre distance, as world._pair_distances computes it, is below
    `limit`."""
    k = all_i.shape[0]
    keep = np.empty(k, np.intp)
    m = 0
    for t in range(k):
        dist = _norm2(pos[all_j[t], 0] - pos[all_i[t], 0], pos[all_j[t], 1] - pos[all_i[t], 1])
        if dist < limit:
            keep[m] = t
            m += 1
    return all_i[keep[:m]], all_j[keep[:m]]


@njit(cache=True, nogil=True)
def move(pos, vel, acc, dt, a_max, v_max, radius, ii, jj, x_min, x_max, y_min, y_max, passes,
         tol, narrow, within, slack, rel):  # pragma: no cover - compiled
    """world.integrate then world.resolve_contacts (no obstacles): new pos, vel. With `narrow`
    the sweeps test only the pairs within `within` (+ rel), found again once a robot has drifted
    half of `slack`, as resolve_contacts does from FILTER_MIN_PAIRS pairs on."""
    acc = _clip(acc, a_max)
    want = vel + acc * dt
    vel = _clip(want, v_max)
    pos = pos + vel * dt
    lo = (x_min + radius, y_min + radius)
    hi = (x_max - radius, y_max - radius)
    i, j = ii, jj
    anchor = pos  # replaced by a copy when `close` is first found
    found = False
    dist = np.empty(ii.shape[0])
    dxy = np.empty((ii.shape[0], 2))
    for _ in range(passes):
        if narrow and (not found or _drifted(pos, anchor, slack, rel)):
            i, j = _close(pos, ii, jj, within + rel)
            anchor = pos.copy()
            found = True
        moved = i.shape[0] > 0 and _contact_pass(pos, vel, i, j, radius, tol, dist, dxy)
        _clamp(pos, vel, lo, hi)
        if not moved:
            break
    return pos, vel


@njit(cache=True, nogil=True)
def _nearest_free(pos, r, pts, status):  # pragma: no cover - compiled
    """(index, distance) of the nearest point of `pts` whose status is 0 (free) to robot r, points
    in index order, distance sqrt(dx² + dy²) (np.linalg.norm's bits): the first of equal ones and a
    NaN first, as argmin and min over the free points give them (the caller ensures one is free)."""
    best_q = -1
    best = 0.0
    for q in range(pts.shape[0]):
        if status[q] != 0:
            continue
        d = _norm2(pos[r, 0] - pts[q, 0], pos[r, 1] - pts[q, 1])
        if best_q < 0 or d < best or (np.isnan(d) and not np.isnan(best)):
            best_q, best = q, d
        if np.isnan(best):
            break
    return best_q, best


@njit(cache=True, nogil=True)
def _pd_term(a, b, c, eps):  # pragma: no cover - compiled
    """fields._pd_force's term of one row x = (a, b): (c d)(x / d), d = |x|, with its arithmetic
    (1 / d, or 0 for d <= eps)."""
    d = a * a
    d += b * b
    d = np.sqrt(d)
    inv = 0.0 if d <= eps else 1.0 / d
    d *= c
    fx = a * inv
    fx *= d
    fy = b * inv
    fy *= d
    return fx, fy


@njit(cache=True, nogil=True)
def pd_force(e_pos, e_vel, c_pos, c_vel, eps):  # pragma: no cover - compiled
    """fields._pd_force: per row (c_p d_p)(e_p / d_p) + (c_v d_v)(e_v / d_v), d = |e|."""
    k = e_pos.shape[0]
    out = np.empty((k, 2))
    for r in range(k):
        out[r, 0], out[r, 1] = _pd_term(e_pos[r, 0], e_pos[r, 1], c_pos, eps)
        fx, fy = _pd_term(e_vel[r, 0], e_vel[r, 1], c_vel, eps)
        out[r, 0] += fx
        out[r, 1] += fy
    return out


@njit(cache=True, nogil=True)
def pd_rows(pos, vel, target, target_vel, still, rows, c_pos, c_vel, eps
            ):  # pragma: no cover - compiled
    """pd_force of robots `rows` with e_pos = target - pos and e_vel = target_vel - vel (0.0 - vel
    when `still`) read from their rows, as fields.attractive_rows gathers and subtracts them."""
    k = rows.shape[0]
    out = np.empty((k, 2))
    for t in range(k):
        r = rows[t]
        out[t, 0], out[t, 1] = _pd_term(target[r, 0] - pos[r, 0], target[r, 1] - pos[r, 1],
                                        c_pos, eps)
        if still:
            vx = 0.0 - vel[r, 0]
            vy = 0.0 - vel[r, 1]
        else:
            vx = target_vel[r, 0] - vel[r, 0]
            vy = target_vel[r, 1] - vel[r, 1]
        fx, fy = _pd_term(vx, vy, c_vel, eps)
        out[t, 0] += fx
        out[t, 1] += fy
    return out


@njit(cache=True, nogil=True)
def grasp(acquires, states, carrying, carrying_colour, nearest, pos, points, status, reach
          ):  # pragma: no cover - compiled
    """Foraging.after_move for one group of all robots: per colour, robots acquiring it (acquires
    of their state) with a free hand grasp the nearest free point they touch (sqrt(dx² + dy²) <=
    reach; of robots touching one point, the lowest index); then carried points move with them."""
    n = pos.shape[0]
    for ci in range(len(points)):
        pts = points[ci]
        claimed = np.zeros(pts.shape[0], np.bool_)
        for r in range(n):
            k = nearest[ci, r]
            if acquires[states[r]] != ci or carrying[r] >= 0 or k < 0:
                continue
            dist = _norm2(pos[r, 0] - pts[k, 0], pos[r, 1] - pts[k, 1])
            if not dist <= reach or claimed[k]:
                continue
            claimed[k] = True
            if status[ci][k] == 0:
                status[ci][k] = 1
                carrying[r] = k
                carrying_colour[r] = ci
        for r in range(n):
            if carrying_colour[r] == ci:
                pts[carrying[r], 0] = pos[r, 0]
                pts[carrying[r], 1] = pos[r, 1]


@njit(cache=True, nogil=True)
def _dense_ok(status, n, max_query):  # pragma: no cover - compiled
    """Whether every colour has a free point and (free points) x n <= max_query for each: when
    Foraging searches every robot against every free point at once."""
    for c in range(len(status)):
        free = 0
        for q in range(status[c].shape[0]):
            if status[c][q] == 0:
                free += 1
        if free == 0 or free * n > max_query:
            return False
    return True


@njit(cache=True, nogil=True)
def forage_percepts(pos, points, status, not_reading, states, carrying_colour, bin_x, bin_y,
                    sensor_range, bin_radius, max_query):  # pragma: no cover - compiled
    """Foraging's dense perception of one group of all robots with perfect sensors, in one loop:
    (ok, idx, dist, visible, not visible, carrying, close to the bin, targets), each (colours, n)
    (targets (colours, n, 2)), as Foraging._nearest_all_dense then _perceive_all give them;
    ok False (arrays unset) when that search would not be dense (_dense_ok)."""
    colours = len(points)
    n = pos.shape[0]
    idx = np.empty((colours, n), np.intp)
    dist = np.empty((colours, n))
    visible = np.empty((colours, n), np.bool_)
    unseen = np.empty((colours, n), np.bool_)
    carrying = np.empty((colours, n), np.bool_)
    close = np.zeros((colours, n), np.bool_)
    target = np.empty((colours, n, 2))
    if not _dense_ok(status, n, max_query):
        return False, idx, dist, visible, unseen, carrying, close, target
    for ci in range(colours):
        pts = points[ci]
        for r in range(n):
            if not_reading[ci, states[r]]:  # nobody reads the search: (-1, inf)
                idx[ci, r] = -1
                dist[ci, r] = np.inf
            else:
                idx[ci, r], dist[ci, r] = _nearest_free(pos, r, pts, status[ci])
            v = dist[ci, r] <= sensor_range
            c = carrying_colour[r] == ci
            visible[ci, r] = v
            carrying[ci, r] = c
            unseen[ci, r] = not (v or c)
            if c:
                close[ci, r] = _norm2(pos[r, 0] - bin_x[ci], pos[r, 1] - bin_y[ci]) <= bin_radius
            if v:
                target[ci, r, 0] = pts[idx[ci, r], 0]
                target[ci, r, 1] = pts[idx[ci, r], 1]
            else:
                target[ci, r, 0] = pos[r, 0]
                target[ci, r, 1] = pos[r, 1]
    return True, idx, dist, visible, unseen, carrying, close, target
