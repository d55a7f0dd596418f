"""The Ge & Cui fields against hand-computed values, the saturated case, and lag-free tracking."""

import numpy as np
import pytest

from fsmlang.sim.fields import (
    attractive_force,
    neighbour_radius,
    repulsive_force,
    repulsive_potential,
    stopping_distance,
)


def test_attractive_pd_case_by_hand():
    # p_tar - p = (3, 4), |.| = 5: F1 = 2*0.5*5*(0.6, 0.8) = (3, 4); v_tar - v = (-1, 0): F2 = 2*0.7*1*(-1, 0)
    f = attractive_force(np.array([[0.0, 0.0]]), np.array([[1.0, 0.0]]), np.array([[3.0, 4.0]]),
                         np.array([[0.0, 0.0]]), alpha_p=0.5, alpha_v=0.7)
    assert f == pytest.approx(np.array([[1.6, 4.0]]))


def test_attractive_general_exponents_by_hand():
    # m = 3: 3*0.2*5^2 = 15 along (0.6, 0.8); n = 1.5: 1.5*0.4*4^0.5 = 1.2 along (0, -1)
    f = attractive_force(np.array([[0.0, 0.0]]), np.array([[0.0, 4.0]]), np.array([[3.0, 4.0]]),
                         np.array([[0.0, 0.0]]), alpha_p=0.2, alpha_v=0.4, m=3.0, n=1.5)
    assert f == pytest.approx(np.array([[9.0, 10.8]]))


def test_attractive_zero_distance_is_zero_even_for_small_exponents():
    f = attractive_force(np.zeros((1, 2)), np.zeros((1, 2)), np.zeros((1, 2)), np.zeros((1, 2)),
                         1.0, 1.0, m=0.5, n=0.5)
    assert np.all(f == 0.0)


def test_attractive_rejects_non_positive_parameters():
    with pytest.raises(ValueError):
        attractive_force(np.zeros((1, 2)), np.zeros((1, 2)), np.ones((1, 2)), np.zeros((1, 2)), 1.0, 0.0)


def _rep(rho_s, v=(1.0, 1.0)):
    return repulsive_force(np.array([[0.0, 0.0]]), np.array([v]), np.array([[2.0, 0.0]]),
                           np.zeros((1, 2)), np.array([rho_s]), eta=1.0, rho_0=2.0, a_max=1.0)


def test_repulsive_both_components_by_hand():
    # n_RO = (1, 0), v_RO = 1, rho_m = 1/(2*1) = 0.5, rho_s - rho_m = 1.0 < rho_0 = 2
    # F_rep1 = -1/1^2 * (1 + 1/1) * (1, 0) = (-2, 0)
    # F_rep2 = 1*1*(v_rel - v_RO n_RO) / (1.5*1*1^2) = (0, 1)/1.5
    r = _rep(1.5)
    assert r.force == pytest.approx(np.array([[-2.0, 2.0 / 3.0]]))
    assert not r.unavoidable.any()
    assert repulsive_potential(1.5, 1.0, 1.0, 2.0, 1.0) == pytest.approx(0.5)


def test_stopping_distance_has_the_half():
    assert stopping_distance(np.array([2.0]), 1.0) == pytest.approx([2.0])  # v^2/(2a), not v^2/a


def test_repulsion_zero_when_receding_or_out_of_range():
    assert np.all(_rep(1.5, v=(-1.0, 0.3)).force == 0.0)
    assert np.all(_rep(2.6).force == 0.0)  # rho_s - rho_m = 2.1 >= rho_0


def test_repulsion_reaches_beyond_rho_0_for_fast_approach():
    # rho_s = 2.3 > rho_0 = 2, but v_RO = 2 gives rho_m = 2 and rho_s - rho_m = 0.3 < rho_0
    r = _rep(2.3, v=(2.0, 0.0))
    assert r.force[0, 0] < 0
    assert 2.3 <= neighbour_radius(2.0, 2.0, 1.0) == pytest.approx(4.0)


def test_collision_unavoidable_saturates_and_is_flagged():
    r = _rep(0.4)  # rho_s < rho_m = 0.5
    assert r.unavoidable.tolist() == [True]
    assert r.force == pytest.approx(np.array([[-1.0, 0.0]]))  # full braking, a_max away
    assert np.isinf(repulsive_potential(0.4, 1.0, 1.0, 2.0, 1.0))
    r = _rep(-0.1)  # overlapping and closing
    assert np.all(np.isfinite(r.force)) and r.unavoidable.all()


def test_vectorised_rows_agree_with_single_rows():
    rng = np.random.default_rng(5)
    p, v, q, w = (rng.normal(size=(50, 2)) for _ in range(4))
    rho = rng.uniform(-0.2, 3.0, 50)
    many = repulsive_force(p, v, q, w, rho, 0.3, 1.0, 0.8).force
    one = np.concatenate([repulsive_force(p[k:k + 1], v[k:k + 1], q[k:k + 1], w[k:k + 1],
                                          rho[k:k + 1], 0.3, 1.0, 0.8).force for k in range(50)])
    assert np.allclose(many, one) and np.all(np.isfinite(many))


def _track(use_target_velocity: bool) -> float:
    """Distance by which a PD-attracted point trails a target moving at 0.3 m/s after 60 s."""
    dt, v_t = 0.02, np.array([[0.3, 0.0]])
    p, v, target = np.zeros((1, 2)), np.zeros((1, 2)), np.zeros((1, 2))
    for _ in range(3000):
        f = attractive_force(p, v, target, v_t if use_target_velocity else np.zeros((1, 2)), 1.0, 1.0)
        v = v + f * dt
        p = p + v * dt
        target = target + v_t * dt
    return float(np.linalg.norm(target - p))


def test_velocity_term_tracks_a_moving_target_without_lag():
    assert _track(True) < 1e-3
    assert _track(False) > 0.2  # without the target's velocity it lags by alpha_v*v/alpha_p = 0.3
