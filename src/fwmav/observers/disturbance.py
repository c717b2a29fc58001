"""The nonlinear disturbance observer, written once for every loop.

With the auxiliary variable ``e_3 = D − Γ(e_2)``, ``Γ(e_2) = K e_2`` (eq. 10), the
estimate is

    D̂ = ê_3 + K e_2                                            (13), (67)

and the observer state ``ê_3`` evolves as

    dê_3/dt = −K M⁻¹ [τ + D̂] + K a                             (12), (29), (50), (69)

where ``M ė_2 = τ + D − M a`` is the loop's model of the error dynamics:

- model-based attitude loop (12): ``M = M_r``, ``τ = u_r − C_r x_r2``, ``a = α̇_r1``;
- NN attitude loops (29), (50): ``M = M_0``, ``τ = u_r − C_0 x_r2`` (or with
  ``x̂_r2``), ``a = 0`` (the paper puts ``M_r α̇_r1`` into the network's target, eq. 25);
- position loop (69): ``M = M_t``, ``τ = R_IB u_t − G_t``, ``a = α̇_t1``.

Then ``dD̂/dt = K M⁻¹ (D − D̂)`` up to what the model omits (eq. 15, 30, 70).
"""
import numpy as np
from numba import njit

from ..linalg3 import add, mv, neg, rows


@njit(cache=True, error_model="numpy")
def disturbance_estimate_t(z, gain, e2):
    """``D̂ = ê_3 + K e_2``, eqs. (13) and (67), as a tuple (``gain`` a matrix tuple)."""
    return add(z, mv(gain, e2))


@njit(cache=True, error_model="numpy")
def disturbance_observer_rate_t(gain, m_inv, tau, d_hat, a):
    """``dê_3/dt = −K M⁻¹ (τ + D̂) + K a`` as a tuple (matrices as tuples)."""
    return add(neg(mv(gain, mv(m_inv, add(tau, d_hat)))), mv(gain, a))


@njit(cache=True, error_model="numpy")
def disturbance_estimate(z, gain, e2):
    """``D̂ = ê_3 + K e_2``, eqs. (13) and (67)."""
    return np.array(disturbance_estimate_t(z, rows(gain), e2))


@njit(cache=True, error_model="numpy")
def disturbance_observer_rate(gain, m_inv, tau, d_hat, a):
    """``dê_3/dt = −K M⁻¹ (τ + D̂) + K a``, eqs. (12), (29), (50), (69)."""
    return np.array(disturbance_observer_rate_t(rows(gain), rows(m_inv), tau, d_hat, a))


def observer_start(gain, k1, x1, x2, x1d, dx1d, ddx1d):
    """The observer state ``ê_3(0) = −K e_2(0)`` for which ``D̂(0) = 0`` (13), (67).

    Plain NumPy, for building a run: ``e_2(0)`` from the initial state and reference.
    """
    from ..controllers.backstepping import tracking_errors
    _, e2, _, _ = tracking_errors(np.asarray(x1, float), np.asarray(x2, float),
                                  np.asarray(x1d, float), np.asarray(dx1d, float),
                                  np.asarray(ddx1d, float), np.asarray(k1, float))
    return -np.asarray(gain) @ e2
