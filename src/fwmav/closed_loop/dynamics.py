"""Plant + observers + controllers as one right-hand side ``ẋ = f(t, x, p)``.

:func:`plant` is the vehicle: the disturbances (80), the actuators and the attitude
and position dynamics (eqs. 5, 63). In the paper's continuous-time loop
(``evaluate_<kind>``) the controllers of :mod:`.control` read the true state and
command the plant directly; the compiled right-hand sides handed to the integrator
(:data:`RHS`) and the recorded signals (:func:`signals`) both call it, so what is
plotted is exactly what was integrated. In sampled-data runs the plant is driven by
the held command instead (:data:`rhs_held`, :mod:`.sampled`).
"""
import numpy as np
from numba import cfunc, njit

from ..disturbances import disturbance
from ..engine.integrate import GUARD_SIGNATURE, RHS_SIGNATURE
from ..vehicle.actuators import actuator_output
from ..vehicle.attitude import attitude_acceleration
from ..vehicle.position import position_acceleration
from .control import (control_model_based, control_nn_full_state, control_nn_output_feedback,
                      control_pd)
from .layout import (DQ, DQT, MODEL_BASED, NN_FULL_STATE, P_ACTUATOR, P_DEAD_ZONE,
                     P_DISTURBANCE, P_GRAVITY, P_GUSTS, P_HOLD, P_INERTIA, P_LAG, P_LIMIT,
                     P_MASS, P_PITCH_LIMIT, P_STATE_LIMIT, P_STEP_SIZE, P_STEP_TIME, PD,
                     PLANT_SIZE, Q, QT, gust_offset)

# reasons the guard stops a run (the integrator reports GUARD_BASE + reason)
PITCH_SINGULAR = 1     # |pitch| reached the limit: T(q) of eq. (1) is singular at ±90°
BLOW_UP = 2            # a plant state left the plausible range
CONTROLLER_DIVERGED = 3  # a controller state became non-finite (sampled-data runs)


@njit(cache=True)
def disturbance_at(t, p):
    """The true disturbance ``[D_r, D_t]`` at ``t`` (80), with the scenario's steps and gusts."""
    g0 = gust_offset(p)
    gusts = p[g0:g0 + 18 * int(p[P_GUSTS])].reshape((int(p[P_GUSTS]), 3, 6))
    return disturbance(t, p[P_DISTURBANCE:P_DISTURBANCE + 24].reshape((4, 6)),
                       p[P_STEP_TIME:P_STEP_TIME + 6], p[P_STEP_SIZE:P_STEP_SIZE + 6], gusts)


@njit(cache=True)
def plant(t, x, u_cmd, p, dx):
    """The vehicle driven by the commanded inputs: write the plant rates into ``dx``.

    Actuators (dead zone, saturation, lag; :mod:`fwmav.vehicle.actuators`), then the
    attitude (4)–(5) and position (62)–(63) dynamics under the disturbance. Returns
    the applied inputs and the disturbance.
    """
    a0 = int(p[P_ACTUATOR])
    lag_state = x[a0:a0 + 6] if a0 >= 0 else x[:0]
    u, rate = actuator_output(u_cmd, lag_state, p[P_DEAD_ZONE:P_DEAD_ZONE + 6],
                              p[P_LIMIT:P_LIMIT + 6], p[P_LAG:P_LAG + 6])
    if a0 >= 0:
        dx[a0:a0 + 6] = rate
    d = disturbance_at(t, p)
    q, dq = x[Q:Q + 3], x[DQ:DQ + 3]
    inertia = p[P_INERTIA:P_INERTIA + 9].reshape((3, 3))
    dx[Q:Q + 3] = dq                                                             # (4)
    dx[DQ:DQ + 3] = attitude_acceleration(inertia, q, dq, u[:3], d[:3])          # (5)
    dx[QT:QT + 3] = x[DQT:DQT + 3]                                               # (62)
    dx[DQT:DQT + 3] = position_acceleration(p[P_MASS], p[P_GRAVITY], q, u[3:], d[3:])  # (63)
    return u, d


