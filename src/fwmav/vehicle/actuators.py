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


# ---- the scenario's actuators as a component ---------------------------------------------

from ..components import Actuator, Param, State, compiled  # noqa: E402
from ..schema.realism import Actuators as ActuatorsTable  # noqa: E402


@compiled
def first_order(t, x, trig, u, lag, lag_rate, dead_zone, limit, time_constant, applied):
    """Dead zone, saturation and first-order lag of each axis (:func:`actuator_1`): the
    applied torques and forces; the lag states' rates into ``lag_rate``."""
    has_lag = lag.size > 0
    for i in range(6):
        applied[i], rate = actuator_1(u[i], dead_zone[i], limit[i], time_constant[i], has_lag,
                                      lag[i] if has_lag else 0.0)
        if has_lag:
            lag_rate[i] = rate
    return (applied[0], applied[1], applied[2]), (applied[3], applied[4], applied[5])


class FirstOrder(Actuator):
    """The scenario's ``[actuators]``: dead zone, saturation, first-order lag per axis.

    The lag states exist only when some axis has a lag (``lagged`` is 6, else 0); they
    start in steady state at the first command (:meth:`settle`).
    """
    name = "first-order"
    Table = ActuatorsTable
    states = {"lag": State("lagged", "applied inputs u_a of the lag", "N m, N")}
    parameters = {"dead_zone": Param(6, "dead-zone half-widths", "N m, N"),
                  "limit": Param(6, "saturation limits; inf: none", "N m, N"),
                  "time_constant": Param(6, "lag time constants; 0: no lag", "s")}
    scratch = {"applied": Param(6, "the applied inputs", "N m, N")}
    update = first_order

    @classmethod
    def dims(cls, table, context):
        return {"lagged": 6 if cls._shaped(table).has_lag else 0}

    @classmethod
    def values(cls, table, context):
        a = cls._shaped(table)
        return {"dead_zone": a.dead_zone, "limit": a.limit, "time_constant": a.lag}

    @classmethod
    def settle(cls, table, context, values, command):
        """A lag starts at the shaped first command: in steady state."""
        if not cls._shaped(table).has_lag:
            return None
        shaped = np.sign(command) * np.maximum(np.abs(command) - values["dead_zone"], 0.0)
        return {"lag": np.clip(shaped, -values["limit"], values["limit"])}

    @staticmethod
    def _shaped(table):
        from ..scenarios.realism import actuators_from
        return actuators_from(table)
