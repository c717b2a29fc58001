"""Output-feedback RBF neural-network attitude control, eqs. (42)–(51).

Only the Euler angles ``x_r1`` are measured. The high-gain observer (42)–(43)
estimates the rates ``x̂_r2 = π_2/ε``; the law is that of the full-state
controller with ``x_r2`` replaced by ``x̂_r2``:

    ê_r2 = x̂_r2 − α_r1                                                    (after 43)
    u_r2 = −e_r1 − K_2 ê_r2 − D̂_r + C_0(x_r1, x̂_r2) α_r1 + Ŵᵀ S(Ẑ)       (46)
    dŴ_i/dt = −Γ_i [S_i(Ẑ) ê_r2i + σ_i Ŵ_i]                               (47)
    dê_r3/dt = −K M_0⁻¹ (u_r2 − C_0(x_r1, x̂_r2) x̂_r2 + D̂_r),  D̂_r = ê_r3 + K ê_r2   (50)

:func:`nn_output_feedback_attitude` has no argument through which the true rates
could reach it: the closed loop passes it the angles and its own states only.
"""
import numpy as np
from numba import njit

from ..observers.high_gain import high_gain_observer_rate_t
from ..vehicle.kinematics import euler_trig
from .nn_full_state import nn_attitude_law_t
from ..linalg3 import rows


@njit(cache=True, error_model="numpy", inline="always")
def nn_output_feedback_attitude_t(x1, x1d, dx1d, ddx1d, z, pi1, xhat2, w, trig, inertia0, k1,
                                  k2, k_obs, centres, width, gamma, sigma, epsilon, lam,
                                  e1_weight, dw, s):
    """:func:`nn_output_feedback_attitude` on tuples: ``(u, dz, d_hat, dpi1, dxhat2)``.

    Writes ``dŴ/dt`` into ``dw``; arguments as in
    :func:`fwmav.controllers.nn_full_state.nn_attitude_law_t`.
    """
    u, dz, d_hat = nn_attitude_law_t(x1, xhat2, x1d, dx1d, ddx1d, z, w, trig, inertia0, k1, k2,
                                     k_obs, centres, width, gamma, sigma, e1_weight, dw, s)
    dpi1, dxhat2 = high_gain_observer_rate_t(pi1, xhat2, x1, epsilon, lam)   # (42)-(43)
    return u, dz, d_hat, dpi1, dxhat2


@njit(cache=True, error_model="numpy")
def nn_output_feedback_attitude(x1, x1d, dx1d, ddx1d, z, pi1, xhat2, w, inertia0, k1, k2,
                                k_obs, centres, width, gamma, sigma, epsilon, lam, e1_weight):
    """Torque (46), adaptive law (47), observer (50) and high-gain observer (42)–(43).

    Parameters
    ----------
    x1 : ndarray (3,)
        Measured Euler angles (the only measurement), rad.
    pi1, xhat2 : ndarray (3,)
        High-gain observer state ``(π_1, x̂_r2)``.
    epsilon, lam : float
        ``ε`` (s) and ``λ̄_1`` of (42)–(43).
    Other parameters as in :func:`fwmav.controllers.nn_full_state.nn_attitude_law`.

    Returns
    -------
    u, dz, dw, d_hat, dpi1, dxhat2
    """
    dw = np.empty_like(w)
    u, dz, d_hat, dpi1, dxhat2 = nn_output_feedback_attitude_t(
        x1, x1d, dx1d, ddx1d, z, pi1, xhat2, w, euler_trig(x1), rows(inertia0), rows(k1),
        rows(k2), rows(k_obs), centres, width, gamma, sigma, epsilon, lam, rows(e1_weight), dw,
        np.empty(centres.shape[0]))
    return np.array(u), np.array(dz), dw, np.array(d_hat), np.array(dpi1), np.array(dxhat2)
