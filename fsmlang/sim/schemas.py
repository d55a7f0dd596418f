"""Motor schemas (Arkin; Balch's Clay) and behaviours as weighted sums of them, found by name.

A schema maps what the robots perceive to a vector per robot. Two kinds:
  * "force"    — an acceleration [m/s^2] (the Ge & Cui fields), added as is;
  * "velocity" — a desired velocity [m/s] (Clay's steering vectors), summed, clipped to v_max and
                 turned into an acceleration (v_desired − v) / STEER_TIME.
A behaviour (one FSM state) is a weighted sum of schemas; `Behaviour.command` returns accelerations.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from .fields import attractive_rows
from .kernels import compiled_kernels
from .world import clip_norm

STEER_TIME = 0.5  # [s] time constant that turns a desired velocity into an acceleration
HUGE = 1e3  # Clay's "huge" avoidance magnitude inside the safety radius [dimensionless]


@dataclass
class Percepts:
    """What the schemas read this step, for all n robots (rows follow robot order)."""

    pos: np.ndarray  # (n, 2) [m]
    vel: np.ndarray  # (n, 2) [m/s]
    v_max: float  # [m/s]
    radius: float  # [m] robot radius
    repulsion: np.ndarray  # (n, 2) [m/s^2] total Ge & Cui repulsion (robots, walls, obstacles)
    wander: np.ndarray  # (n, 2) unit headings of the noise schema, held for its persistence
    obstacles: np.ndarray  # (k, 3) static discs (x, y, r)
    neighbours: tuple[np.ndarray, np.ndarray]  # candidate robot pairs (i < j)
    targets: dict[str, np.ndarray] = field(default_factory=dict)  # name -> (n, 2) points [m]
    target_vel: dict[str, np.ndarray] = field(default_factory=dict)  # name -> (n, 2) [m/s]


SchemaFn = Callable[[Percepts, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Schema:
    """A named, parameterised motor schema: `fn(percepts, rows) -> (len(rows), 2)`."""

    name: str
    kind: str  # "force" | "velocity"
    fn: SchemaFn
    params: tuple[tuple[str, object], ...] = ()  # as built, sorted by name
    aim: str | None = None  # the parameter naming the percept the schema aims at, if any
    still_is_zero: bool = False  # a target without a target_vel entry acts as one standing still

    def family(self) -> tuple:
        """What must agree for two schemas to be evaluated as one over their robots: everything but
        the aimed-at percept's name."""
        return (self.name, self.kind, tuple((k, v) for k, v in self.params if k != self.aim))

    def aimed_at(self, percept: str) -> Schema:
        """The same schema aiming at `percept` instead."""
        return make_schema(self.name, **{**dict(self.params), self.aim: percept})


# name -> (kind, factory, aim parameter, still target is zero velocity)
_REGISTRY: dict[str, tuple[str, Callable[..., SchemaFn], str | None, bool]] = {}


def register_schema(name: str, kind: str, aim: str | None = None, still_is_zero: bool = False):
    """Decorator adding a schema factory to the registry; a second schema of one name is refused.

    `aim`: the factory's parameter that names a percept (pc.targets key); schemas differing only in
    it are evaluated together over their robots (fsmlang.sim.commands). Every schema's output row
    must depend on its own robot's row of the percepts only (the rows are evaluated in any grouping).
    `still_is_zero`: a target absent from pc.target_vel gives the same output as a zero velocity."""
    if kind not in ("force", "velocity"):
        raise ValueError(f"schema {name!r}: kind must be 'force' or 'velocity', not {kind!r}")

    def add(factory: Callable[..., SchemaFn]) -> Callable[..., SchemaFn]:
        if name in _REGISTRY:
            raise ValueError(f"motor schema {name!r} is already registered")
        _REGISTRY[name] = (kind, factory, aim, still_is_zero)
        return factory

    return add


def schema_names() -> tuple[str, ...]:
    """Names of the registered schemas, sorted."""
    return tuple(sorted(_REGISTRY))


def make_schema(name: str, **params) -> Schema:
    """The registered schema `name` built with `params`; an unknown name raises KeyError with the list."""
    if name not in _REGISTRY:
        raise KeyError(f"no motor schema {name!r}; known: {', '.join(schema_names())}")
    kind, factory, aim, still_is_zero = _REGISTRY[name]
    return Schema(name, kind, factory(**params), tuple(sorted(params.items())),
                  aim if aim in params else None, still_is_zero)


