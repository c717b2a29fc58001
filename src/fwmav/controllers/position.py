"""Model-based position control with its disturbance observer, eqs. (64)–(73).

    u_t = R_IB(q_r)⁻¹ [−e_t1 − K_4 e_t2 − D̂_t + G_t + M_t α̇_t1]         (73)
    D̂_t = ê_t3 + K_d e_t2                                            (67)
    dê_t3/dt = −K_d M_t⁻¹ [R_IB(q_r) u_t + D̂_t − G_t − M_t α̇_t1]      (69)

with ``α_t1 = ẋ_t1d − K_3 e_t1`` (65). The paper's position gains are named
Kt3 = ``K_3``, Kt4 = ``K_4`` and K5 = ``K_d``. ``mass`` is the controller's
model of ``m`` (the true mass in the paper). As in the attitude loop, ``−e_t1`` is
weighted, ``−P_t e_t1`` (the paper: ``P_t = I``; see :mod:`.model_based`).
"""
import numpy as np
from numba import njit

from ..observers.disturbance import disturbance_estimate, disturbance_observer_rate
from ..vehicle.kinematics import rotation_inertial_from_body
from ..vehicle.position import gravity_vector
from .backstepping import tracking_errors
from ..linalg3 import mtv, mv


@njit(cache=True)
def position_control(x1, x2, x1d, dx1d, ddx1d, z, q_r, mass, gravity, k3, k4, k_obs, e1_weight):
    """Body-frame force (73) and observer rate (69).

    Parameters
    ----------
    x1, x2 : ndarray (3,)
        Position (m) and velocity (m/s) in the inertial frame.
    x1d, dx1d, ddx1d : ndarray (3,)
        Reference (79) and its derivatives.
    z : ndarray (3,)
        Observer state ``ê_t3``.
    q_r : ndarray (3,)
        Euler angles, for ``R_IB(q_r)``.
    mass, gravity : float
        Model of ``m`` (kg) and ``g`` (m/s²).
    k3, k4, k_obs : ndarray (3, 3)
        ``K_3``, ``K_4``, ``K_d``.
    e1_weight : ndarray (3, 3)
        ``P_t`` (the paper: ``I``).

    Returns
    -------
    u, dz, d_hat
        Force in body axes (N), ``dê_t3/dt``, ``D̂_t``.
    """
    e1, e2, alpha, dalpha = tracking_errors(x1, x2, x1d, dx1d, ddx1d, k3)
    d_hat = disturbance_estimate(z, k_obs, e2)                               # (67)
    g_t = gravity_vector(mass, gravity)
    r = rotation_inertial_from_body(q_r)
    u = mtv(r, -mv(e1_weight, e1) - mv(k4, e2) - d_hat + g_t + mass * dalpha)  # (73), R_IB⁻¹ = R_IBᵀ
    dz = disturbance_observer_rate(k_obs, np.eye(3) / mass, mv(r, u) - g_t, d_hat, dalpha)  # (69)
    return u, dz, d_hat
