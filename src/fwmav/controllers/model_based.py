"""Model-based attitude control with the nonlinear disturbance observer, eqs. (10)–(18).

    u_r0 = −e_r1 − K_2 e_r2 − D̂_r + C_r(x_r1, x_r2) x_r2 + M_r(x_r1) α̇_r1      (18)

with the true ``M_r``, ``C_r`` of the vehicle (eq. 1) and the observer (12)–(13).

``−e_r1`` is the term that cancels the cross term ``e_r1ᵀ e_r2`` of ``V̇`` for
``V = ½ e_r1ᵀ e_r1 + ½ e_r2ᵀ M_r e_r2``. fwmav writes it ``−P e_r1`` with a symmetric
positive-definite weight ``P`` (``V = ½ e_r1ᵀ P e_r1 + …``; the paper: ``P = I``),
because on an insect-scale vehicle the unit weight alone sets a stiffness of
1 N·m/rad, i.e. ``ω ≈ (1/I_p)^½ ≈ 500 rad/s`` (docs/paper-notes.md).
"""
import numpy as np
from numba import njit

from ..observers.disturbance import disturbance_estimate_t, disturbance_observer_rate_t
from ..vehicle.attitude import coriolis_matrix_t
from ..vehicle.kinematics import euler_rate_matrix_dot_t, euler_rate_matrix_t, euler_trig
from .backstepping import backstepping_law, tracking_errors_t
from ..linalg3 import inv3, mm, mv, rows, sub


@njit(cache=True, error_model="numpy", inline="always")
def model_based_attitude_t(x1, x2, x1d, dx1d, ddx1d, z, trig, inertia, k1, k2, k_obs,
                           e1_weight):
    """:func:`model_based_attitude` on tuples: ``(u, dz, d_hat)``.

    ``trig`` holds the sines and cosines of ``x1``
    (:func:`~fwmav.vehicle.kinematics.euler_trig`); the matrices are tuples.
    """
    e1, e2, alpha, dalpha = tracking_errors_t(x1, x2, x1d, dx1d, ddx1d, k1)
    t = euler_rate_matrix_t(trig)
    m = mm(inertia, t)                                                      # M_r = I_p T
    cx2 = mv(coriolis_matrix_t(inertia, t, euler_rate_matrix_dot_t(trig, x2), x2), x2)
    d_hat = disturbance_estimate_t(z, k_obs, e2)                            # (13)
    u = backstepping_law(mv(e1_weight, e1), mv(k2, e2), d_hat, cx2, mv(m, dalpha))   # (18)
    dz = disturbance_observer_rate_t(k_obs, inv3(m), sub(u, cx2), d_hat, dalpha)    # (12)
    return u, dz, d_hat


@njit(cache=True, error_model="numpy")
def model_based_attitude(x1, x2, x1d, dx1d, ddx1d, z, inertia, k1, k2, k_obs, e1_weight):
    """Torque (18) and observer rate (12).

    Parameters
    ----------
    x1, x2 : ndarray (3,)
        Euler angles (rad) and their rates (rad/s).
    x1d, dx1d, ddx1d : ndarray (3,)
        Reference (78) and its derivatives.
    z : ndarray (3,)
        Observer state ``ê_r3``.
    inertia : ndarray (3, 3)
        ``I_p`` used by the model (the true one in the paper).
    k1, k2, k_obs : ndarray (3, 3)
        Gains ``K_1``, ``K_2`` and the observer gain ``K``.
    e1_weight : ndarray (3, 3)
        Weight ``P`` of ``−P e_r1`` (the paper: ``I``).

    Returns
    -------
    u : ndarray (3,)
        Body torque, N·m.
    dz : ndarray (3,)
        ``dê_r3/dt``.
    d_hat : ndarray (3,)
        Disturbance estimate ``D̂_r`` (13).
    """
    u, dz, d_hat = model_based_attitude_t(x1, x2, x1d, dx1d, ddx1d, z, euler_trig(x1),
                                          rows(inertia), rows(k1), rows(k2), rows(k_obs),
                                          rows(e1_weight))
    return np.array(u), np.array(dz), np.array(d_hat)