@dataclass(frozen=True)
class Behaviour:
    """A weighted sum of motor schemas: the motor side of one FSM state."""

    name: str
    terms: tuple[tuple[float, Schema], ...]

    def command(self, percepts: Percepts, rows: np.ndarray) -> np.ndarray:
        """Accelerations [m/s^2] for robots `rows`, shape (len(rows), 2)."""
        # sums start from +0.0, as np.zeros + terms would (0.0 + x turns -0.0 into +0.0)
        force = desired = None
        for weight, schema in self.terms:
            out = schema.fn(percepts, rows)
            term = out if weight == 1.0 else weight * out  # 1.0 * x is x, bit for bit
            if schema.kind == "force":
                force = _start(term, len(rows)) if force is None else _add(force, term)
            else:
                desired = _start(term, len(rows)) if desired is None else _add(desired, term)
        if force is None:
            force = np.zeros((len(rows), 2))
        if desired is not None:
            _steer(force, desired, percepts, rows)
        return force


def _steer(force: np.ndarray, desired: np.ndarray, percepts: Percepts, rows: np.ndarray) -> None:
    """force += (desired clipped to v_max - the rows' velocities) / STEER_TIME, in place; in one
    compiled loop once it is loaded and the sums are float64 (the same arithmetic, row by row)."""
    kernel = compiled_kernels()
    if kernel is not None and force.dtype == desired.dtype == np.float64:
        kernel.steer(force, desired, np.ascontiguousarray(percepts.vel, dtype=np.float64),
                     np.asarray(rows, dtype=np.intp), percepts.v_max, STEER_TIME)
        return
    desired = clip_norm(desired, percepts.v_max)
    force += (desired - percepts.vel.take(rows, axis=0)) / STEER_TIME


def _start(term: np.ndarray, k: int) -> np.ndarray:
    """A fresh (k, 2) sum holding `term`: 0.0 + term, as np.zeros((k, 2)) + term would be."""
    return term + 0.0 if term.shape == (k, 2) else np.zeros((k, 2)) + term


def _add(total: np.ndarray, term: np.ndarray) -> np.ndarray:
    """total += term (total is a fresh (k, 2) sum; term broadcasts to it)."""
    total += term
    return total


def behaviour(name: str, *terms: tuple[float, Schema]) -> Behaviour:
    """A behaviour from (weight, schema) pairs; weights must be finite."""
    for w, s in terms:
        if not np.isfinite(w):
            raise ValueError(f"behaviour {name}: weight of {s.name} is not finite")
    return Behaviour(name, tuple(terms))


