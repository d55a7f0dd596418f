"""Sensor models (sim/sensors.py): correlated and biased errors, misses, false detections, range; and
that each changes a foraging run where it should. Statistical checks use fixed seeds and tolerances
several standard errors wide, so they hold on any machine."""

import math

import numpy as np
import pytest

from fsmlang.diagnostics import UsageError
from fsmlang.sim import make_task
from fsmlang.sim.sensors import Sensors
from fsmlang.sim.tasks.base import SimOptions

N = 4000  # robots in the direct checks: standard errors near 0.016 for a fraction, 0.02 sigma


def _sensors(**options) -> Sensors:
    return Sensors(SimOptions(**options), np.random.default_rng(7), dt=0.1)


def _errors(sensors: Sensors, steps: int) -> np.ndarray:
    """(steps, N, 2) reported minus true positions of one fixed object."""
    truth = np.zeros((N, 2))
    return np.array([sensors.positions("red", truth) - truth for _ in range(steps)])


def test_fresh_noise_is_uncorrelated_and_ar1_noise_keeps_its_std_with_the_set_correlation():
    fresh = _errors(_sensors(sensor_noise=0.5), 2)[..., 0]
    assert abs(np.corrcoef(fresh[0], fresh[1])[0, 1]) < 0.06
    tau = 2.0
    e = _errors(_sensors(sensor_noise=0.5, noise_tau=tau), 30)[..., 0]
    assert e.std() == pytest.approx(0.5, rel=0.05)  # stationary from the first look
    lag1 = np.corrcoef(e[:-1].ravel(), e[1:].ravel())[0, 1]
    assert lag1 == pytest.approx(math.exp(-0.1 / tau), abs=0.01)  # 0.951


def test_bias_is_a_constant_offset_per_robot():
    e = _errors(_sensors(sensor_bias=0.3), 5)
    assert np.array_equal(e[0], e[4])  # the same every step
    assert e[0].std() == pytest.approx(0.3, rel=0.05)  # spread over robots


def test_misses_false_detections_and_range():
    pos, facing = np.zeros((N, 2)), np.tile([1.0, 0.0], (N, 1))  # facing +x
    near = np.tile([1.0, 0.0], (N, 1))
    _, seen = _sensors(miss_prob=0.3).look("red", pos, facing, near)
    assert seen.mean() == pytest.approx(0.7, abs=0.03)
    _, seen = _sensors(sensor_range=0.5).look("red", pos, facing, near)
    assert not seen.any()  # 1 m away, 0.5 m range
    rate = 2.0
    where, seen = _sensors(false_rate=rate, fov=90.0).look(
        "red", pos, facing, near, candidates=np.zeros(N, bool), reach=3.0)
    assert seen.mean() == pytest.approx(1 - math.exp(-rate * 0.1), abs=0.03)  # 0.181
    ghosts = where[seen]
    assert (np.hypot(*ghosts.T) <= 3.0).all()
    assert (np.abs(np.arctan2(ghosts[:, 1], ghosts[:, 0])) <= math.radians(45) + 1e-12).all()


@pytest.mark.parametrize("kwargs, message", [
    ({"noise_tau": -1.0}, r"noise_tau must be a finite number >= 0 \[s\]"),
    ({"sensor_bias": float("nan")}, r"sensor_bias must be a finite number >= 0 \[m\]"),
    ({"miss_prob": 1.0}, r"miss_prob must be a probability in \[0, 1\)"),
    ({"false_rate": float("inf")}, r"false_rate must be a finite number >= 0 \[1/s\]"),
    ({"sensor_range": 0.0}, r"sensor_range must be a number > 0 \[m\]"),
])
def test_bad_sensor_parameters_are_usage_errors_with_units(kwargs, message):
    with pytest.raises(UsageError, match=message):
        make_task("foraging", **kwargs)


def _forage(steps: int = 1200, **params) -> tuple[int, int]:
    """(deliveries, state entries) summed over seeds 0-2 of a 4-robot foraging run."""
    delivered = visits = 0
    for seed in range(3):
        sim = make_task("foraging", robots=4, seed=seed, **params)
        for _ in range(steps):
            sim.step()
        delivered += sum(sim.delivered.values())
        visits += sum(sim.state_visits().values())
    return delivered, visits


def test_each_model_changes_foraging_where_it_should():
    perfect, perfect_visits = _forage()
    fresh, _ = _forage(sensor_noise=1.0)  # seeds 0-2: 70 perfect, 64 fresh, 41 correlated
    correlated, _ = _forage(sensor_noise=1.0, noise_tau=30.0)
    assert fresh >= 0.8 * perfect  # 1 m of fresh noise averages out (issue 32: "barely matters")
    assert correlated <= 0.8 * fresh  # the same 1 m drifting over 30 s misleads
    assert _forage(sensor_bias=0.5)[0] <= 0.7 * perfect
    assert _forage(sensor_range=1.0)[0] < perfect
    assert _forage(miss_prob=0.5)[1] >= 5 * perfect_visits  # ACQUIRE <-> WANDER at every miss
    assert _forage(false_rate=1.0)[1] >= 2 * perfect_visits  # chasing phantoms


def test_perfect_sensors_leave_the_run_bit_identical_to_the_default():
    a = make_task("foraging", robots=4, seed=1)
    b = make_task("foraging", robots=4, seed=1, miss_prob=0.0, false_rate=0.0, sensor_bias=0.0,
                  noise_tau=3.0)  # a correlation time without noise draws nothing
    for _ in range(200):
        a.step()
        b.step()
    assert np.array_equal(a.pos, b.pos) and a.trace == b.trace


def test_a_biased_ball_sensor_spoils_soccer_kicks():
    def kicks(**params) -> int:
        total = 0
        for seed in range(2):
            sim = make_task("soccer", seed=seed, **params)
            for _ in range(600):
                sim.step()
            total += sum(sim.metrics()["kicks"].values())
        return total

    assert kicks(sensor_bias=0.2) <= kicks() / 2  # a 0.2 m offset misses a 0.02 m ball
