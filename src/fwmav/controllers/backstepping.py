"""Backstepping error variables shared by every controller, eqs. (6)–(9) and (64)–(66).

    e_1 = x_1 − x_1d                  (6), (64)
    α_1 = ẋ_1d − K_1 e_1              (after 7), (after 65)
    e_2 = x_2 − α_1                   (7), (65)
    α̇_1 = ẍ_1d − K_1 (x_2 − ẋ_1d)     (from 8), (from 66)

``α̇_1`` is computed from the state and the reference alone (``ė_1 = x_2 − ẋ_1d``),
so no controller needs a differentiated signal. For the position loop ``K_1`` is
the paper's ``K3``.
"""
import numpy as np
from numba import njit

from ..linalg3 import mv, rows, sub


@njit(cache=True, error_model="numpy", inline="always")
def tracking_errors_t(x1, x2, x1d, dx1d, ddx1d, k1):
    """:func:`tracking_errors` on tuples (``k1`` a matrix tuple; vectors tuples or arrays)."""
    e1 = sub(x1, x1d)
    alpha = sub(dx1d, mv(k1, e1))
    e2 = sub(x2, alpha)
    dalpha = sub(ddx1d, mv(k1, sub(x2, dx1d)))
    return e1, e2, alpha, dalpha


@njit(cache=True, error_model="numpy")
def backstepping_law(pe1, ke2, d_hat, a, b):
    """``−P e_1 − K e_2 − D̂ + a + b`` per axis, summed left to right, as a tuple.

    The form shared by the laws (18), (24), (46) and (73), whose model terms ``a``, ``b``
    differ (e.g. ``C_r x_r2`` and ``M_r α̇_r1`` in (18)).
    """
    return (-pe1[0] - ke2[0] - d_hat[0] + a[0] + b[0],
            -pe1[1] - ke2[1] - d_hat[1] + a[1] + b[1],
            -pe1[2] - ke2[2] - d_hat[2] + a[2] + b[2])


@njit(cache=True, error_model="numpy")
def tracking_errors(x1, x2, x1d, dx1d, ddx1d, k1):
    """Error variables of eqs. (6)–(8) (attitude) or (64)–(66) (position).

    Parameters
    ----------
    x1, x2 : ndarray, shape (3,)
        Output and its rate (Euler angles and their rates, or position and velocity).
    x1d, dx1d, ddx1d : ndarray, shape (3,)
        Reference and its first two derivatives.
    k1 : ndarray, shape (3, 3)
        Gain ``K_1`` (attitude) or ``K_3`` (position).

    Returns
    -------
    e1, e2, alpha, dalpha : ndarray, shape (3,)
    """
    e1, e2, alpha, dalpha = tracking_errors_t(x1, x2, x1d, dx1d, ddx1d, rows(k1))
    return np.array(e1), np.array(e2), np.array(alpha), np.array(dalpha)
