"""What a robot's object sensor reports: range, field of view, biased and correlated position errors,
missed and false detections (each a SimOptions parameter with its unit; all off by default).

Per robot and per channel (an object kind: "red", "blue", "ball") the reported position is

    seen = true + b_r + e_t,   e_t = phi e_(t-1) + sqrt(1 - phi^2) sigma xi_t,   phi = exp(-dt / tau)

with b_r a constant calibration offset drawn once per robot (std `sensor_bias` per axis), sigma the
`sensor_noise` std and tau the `noise_tau` correlation time (tau = 0: a fresh draw every step, the
original model). An object is detected when the task says it could be (`candidates`), its reported
position lies within `sensor_range` and the field of view, and the look is not missed (probability
`miss_prob`). A robot that detects nothing reports a false detection at rate `false_rate` [1/s]: a
phantom at a uniform point of its sensing disc (radius: the smaller of `sensor_range` and the task's
own reach) inside its field of view. Every draw comes from the task's sensing stream, so the world's
stream (and a perfect-sensor run's bits) is unchanged.
"""

from __future__ import annotations

import math

import numpy as np

from .world import in_view as _in_view


class Sensors:
    """The sensing state of one run: per-robot biases and per-channel AR(1) errors, drawn lazily."""

    def __init__(self, options, rng: np.random.Generator, dt: float) -> None:
        self.options = options
        self.rng = rng
        self.dt = dt
        self._bias: np.ndarray | None = None  # (n, 2) per-robot offset, drawn at the first look
        self._error: dict[str, np.ndarray] = {}  # channel -> (n, 2) AR(1) state

    @property
    def perfect(self) -> bool:
        """True when every model is off: the reported position is the true one, nothing is missed."""
        o = self.options
        return (o.fov >= 360.0 and o.sensor_noise <= 0 and o.sensor_bias <= 0 and o.miss_prob <= 0
                and o.false_rate <= 0 and math.isinf(o.sensor_range))

    def positions(self, channel: str, points: np.ndarray) -> np.ndarray:
        """Each robot's reported position of its row of `points` (n, 2): true + bias + error."""
        o = self.options
        out = np.asarray(points, float)
        if o.sensor_bias > 0:
            if self._bias is None or len(self._bias) != len(out):
                self._bias = self.rng.normal(0.0, o.sensor_bias, out.shape)
            out = out + self._bias
        sigma = o.sensor_noise
        if sigma <= 0:
            return out
        if o.noise_tau <= 0:  # fresh noise every step (the original model, the same draws)
            return out + self.rng.normal(0.0, sigma, np.shape(out))
        phi = math.exp(-self.dt / o.noise_tau)
        e = self._error.get(channel)
        if e is None or e.shape != out.shape:  # the stationary distribution from the first look
            e = self.rng.normal(0.0, sigma, out.shape)
        else:
            e = phi * e + math.sqrt(1.0 - phi * phi) * self.rng.normal(0.0, sigma, out.shape)
        self._error[channel] = e
        return out + e

    def in_view(self, pos: np.ndarray, facing: np.ndarray, points: np.ndarray) -> np.ndarray:
        """Whether each robot's row of `points` lies inside its field of view around its unit
        `facing` vector (world.in_view: dot products, the same bits on every CPU)."""
        if self.options.fov >= 360.0:
            return np.ones(len(pos), bool)
        return _in_view(facing, points - pos, self.options.fov)

    def look(self, channel: str, pos: np.ndarray, facing: np.ndarray, points: np.ndarray,
             candidates: np.ndarray | None = None, reach: float = math.inf
             ) -> tuple[np.ndarray, np.ndarray]:
        """(reported positions (n, 2), detected (n,)) of each robot's row of `points`.

        `candidates`: where the task says the object could be sensed (None: everywhere); `reach`
        [m]: the task's own sensing distance, the radius of false detections with `sensor_range`.
        """
        o = self.options
        n = len(pos)
        seen = self.positions(channel, points)
        detected = np.ones(n, bool) if candidates is None else np.array(candidates, bool)
        if not math.isinf(o.sensor_range):
            d = seen - pos
            detected &= np.einsum("ij,ij->i", d, d) <= o.sensor_range ** 2
        detected &= self.in_view(pos, facing, seen)
        if o.miss_prob > 0:
            detected &= self.rng.random(n) >= o.miss_prob
        if o.false_rate > 0:
            seen, detected = self._phantoms(pos, facing, seen, detected, min(reach, o.sensor_range))
        return seen, detected

    def _phantoms(self, pos, facing, seen, detected, radius: float):
        """Add false detections to the robots that detected nothing (rate false_rate per second)."""
        o = self.options
        p = 1.0 - math.exp(-o.false_rate * self.dt)
        ghost = ~detected & (self.rng.random(len(pos)) < p)
        k = int(np.count_nonzero(ghost))
        if k == 0 or not math.isfinite(radius):
            return seen, detected
        half = math.radians(o.fov) / 2
        angle = np.arctan2(facing[ghost, 1], facing[ghost, 0]) + self.rng.uniform(-half, half, k)
        r = radius * np.sqrt(self.rng.random(k))  # uniform over the disc sector
        seen = seen.copy()
        seen[ghost] = pos[ghost] + r[:, None] * np.stack([np.cos(angle), np.sin(angle)], 1)
        return seen, detected | ghost