def _unit(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = np.sqrt(np.einsum("ij,ij->i", x, x))
    return np.where(n[:, None] > 1e-12, x / np.maximum(n, 1e-12)[:, None], 0.0), n


def clay_linear_attraction(distance: np.ndarray, dead_zone: float, controlled_zone: float
                           ) -> np.ndarray:
    """Clay's linear attraction magnitude: 0 inside the dead zone, ramps to 1 at controlled_zone."""
    if controlled_zone <= dead_zone:
        raise ValueError("controlled_zone must exceed dead_zone")
    return np.clip((distance - dead_zone) / (controlled_zone - dead_zone), 0.0, 1.0)


# ---- Ge & Cui fields -------------------------------------------------------------------------------
@register_schema("attract", "force", aim="target", still_is_zero=True)
def _attract(target: str, alpha_p: float, alpha_v: float, m: float = 2.0, n: float = 2.0,
             ) -> SchemaFn:
    """Ge & Cui attraction to the named target, tracking its velocity when one is perceived."""
    def fn(pc: Percepts, rows: np.ndarray) -> np.ndarray:
        return attractive_rows(pc.pos, pc.vel, pc.targets[target], pc.target_vel.get(target), rows,
                               alpha_p, alpha_v, m, n)
    return fn


@register_schema("repel", "force")
def _repel() -> SchemaFn:
    """Ge & Cui repulsion from robots, walls and obstacles (computed once per step for everyone)."""
    return lambda pc, rows: pc.repulsion.take(rows, axis=0)


@register_schema("stop", "velocity")
def _stop() -> SchemaFn:
    """Desired velocity zero: brake to a halt (the OFF state)."""
    return lambda pc, rows: np.zeros((len(rows), 2))


# ---- Clay steering schemas ---------------------------------------------------------------------------
@register_schema("move_to", "velocity", aim="target")
def _move_to(target: str, speed: float, dead_zone: float = 0.0, controlled_zone: float = 0.5
             ) -> SchemaFn:
    """Toward the named target at `speed` [m/s], scaled by Clay's linear attraction."""
    def fn(pc: Percepts, rows: np.ndarray) -> np.ndarray:
        u, d = _unit(pc.targets[target].take(rows, axis=0) - pc.pos.take(rows, axis=0))
        return speed * clay_linear_attraction(d, dead_zone, controlled_zone)[:, None] * u
    return fn


def _avoid_magnitude(gap: np.ndarray, sphere: float, safety: float, gain: float) -> np.ndarray:
    """Clay avoid: 0 beyond `sphere`, gain (S−d)/(S−R) inside, HUGE within the safety radius."""
    ramp = gain * (sphere - gap) / (sphere - safety)
    return np.where(gap > sphere, 0.0, np.where(gap <= safety, HUGE * gain, ramp))


@register_schema("avoid_obstacle", "velocity")
def _avoid_obstacle(sphere: float, safety: float, gain: float) -> SchemaFn:
    """Away from each static disc whose surface gap is within `sphere` [m]."""
    def fn(pc: Percepts, rows: np.ndarray) -> np.ndarray:
        out = np.zeros((len(rows), 2))
        if len(pc.obstacles) == 0:
            return out
        d = pc.pos.take(rows, axis=0)[:, None, :] - pc.obstacles[None, :, :2]
        dist = np.linalg.norm(d, axis=2)
        gap = dist - pc.radius - pc.obstacles[None, :, 2]
        mag = _avoid_magnitude(gap, sphere, safety, gain)
        away = d / np.maximum(dist, 1e-12)[..., None]
        return (mag[..., None] * away).sum(axis=1)
    return fn


@register_schema("avoid_robot", "velocity")
def _avoid_robot(sphere: float, safety: float, gain: float) -> SchemaFn:
    """Away from each other robot whose surface gap is within `sphere` [m]."""
    def fn(pc: Percepts, rows: np.ndarray) -> np.ndarray:
        n = len(pc.pos)
        i, j = pc.neighbours
        d = pc.pos[i] - pc.pos[j]
        u, dist = _unit(d)
        mag = _avoid_magnitude(dist - 2 * pc.radius, sphere, safety, gain)[:, None] * u
        total = np.stack([np.bincount(i, mag[:, 0], n) - np.bincount(j, mag[:, 0], n),
                          np.bincount(i, mag[:, 1], n) - np.bincount(j, mag[:, 1], n)], 1)
        return total.take(rows, axis=0)
    return fn


@register_schema("noise", "velocity")
def _noise(speed: float) -> SchemaFn:
    """Wander: the robot's persistent random heading at `speed` [m/s]."""
    return lambda pc, rows: speed * pc.wander.take(rows, axis=0)


@register_schema("swirl", "velocity", aim="target")
def _swirl(target: str, sphere: float, gain: float) -> SchemaFn:
    """Tangential push around the nearest obstacle within `sphere`, on the side facing the target."""
    def fn(pc: Percepts, rows: np.ndarray) -> np.ndarray:
        out = np.zeros((len(rows), 2))
        if len(pc.obstacles) == 0:
            return out
        p = pc.pos.take(rows, axis=0)
        d = p[:, None, :] - pc.obstacles[None, :, :2]
        gap = np.linalg.norm(d, axis=2) - pc.radius - pc.obstacles[None, :, 2]
        k = np.argmin(gap, axis=1)
        near = gap[np.arange(len(rows)), k] < sphere
        away, _ = _unit(d[np.arange(len(rows)), k])
        tangent = np.stack([-away[:, 1], away[:, 0]], 1)
        to_goal, _ = _unit(pc.targets[target].take(rows, axis=0) - p)
        side = np.where(np.einsum("ij,ij->i", tangent, to_goal) >= 0, 1.0, -1.0)
        out[near] = gain * side[near, None] * tangent[near]
        return out
    return fn


@register_schema("maintain_formation", "velocity", aim="slot")
def _maintain_formation(slot: str, speed: float, dead_zone: float, controlled_zone: float
                        ) -> SchemaFn:
    """Toward the robot's formation slot: still in the dead zone, proportional in the controlled
    zone, full `speed` beyond it (ballistic); adds the slot's own velocity so a moving slot is held."""
    def fn(pc: Percepts, rows: np.ndarray) -> np.ndarray:
        u, d = _unit(pc.targets[slot].take(rows, axis=0) - pc.pos.take(rows, axis=0))
        out = speed * clay_linear_attraction(d, dead_zone, controlled_zone)[:, None] * u
        v_slot = pc.target_vel.get(slot)
        return out if v_slot is None else out + v_slot.take(rows, axis=0)
    return fn


def behaviours_from_table(table: Mapping[str, list[tuple[float, str, dict]]]) -> dict[str, Behaviour]:
    """{state: [(weight, schema name, params), ...]} -> {state: Behaviour}."""
    return {state: behaviour(state, *[(w, make_schema(n, **p)) for w, n, p in terms])
            for state, terms in table.items()}
