"""Disturbances ``D_r(t)`` (torques, N·m) and ``D_t(t)`` (forces, N) acting on the vehicle.

The paper's disturbance, eq. (80), is ``D_i = 10 sin(t)`` on every axis of both
loops. A disturbance axis is ``offset + amplitude · sin(frequency · t + phase)``,
packed like the references (see :mod:`fwmav.references`): a ``(4, 6)`` array for
roll, pitch, yaw, x, y, z.
"""
from numba import njit

from .references import sinusoid


@njit(cache=True)
def disturbance(t, table):
    """The disturbance vector at time ``t``: ``c + A sin(ωt + φ)`` per axis (eq. 80)."""
    return sinusoid(t, table)[0]
