"""Attitude dynamics of the FWMAV in Lagrangian form, eqs. (1), (3)–(5).

    M_r(q_r) q̈_r + C_r(q_r, q̇_r) q̇_r = u_r + D_r                      (3)

with ``M_r = I_p T`` and ``C_r = I_p Ṫ + L`` where ``L q̇_r = (T q̇_r) × I_p (T q̇_r)``
(eq. 1). ``I_p`` is the full inertia tensor (products of inertia included) and
``u_r`` the body torque. Note that ``M_r = I_p T`` is not symmetric; see
docs/paper-notes.md for what this means for Property 1.
"""
import numpy as np
from numba import njit

from .kinematics import euler_rate_matrix, euler_rate_matrix_dot, skew
from ..linalg3 import inv3, mm, mv


@njit(cache=True)
def inertia_matrix(inertia, q):
    """``M_r(q_r) = I_p T(q_r)`` of eq. (1)."""
    return mm(inertia, euler_rate_matrix(q))


@njit(cache=True)
def gyroscopic_matrix(inertia, q, dq):
    """``L(q_r, q̇_r)`` of eq. (1), the choice ``L = skew(T q̇_r) I_p T``.

    It satisfies ``L q̇_r = (T q̇_r) × I_p (T q̇_r)`` as the paper requires.
    """
    t = euler_rate_matrix(q)
    return mm(mm(skew(mv(t, dq)), inertia), t)


@njit(cache=True)
def coriolis_matrix(inertia, q, dq):
    """``C_r(q_r, q̇_r) = I_p Ṫ + L`` of eq. (1)."""
    return mm(inertia, euler_rate_matrix_dot(q, dq)) + gyroscopic_matrix(inertia, q, dq)


@njit(cache=True)
def attitude_acceleration(inertia, q, dq, torque, disturbance):
    """``q̈_r = M_r⁻¹ [u_r − C_r q̇_r + D_r]``, eq. (5)."""
    rhs = torque - mv(coriolis_matrix(inertia, q, dq), dq) + disturbance
    return mv(inv3(inertia_matrix(inertia, q)), rhs)