@njit(cache=True)
def evaluate_pd(t, x, p, dx):
    """PD attitude (81) + position (73) on the true state: write ``ẋ`` into ``dx``.

    Returns ``(u_cmd, u_applied, D, D̂)``; ``D̂`` is NaN on the attitude axes (no observer).
    """
    u_cmd, d_hat = control_pd(t, x, x, p, dx)
    u, d = plant(t, x, u_cmd, p, dx)
    return u_cmd, u, d, d_hat


@njit(cache=True)
def evaluate_model_based(t, x, p, dx):
    """Model-based attitude (18) + observer (12) + position (73); see :func:`evaluate_pd`."""
    u_cmd, d_hat = control_model_based(t, x, x, p, dx)
    u, d = plant(t, x, u_cmd, p, dx)
    return u_cmd, u, d, d_hat


@njit(cache=True)
def evaluate_nn_full_state(t, x, p, dx):
    """Full-state NN attitude (24), (26), (29) + position (73); see :func:`evaluate_pd`."""
    u_cmd, d_hat = control_nn_full_state(t, x, x, p, dx)
    u, d = plant(t, x, u_cmd, p, dx)
    return u_cmd, u, d, d_hat


@njit(cache=True)
def evaluate_nn_output_feedback(t, x, p, dx):
    """Output-feedback NN attitude (42)–(50) + position (73); see :func:`evaluate_pd`.

    The attitude controller is handed the angles and its own states, never the rates
    (:func:`fwmav.closed_loop.control.control_nn_output_feedback`).
    """
    u_cmd, d_hat = control_nn_output_feedback(t, x, x, p, dx)
    u, d = plant(t, x, u_cmd, p, dx)
    return u_cmd, u, d, d_hat


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_pd(t, x, p):
    dx = np.zeros_like(x)
    evaluate_pd(t, x, p, dx)
    return dx


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_model_based(t, x, p):
    dx = np.zeros_like(x)
    evaluate_model_based(t, x, p, dx)
    return dx


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_nn_full_state(t, x, p):
    dx = np.zeros_like(x)
    evaluate_nn_full_state(t, x, p, dx)
    return dx


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_nn_output_feedback(t, x, p):
    dx = np.zeros_like(x)
    evaluate_nn_output_feedback(t, x, p, dx)
    return dx


RHS = (rhs_pd, rhs_model_based, rhs_nn_full_state, rhs_nn_output_feedback)


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_held(t, x, p):
    """The plant under the command held in ``p[P_HOLD:P_HOLD+6]``; controller states frozen."""
    dx = np.zeros_like(x)
    plant(t, x, p[P_HOLD:P_HOLD + 6], p, dx)
    return dx


@cfunc(GUARD_SIGNATURE, cache=True)
def guard(t, x, p):
    """Stop a run whose pitch nears the singularity of ``T`` or whose plant state blows up."""
    if abs(x[Q + 1]) >= p[P_PITCH_LIMIT]:
        return PITCH_SINGULAR
    for i in range(PLANT_SIZE):
        if abs(x[i]) > p[P_STATE_LIMIT]:
            return BLOW_UP
    return 0


@njit(cache=True)
def evaluate(kind, t, x, p, dx):
    """Dispatch to ``evaluate_<kind>`` by the integer code of :mod:`.layout`."""
    if kind == PD:
        return evaluate_pd(t, x, p, dx)
    if kind == MODEL_BASED:
        return evaluate_model_based(t, x, p, dx)
    if kind == NN_FULL_STATE:
        return evaluate_nn_full_state(t, x, p, dx)
    return evaluate_nn_output_feedback(t, x, p, dx)


@njit(cache=True)
def signals(kind, t, states, p):
    """Commanded and applied inputs, disturbances and estimates at each sample.

    Four arrays of shape ``(len(t), 6)``, NaN where the state is not finite.
    """
    n = t.shape[0]
    u_cmd = np.full((n, 6), np.nan)
    u = np.full((n, 6), np.nan)
    d = np.full((n, 6), np.nan)
    d_hat = np.full((n, 6), np.nan)
    dx = np.zeros(states.shape[1])
    for i in range(n):
        if np.all(np.isfinite(states[i])):
            u_cmd[i], u[i], d[i], d_hat[i] = evaluate(kind, t[i], states[i], p, dx)
    return u_cmd, u, d, d_hat
