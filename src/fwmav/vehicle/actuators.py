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


@njit(cache=True, error_model="numpy")
def dead_zone_1(u, width):
    """Dead zone of one axis: ``0`` for ``|u| <= width``, else ``u − width sign(u)``."""
    if u > width:
        return u - width
    if u < -width:
        return u + width
    return 0.0


@njit(cache=True, error_model="numpy")
def saturate_1(u, limit):
    """``u`` clipped to ``[−limit, limit]``."""
    return min(max(u, -limit), limit)


@njit(cache=True, error_model="numpy")
def actuator_1(u_cmd, width, limit, tau, has_lag, lag_state):
    """Applied input and lag-state rate ``(u_a, u̇_a)`` of one axis.

    ``has_lag``: the scenario has lag states, ``lag_state`` is this axis' one (else
    ignored). Without a lag (``tau = 0`` or no states) the applied input is the shaped
    command and the rate 0.
    """
    u_sat = saturate_1(dead_zone_1(u_cmd, width), limit)
    if has_lag and tau > 0.0:
        return lag_state, (u_sat - lag_state) / tau
    return u_sat, 0.0


@njit(cache=True, error_model="numpy")
def dead_zone(u, width):
    """``0`` inside ``[−width, width]``, shifted by ``width`` outside (continuous)."""
    out = np.empty(u.size)
    for i in range(u.size):
        out[i] = dead_zone_1(u[i], width[i])
    return out


@njit(cache=True, error_model="numpy")
def saturate(u, limit):
    """``u`` clipped to ``[−limit, limit]`` per axis."""
    out = np.empty(u.size)
    for i in range(u.size):
        out[i] = saturate_1(u[i], limit[i])
    return out


@njit(cache=True, error_model="numpy")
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
    applied = np.empty(6)
    rate = np.empty(6)
    has_lag = lag_state.size > 0
    for i in range(6):
        state = lag_state[i] if has_lag else 0.0
        applied[i], rate[i] = actuator_1(u_cmd[i], width[i], limit[i], tau[i], has_lag, state)
    return applied, rate
