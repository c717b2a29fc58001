"""Desired trajectories ``x_1d(t)`` and their first two derivatives.

The paper's references, eqs. (78) and (79), are sinusoids on every axis::

    θ_id = 0.2 sin(2t),    x_d = y_d = z_d = sin(πt).

A reference axis is ``offset + amplitude · sin(frequency · t + phase)``. The six
axes (roll, pitch, yaw, x, y, z) are packed as one ``(4, 6)`` array of rows
amplitude, frequency (rad/s), phase (rad), offset.
"""
import numpy as np
from numba import njit


@njit(cache=True)
def sinusoid(t, table):
    """Value, first and second derivative of ``c + A sin(ωt + φ)`` per column of ``table``.

    Parameters
    ----------
    t : float
        Time, s.
    table : ndarray, shape (4, n)
        Rows amplitude, angular frequency (rad/s), phase (rad), offset.

    Returns
    -------
    value, rate, acceleration : ndarray, shape (n,)
    """
    a, w, phi, c = table[0], table[1], table[2], table[3]
    s = np.sin(w * t + phi)
    co = np.cos(w * t + phi)
    return c + a * s, a * w * co, -a * w * w * s
