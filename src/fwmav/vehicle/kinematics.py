"""Euler-angle kinematics of the FWMAV body (paper Sec. III.A).

The attitude is the vector of Euler angles ``q_r = [θ1, θ2, θ3]`` (roll, pitch,
yaw) of the body frame (X_B, Y_B, Z_B) relative to the inertial frame
(X_0, Y_0, Z_0), in the yaw–pitch–roll (Z–Y–X) sequence that the rotation matrix
of eq. (2) encodes. All functions are compiled with numba and take plain arrays.
"""
import numpy as np
from numba import njit



@njit(cache=True)
def skew(v):
    """Cross-product matrix: ``skew(a) @ b == np.cross(a, b)``."""
    m = np.empty((3, 3))
    m[0, 0], m[0, 1], m[0, 2] = 0.0, -v[2], v[1]
    m[1, 0], m[1, 1], m[1, 2] = v[2], 0.0, -v[0]
    m[2, 0], m[2, 1], m[2, 2] = -v[1], v[0], 0.0
    return m


@njit(cache=True)
def euler_rate_matrix(q):
    """Matrix ``T(q_r)`` of eq. (1) mapping Euler-angle rates to body rates, ``w = T q̇_r``.

    Exactly as printed in the paper::

        T = [[1,  0,        -sin θ2        ],
             [0,  cos θ1,    cos θ2 sin θ1 ],
             [0, -sin θ1,    cos θ2 cos θ1 ]]

    It is singular at θ2 = ±π/2 (det T = cos θ2).
    """
    s1, c1 = np.sin(q[0]), np.cos(q[0])
    s2, c2 = np.sin(q[1]), np.cos(q[1])
    m = np.empty((3, 3))
    m[0, 0], m[0, 1], m[0, 2] = 1.0, 0.0, -s2
    m[1, 0], m[1, 1], m[1, 2] = 0.0, c1, c2 * s1
    m[2, 0], m[2, 1], m[2, 2] = 0.0, -s1, c2 * c1
    return m


@njit(cache=True)
def euler_rate_matrix_dot(q, dq):
    """Time derivative ``Ṫ(q_r, q̇_r)`` of the matrix of eq. (1)."""
    s1, c1 = np.sin(q[0]), np.cos(q[0])
    s2, c2 = np.sin(q[1]), np.cos(q[1])
    d1, d2 = dq[0], dq[1]
    m = np.empty((3, 3))
    m[0, 0], m[0, 1], m[0, 2] = 0.0, 0.0, -c2 * d2
    m[1, 0], m[1, 1], m[1, 2] = 0.0, -s1 * d1, -s2 * d2 * s1 + c2 * c1 * d1
    m[2, 0], m[2, 1], m[2, 2] = 0.0, -c1 * d1, -s2 * d2 * c1 - c2 * s1 * d1
    return m


@njit(cache=True)
def rotation_body_from_inertial(q):
    """Rotation matrix ``R_BI(q_r)`` of eq. (2): inertial-frame vectors to body frame.

    ``R_BI = R_x(θ1) R_y(θ2) R_z(θ3)`` with the three factors exactly as printed
    (multiplied out here)::

        R_x = [[1, 0, 0], [0, c1, s1], [0, -s1, c1]]
        R_y = [[c2, 0, -s2], [0, 1, 0], [s2, 0, c2]]
        R_z = [[c3, s3, 0], [-s3, c3, 0], [0, 0, 1]]
    """
    s1, c1 = np.sin(q[0]), np.cos(q[0])
    s2, c2 = np.sin(q[1]), np.cos(q[1])
    s3, c3 = np.sin(q[2]), np.cos(q[2])
    m = np.empty((3, 3))
    m[0, 0], m[0, 1], m[0, 2] = c2 * c3, c2 * s3, -s2
    m[1, 0], m[1, 1], m[1, 2] = s1 * s2 * c3 - c1 * s3, s1 * s2 * s3 + c1 * c3, s1 * c2
    m[2, 0], m[2, 1], m[2, 2] = c1 * s2 * c3 + s1 * s3, c1 * s2 * s3 - s1 * c3, c1 * c2
    return m


@njit(cache=True)
def rotation_inertial_from_body(q):
    """``R_IB(q_r) = R_BI(q_r)⁻¹`` of eq. (2); ``R_BI`` is orthogonal, so this is its transpose."""
    return rotation_body_from_inertial(q).T.copy()
