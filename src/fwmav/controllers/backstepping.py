"""Backstepping error variables shared by every controller, eqs. (6)–(9) and (64)–(66).

    e_1 = x_1 − x_1d                  (6), (64)
    α_1 = ẋ_1d − K_1 e_1              (after 7), (after 65)
    e_2 = x_2 − α_1                   (7), (65)
    α̇_1 = ẍ_1d − K_1 (x_2 − ẋ_1d)     (from 8), (from 66)

``α̇_1`` is computed from the state and the reference alone (``ė_1 = x_2 − ẋ_1d``),
so no controller needs a differentiated signal. For the position loop ``K_1`` is
the paper's ``K3``.
"""
from numba import njit

from ..linalg3 import mv


@njit(cache=True)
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
    e1 = x1 - x1d
    alpha = dx1d - mv(k1, e1)
    e2 = x2 - alpha
    dalpha = ddx1d - mv(k1, x2 - dx1d)
    return e1, e2, alpha, dalpha
