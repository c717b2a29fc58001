"""Kinematic identities of eqs. (1)–(2) on random states."""
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from fwmav.vehicle.attitude import coriolis_matrix, gyroscopic_matrix, inertia_matrix
from fwmav.vehicle.kinematics import (euler_rate_matrix, euler_rate_matrix_dot,
                                      rotation_body_from_inertial, rotation_inertial_from_body,
                                      skew)
from fwmav.vehicle.model import load_vehicle

rng = np.random.default_rng(20170)
ANGLES = [rng.uniform([-np.pi, -1.4, -np.pi], [np.pi, 1.4, np.pi]) for _ in range(25)]
RATES = [rng.normal(size=3) * 3 for _ in range(25)]
INERTIA = load_vehicle("hummingbird-robot").inertia


def scipy_r_ib(q):
    """Body-to-inertial rotation of the yaw–pitch–roll (Z–Y–X intrinsic) sequence."""
    return Rotation.from_euler("ZYX", [q[2], q[1], q[0]]).as_matrix()


@pytest.mark.parametrize("q", ANGLES)
def test_rotation_matrix_of_eq2_matches_scipy_zyx_sequence(q):
    np.testing.assert_allclose(rotation_inertial_from_body(q), scipy_r_ib(q), atol=1e-14)
    np.testing.assert_allclose(rotation_body_from_inertial(q), scipy_r_ib(q).T, atol=1e-14)


@pytest.mark.parametrize("q", ANGLES[:5])
def test_rotation_matrix_is_orthonormal_with_unit_determinant(q):
    r = rotation_body_from_inertial(q)
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-14)
    assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-14)


@pytest.mark.parametrize("q, dq", list(zip(ANGLES, RATES)))
def test_euler_rate_matrix_maps_angle_rates_to_body_rates(q, dq):
    # Body rates from the rotation itself: skew(w) = R_IB^T dR_IB/dt (central difference).
    h = 1e-6
    dr = (scipy_r_ib(q + h * dq) - scipy_r_ib(q - h * dq)) / (2 * h)
    w_skew = scipy_r_ib(q).T @ dr
    w = np.array([w_skew[2, 1], w_skew[0, 2], w_skew[1, 0]])
    np.testing.assert_allclose(euler_rate_matrix(q) @ dq, w, rtol=1e-7, atol=1e-8)


@pytest.mark.parametrize("q, dq", list(zip(ANGLES, RATES)))
def test_euler_rate_matrix_derivative_matches_finite_difference(q, dq):
    h = 1e-6
    fd = (euler_rate_matrix(q + h * dq) - euler_rate_matrix(q - h * dq)) / (2 * h)
    np.testing.assert_allclose(euler_rate_matrix_dot(q, dq), fd, atol=1e-8)


@pytest.mark.parametrize("q, dq", list(zip(ANGLES, RATES)))
def test_gyroscopic_matrix_satisfies_eq1_definition_of_L(q, dq):
    w = euler_rate_matrix(q) @ dq
    np.testing.assert_allclose(gyroscopic_matrix(INERTIA, q, dq) @ dq,
                               np.cross(w, INERTIA @ w), rtol=1e-12, atol=1e-20)


@pytest.mark.parametrize("q, dq", list(zip(ANGLES[:8], RATES[:8])))
def test_lagrangian_form_equals_euler_rigid_body_equation(q, dq):
    """M_r q̈ + C_r q̇ = I_p ẇ + w × I_p w for w = T q̇ (eq. 1)."""
    ddq = rng.normal(size=3)
    t, tdot = euler_rate_matrix(q), euler_rate_matrix_dot(q, dq)
    w, wdot = t @ dq, t @ ddq + tdot @ dq
    lhs = inertia_matrix(INERTIA, q) @ ddq + coriolis_matrix(INERTIA, q, dq) @ dq
    np.testing.assert_allclose(lhs, INERTIA @ wdot + np.cross(w, INERTIA @ w),
                               rtol=1e-12, atol=1e-18)


def test_skew_is_the_cross_product_matrix():
    a, b = rng.normal(size=3), rng.normal(size=3)
    np.testing.assert_allclose(skew(a) @ b, np.cross(a, b), atol=1e-15)


def test_euler_rate_matrix_is_singular_at_pitch_ninety_degrees():
    assert abs(np.linalg.det(euler_rate_matrix(np.array([0.3, np.pi / 2, 0.1])))) < 1e-15
