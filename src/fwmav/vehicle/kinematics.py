"""Euler-angle kinematics of the FWMAV body (paper Sec. III.A).

The attitude is the vector of Euler angles ``q_r = [θ1, θ2, θ3]`` (roll, pitch,
yaw) of the body frame (X_B, Y_B, Z_B) relative to the inertial frame
(X_0, Y_0, Z_0), in the yaw–pitch–roll (Z–Y–X) sequence that the rotation matrix
of eq. (2) encodes. All functions are compiled with numba and take plain arrays.

``T``, ``Ṫ`` and ``R`` are built from the sines and cosines of the angles. A right-hand
side needs all three at the same angles, so it takes ``trig = euler_trig(q)`` once and
builds them with the ``_t`` forms, which return tuples (:mod:`fwmav.linalg3`); the
plain functions are those forms turned into arrays.
"""
import numpy as np
from numba import njit

from ..linalg3 import skew as skew_t
from ..linalg3 import transpose


@njit(cache=True, error_model="numpy")
def euler_trig(q):
    """``(sin θ1, cos θ1, sin θ2, cos θ2, sin θ3, cos θ3)`` of the Euler angles ``q``."""
    return np.sin(q[0]), np.cos(q[0]), np.sin(q[1]), np.cos(q[1]), np.sin(q[2]), np.cos(q[2])


@njit(cache=True, error_model="numpy")
def euler_rate_matrix_t(trig):
    """``T(q_r)`` of eq. (1) as a matrix tuple (``trig`` from :func:`euler_trig`)."""
    s1, c1, s2, c2 = trig[0], trig[1], trig[2], trig[3]
    return (1.0, 0.0, -s2), (0.0, c1, c2 * s1), (0.0, -s1, c2 * c1)


@njit(cache=True, error_model="numpy")
def euler_rate_matrix_dot_t(trig, dq):
    """``Ṫ(q_r, q̇_r)`` as a matrix tuple (``trig`` from :func:`euler_trig`)."""
    s1, c1, s2, c2 = trig[0], trig[1], trig[2], trig[3]
    d1, d2 = dq[0], dq[1]
    return ((0.0, 0.0, -c2 * d2),
            (0.0, -s1 * d1, -s2 * d2 * s1 + c2 * c1 * d1),
            (0.0, -c1 * d1, -s2 * d2 * c1 - c2 * s1 * d1))


@njit(cache=True, error_model="numpy")
def rotation_body_from_inertial_t(trig):
    """``R_BI(q_r)`` of eq. (2) as a matrix tuple (``trig`` from :func:`euler_trig`)."""
    s1, c1, s2, c2, s3, c3 = trig
    return ((c2 * c3, c2 * s3, -s2),
            (s1 * s2 * c3 - c1 * s3, s1 * s2 * s3 + c1 * c3, s1 * c2),
            (c1 * s2 * c3 + s1 * s3, c1 * s2 * s3 - s1 * c3, c1 * c2))


@njit(cache=True, error_model="numpy")
def rotation_inertial_from_body_t(trig):
    """``R_IB(q_r) = R_BI(q_r)ᵀ`` as a matrix tuple (``trig`` from :func:`euler_trig`)."""
    return transpose(rotation_body_from_inertial_t(trig))


@njit(cache=True, error_model="numpy")
def skew(v):
    """Cross-product matrix: ``skew(a) @ b == np.cross(a, b)``."""
    return np.array(skew_t(v))


@njit(cache=True, error_model="numpy")
def euler_rate_matrix(q):
    """Matrix ``T(q_r)`` of eq. (1) mapping Euler-angle rates to body rates, ``w = T q̇_r``.

    Exactly as printed in the paper::

        T = [[1,  0,        -sin θ2        ],
             [0,  cos θ1,    cos θ2 sin θ1 ],
             [0, -sin θ1,    cos θ2 cos θ1 ]]

    It is singular at θ2 = ±π/2 (det T = cos θ2).
    """
    return np.array(euler_rate_matrix_t(euler_trig(q)))


@njit(cache=True, error_model="numpy")
def euler_rate_matrix_dot(q, dq):
    """Time derivative ``Ṫ(q_r, q̇_r)`` of the matrix of eq. (1)."""
    return np.array(euler_rate_matrix_dot_t(euler_trig(q), dq))


@njit(cache=True, error_model="numpy")
def rotation_body_from_inertial(q):
    """Rotation matrix ``R_BI(q_r)`` of eq. (2): inertial-frame vectors to body frame.

    ``R_BI = R_x(θ1) R_y(θ2) R_z(θ3)`` with the three factors exactly as printed
    (multiplied out here)::

        R_x = [[1, 0, 0], [0, c1, s1], [0, -s1, c1]]
        R_y = [[c2, 0, -s2], [0, 1, 0], [s2, 0, c2]]
        R_z = [[c3, s3, 0], [-s3, c3, 0], [0, 0, 1]]
    """
    return np.array(rotation_body_from_inertial_t(euler_trig(q)))


@njit(cache=True, error_model="numpy")
def rotation_inertial_from_body(q):
    """``R_IB(q_r) = R_BI(q_r)⁻¹`` of eq. (2); ``R_BI`` is orthogonal, so this is its transpose."""
    return np.array(rotation_inertial_from_body_t(euler_trig(q)))
