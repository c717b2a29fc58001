"""Position dynamics of the FWMAV, eqs. (61)–(63).

    M_t q̈_t + G_t = R_IB(q_r) u_t + D_t                                 (61)

with ``M_t = m I₃`` and ``G_t = [0, 0, −m g]``. As printed, gravity enters as
``−G_t = +m g`` along the third inertial axis: the inertial z axis points down
(north–east–down convention). ``u_t`` is the force in the body frame; the
attitude couples into this loop through ``R_IB(q_r)``.
"""
import numpy as np
from numba import njit

from .kinematics import euler_trig, rotation_inertial_from_body_t
from ..linalg3 import add, mv, sub


@njit(cache=True, error_model="numpy")
def gravity_vector_t(mass, gravity):
    """``G_t = (0, 0, −m g)`` of eq. (61) as a tuple."""
    return 0.0, 0.0, -mass * gravity


@njit(cache=True, error_model="numpy")
def gravity_vector(mass, gravity):
    """``G_t = [0, 0, −m g]`` of eq. (61)."""
    return np.array(gravity_vector_t(mass, gravity))


@njit(cache=True, error_model="numpy")
def position_acceleration_t(mass, gravity, trig, force, disturbance):
    """``q̈_t = M_t⁻¹ [R_IB(q_r) u_t + D_t − G_t]``, eq. (63), on tuples.

    ``trig`` from :func:`~fwmav.vehicle.kinematics.euler_trig`; returns a tuple.
    """
    f = sub(add(mv(rotation_inertial_from_body_t(trig), force), disturbance),
            gravity_vector_t(mass, gravity))
    return f[0] / mass, f[1] / mass, f[2] / mass


@njit(cache=True, error_model="numpy")
def position_acceleration(mass, gravity, q, force, disturbance):
    """``q̈_t = M_t⁻¹ [R_IB(q_r) u_t + D_t − G_t]``, eq. (63)."""
    return np.array(position_acceleration_t(mass, gravity, euler_trig(q), force, disturbance))
