"""Desired trajectories ``x_1d(t)`` and their first two derivatives.

The paper's references, eqs. (78) and (79), are sinusoids on every axis::

    θ_id = 0.2 sin(2t),    x_d = y_d = z_d = sin(πt).

A reference axis is ``offset + amplitude · sin(frequency · t + phase)``. The six
axes (roll, pitch, yaw, x, y, z) are packed as one ``(4, 6)`` array of rows
amplitude, frequency (rad/s), phase (rad), offset.
"""
import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy")
def sinusoid_1(t, a, w, phi, c):
    """Value, rate and acceleration of ``c + A sin(ωt + φ)`` at ``t`` (``A = 0``: no ``sin``)."""
    if a == 0.0:
        return c, 0.0, 0.0
    s = np.sin(w * t + phi)
    co = np.cos(w * t + phi)
    return c + a * s, a * w * co, -a * w * w * s


@njit(cache=True, error_model="numpy")
def sinusoid_axes(t, v, table, j):
    """:func:`sinusoid_1` of the axes ``j, j+1, j+2`` of a (4, 6) table stored row-major at
    ``v[table:]`` (as in the parameter vector): value, rate and acceleration, three 3-tuples."""
    v0, r0, a0 = sinusoid_1(t, v[table + j], v[table + 6 + j], v[table + 12 + j],
                            v[table + 18 + j])
    v1, r1, a1 = sinusoid_1(t, v[table + j + 1], v[table + 7 + j], v[table + 13 + j],
                            v[table + 19 + j])
    v2, r2, a2 = sinusoid_1(t, v[table + j + 2], v[table + 8 + j], v[table + 14 + j],
                            v[table + 20 + j])
    return (v0, v1, v2), (r0, r1, r2), (a0, a1, a2)


@njit(cache=True, error_model="numpy")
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
    n = table.shape[1]
    value, rate, acceleration = np.empty(n), np.empty(n), np.empty(n)
    for j in range(n):
        value[j], rate[j], acceleration[j] = sinusoid_1(t, table[0, j], table[1, j], table[2, j],
                                                        table[3, j])
    return value, rate, acceleration


@njit(cache=True, error_model="numpy")
def sinusoid_samples(times, table):
    """:func:`sinusoid` at each of ``times``: value, rate and acceleration, shape
    ``(3, len(times), n)``."""
    out = np.empty((3, times.shape[0], table.shape[1]))
    for i in range(times.shape[0]):
        for j in range(table.shape[1]):
            out[0, i, j], out[1, i, j], out[2, i, j] = sinusoid_1(
                times[i], table[0, j], table[1, j], table[2, j], table[3, j])
    return out
