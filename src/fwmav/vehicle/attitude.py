"""Attitude dynamics of the FWMAV in Lagrangian form, eqs. (1), (3)–(5).

    M_r(q_r) q̈_r + C_r(q_r, q̇_r) q̇_r = u_r + D_r                      (3)

with ``M_r = I_p T`` and ``C_r = I_p Ṫ + L`` where ``L q̇_r = (T q̇_r) × I_p (T q̇_r)``
(eq. 1). ``I_p`` is the full inertia tensor (products of inertia included) and
``u_r`` the body torque. Note that ``M_r = I_p T`` is not symmetric; see
docs/paper-notes.md for what this means for Property 1.

The ``_t`` forms compute on tuples (:mod:`fwmav.linalg3`) from ``T``, ``Ṫ`` or the sines
and cosines of the angles (``trig``, :func:`fwmav.vehicle.kinematics.euler_trig`), so
that a right-hand side computes those once and allocates nothing; the plain functions
take and return arrays.
"""
import numpy as np
from numba import njit

from .kinematics import euler_rate_matrix_dot_t, euler_rate_matrix_t, euler_trig
from ..linalg3 import add, inv3, madd, mm, mv, rows, skew, sub


@njit(cache=True, error_model="numpy", inline="always")
def gyroscopic_matrix_t(inertia, t, dq):
    """``L = skew(T q̇_r) I_p T`` of eq. (1) from ``T``; tuples in and out."""
    return mm(mm(skew(mv(t, dq)), inertia), t)


@njit(cache=True, error_model="numpy", inline="always")
def coriolis_matrix_t(inertia, t, t_dot, dq):
    """``C_r = I_p Ṫ + L`` of eq. (1) from ``T`` and ``Ṫ``; tuples in and out."""
    return madd(mm(inertia, t_dot), gyroscopic_matrix_t(inertia, t, dq))


@njit(cache=True, error_model="numpy", inline="always")
def attitude_acceleration_t(inertia, trig, dq, torque, disturbance):
    """``q̈_r = M_r⁻¹ [u_r − C_r q̇_r + D_r]``, eq. (5), on tuples.

    ``inertia`` a matrix tuple, ``trig`` from :func:`~fwmav.vehicle.kinematics.euler_trig`,
    the vectors tuples or arrays; returns a tuple.
    """
    t = euler_rate_matrix_t(trig)
    c = coriolis_matrix_t(inertia, t, euler_rate_matrix_dot_t(trig, dq), dq)
    rhs = add(sub(torque, mv(c, dq)), disturbance)
    return mv(inv3(mm(inertia, t)), rhs)                    # M_r = I_p T


@njit(cache=True, error_model="numpy")
def inertia_matrix(inertia, q):
    """``M_r(q_r) = I_p T(q_r)`` of eq. (1)."""
    return np.array(mm(rows(inertia), euler_rate_matrix_t(euler_trig(q))))


@njit(cache=True, error_model="numpy")
def gyroscopic_matrix(inertia, q, dq):
    """``L(q_r, q̇_r)`` of eq. (1), the choice ``L = skew(T q̇_r) I_p T``.

    It satisfies ``L q̇_r = (T q̇_r) × I_p (T q̇_r)`` as the paper requires.
    """
    return np.array(gyroscopic_matrix_t(rows(inertia), euler_rate_matrix_t(euler_trig(q)), dq))


@njit(cache=True, error_model="numpy")
def coriolis_matrix(inertia, q, dq):
    """``C_r(q_r, q̇_r) = I_p Ṫ + L`` of eq. (1)."""
    trig = euler_trig(q)
    return np.array(coriolis_matrix_t(rows(inertia), euler_rate_matrix_t(trig),
                                      euler_rate_matrix_dot_t(trig, dq), dq))


@njit(cache=True, error_model="numpy")
def attitude_acceleration(inertia, q, dq, torque, disturbance):
    """``q̈_r = M_r⁻¹ [u_r − C_r q̇_r + D_r]``, eq. (5)."""
    return np.array(attitude_acceleration_t(rows(inertia), euler_trig(q), dq, torque,
                                            disturbance))
