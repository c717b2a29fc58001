"""Actuators between the commanded and the applied torques and forces.

The paper's introduction names dead zone and saturation as the practical problems of
FWMAV control; its simulations apply the commands exactly. Per input axis (roll,
pitch, yaw torques, then the three body forces) the command ``u_c`` passes

1. a dead zone of half-width ``δ``: ``0`` for ``|u_c| <= δ``, else ``u_c − δ sign(u_c)``;
2. a saturation at ``±ū``;
3. optionally a first-order lag ``τ u̇_a = u_sat − u_a`` whose state ``u_a`` is the
   applied input (``τ = 0``: no lag on that axis, ``u_a = u_sat``).

With the defaults (``δ = 0``, ``ū = inf``, no lag) the applied input is the command.
"""
import numpy as np
from numba import njit


@njit(cache=True)
def dead_zone(u, width):
    """``0`` inside ``[−width, width]``, shifted by ``width`` outside (continuous)."""
    out = np.empty(u.size)
    for i in range(u.size):
        if u[i] > width[i]:
            out[i] = u[i] - width[i]
        elif u[i] < -width[i]:
            out[i] = u[i] + width[i]
        else:
            out[i] = 0.0
    return out


@njit(cache=True)
def saturate(u, limit):
    """``u`` clipped to ``[−limit, limit]`` per axis."""
    out = np.empty(u.size)
    for i in range(u.size):
        out[i] = min(max(u[i], -limit[i]), limit[i])
    return out


@njit(cache=True)
def actuator_output(u_cmd, lag_state, width, limit, tau):
    """Applied inputs and the lag-state rates for commanded inputs ``u_cmd``.

    Parameters
    ----------
    u_cmd : ndarray (6,)
        Commanded torques and forces.
    lag_state : ndarray (6,) or empty
        Lag states ``u_a``; empty when the scenario has no lag.
    width, limit, tau : ndarray (6,)
        Dead-zone half-widths, saturation limits, lag time constants (s).

    Returns
    -------
    applied, rate : ndarray (6,)
        Applied inputs and ``u̇_a`` (zero where there is no lag or no lag state).
    """
    u_sat = saturate(dead_zone(u_cmd, width), limit)
    rate = np.zeros(6)
    if lag_state.size == 0:
        return u_sat, rate
    applied = np.empty(6)
    for i in range(6):
        if tau[i] > 0.0:
            applied[i] = lag_state[i]
            rate[i] = (u_sat[i] - lag_state[i]) / tau[i]
        else:
            applied[i] = u_sat[i]
    return applied, rate
