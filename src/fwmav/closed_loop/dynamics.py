"""Plant + observers + controllers as one right-hand side ``ẋ = f(t, x, p)``.

:func:`plant` is the vehicle: the disturbances (80), the actuators and the attitude
and position dynamics (eqs. 5, 63). In the paper's continuous-time loop
(``evaluate_<kind>_into``) the controllers of :mod:`.control` read the true state and
command the plant directly; the compiled right-hand sides handed to the integrator
(:func:`rhs`) and the recorded signals (:func:`signals`) both call it, so what is
plotted is exactly what was integrated. In sampled-data runs the plant is driven by
the held command instead (:func:`held_rhs`, :mod:`.sampled`).
"""
import functools

import numpy as np
from numba import cfunc, njit, types

from ..disturbances import disturbance_into, taylor_disturbance_into
from ..engine.common import GUARD_SIGNATURE, RHS_SIGNATURE
from ..linalg3 import load3, load33, store3
from ..status import GUARD_BASE, Outcome
from ..vehicle.actuators import actuator_1
from ..vehicle.attitude import attitude_acceleration_t
from ..vehicle.kinematics import euler_trig
from ..vehicle.position import position_acceleration_t
from .control import (SIG_D, SIG_D_HAT, SIG_U, SIG_U_CMD, SIGNALS, control_model_based_into,
                      control_nn_full_state_into, control_nn_output_feedback_into,
                      control_pd_into, control_work_size)
from .layout import (DQ, DQT, MODEL_BASED, NN_FULL_STATE, P_ACTUATOR, P_DEAD_ZONE,
                     P_DISTURBANCE, P_GRAVITY, P_GUSTS, P_HOLD, P_INERTIA, P_LAG, P_LIMIT,
                     P_MASS, P_PITCH_LIMIT, P_STATE_LIMIT, P_STEP_SIZE, P_STEP_TIME, P_TAYLOR,
                     P_TAYLOR_ORDER, P_TAYLOR_T0, PD,
                     PLANT_SIZE, Q, QT, gust_offset)

# reasons the guard stops a run (the integrator reports GUARD_BASE + reason; fwmav.status)
PITCH_SINGULAR = Outcome.PITCH_LIMIT - GUARD_BASE   # |pitch| reached the limit: T(q) of (1)
                                                   # is singular at ±90°
BLOW_UP = Outcome.STATE_LIMIT - GUARD_BASE          # a plant state left the plausible range
CONTROLLER_DIVERGED = Outcome.CONTROLLER_DIVERGED - GUARD_BASE   # a controller state became
                                                   # non-finite (sampled-data runs)


@njit(cache=True, error_model="numpy")
def plant_work_size(p):
    """Floats of scratch of :func:`plant_into` and of the Taylor coefficients of the
    disturbance (:func:`fwmav.disturbances.taylor_coefficients_into`): 30 per gust
    component."""
    return max(1, 30 * int(p[P_GUSTS]))


@njit(cache=True, error_model="numpy")
def work_size(p):
    """Floats of scratch for one evaluation (controller, then plant) with parameters ``p``."""
    return max(control_work_size(p), plant_work_size(p))


@njit(cache=True, error_model="numpy", inline="always")
def disturbance_at_into(t, p, out, work):
    """The true disturbance ``[D_r, D_t]`` at ``t`` (80), with the scenario's steps and gusts.

    Evaluated exactly, or from the Taylor polynomial set by a sampled-data run
    (``p[P_TAYLOR_ORDER] >= 0``, :mod:`.sampled`). ``work``: scratch of
    :func:`plant_work_size` floats.
    """
    order = int(p[P_TAYLOR_ORDER])
    if order >= 0:      # sampled-data runs: the polynomial about a recent sample instant
        return taylor_disturbance_into(t, p, P_TAYLOR, p[P_TAYLOR_T0], order, P_STEP_TIME,
                                       P_STEP_SIZE, out)
    return disturbance_into(t, p, P_DISTURBANCE, P_STEP_TIME, P_STEP_SIZE, gust_offset(p),
                            int(p[P_GUSTS]), out, work)


@njit(cache=True, error_model="numpy")
def disturbance_at(t, p):
    """The true disturbance ``[D_r, D_t]`` at ``t`` (80), with the scenario's steps and gusts."""
    return disturbance_at_into(t, p, np.empty(6), np.empty(plant_work_size(p)))


@njit(cache=True, error_model="numpy", inline="always")
def plant_into(t, x, trig, cmd, cmd_at, p, dx, sig, work):
    """The vehicle driven by the commanded inputs ``cmd[cmd_at:cmd_at+6]``: write the plant
    rates into ``dx``.

    Actuators (dead zone, saturation, lag; :mod:`fwmav.vehicle.actuators`), then the
    attitude (4)–(5) and position (62)–(63) dynamics under the disturbance. Writes the
    applied inputs and the disturbance into ``sig`` at ``SIG_U`` and ``SIG_D``. ``trig``
    holds the sines and cosines of the angles ``x[Q:Q+3]``; ``work`` has
    :func:`plant_work_size` floats.
    """
    a0 = int(p[P_ACTUATOR])
    has_lag = a0 >= 0
    for i in range(6):
        sig[SIG_U + i], rate = actuator_1(cmd[cmd_at + i], p[P_DEAD_ZONE + i], p[P_LIMIT + i],
                                          p[P_LAG + i], has_lag, x[a0 + i] if has_lag else 0.0)
        if has_lag:
            dx[a0 + i] = rate
    disturbance_at_into(t, p, sig[SIG_D:SIG_D + 6], work)
    dq = load3(x, DQ)
    torque, force = load3(sig, SIG_U), load3(sig, SIG_U + 3)
    d_r, d_t = load3(sig, SIG_D), load3(sig, SIG_D + 3)
    store3(dx, dq, Q)                                                            # (4)
    store3(dx, attitude_acceleration_t(load33(p, P_INERTIA), trig, dq, torque, d_r), DQ)  # (5)
    store3(dx, load3(x, DQT), QT)                                                # (62)
    store3(dx, position_acceleration_t(p[P_MASS], p[P_GRAVITY], trig, force, d_t), DQT)  # (63)


@njit(cache=True, error_model="numpy")
def plant(t, x, u_cmd, p, dx):
    """:func:`plant_into` with fresh arrays; returns the applied inputs and the disturbance."""
    sig = np.empty(SIGNALS)
    plant_into(t, x, euler_trig(x[Q:Q + 3]), u_cmd, 0, p, dx, sig,
               np.empty(plant_work_size(p)))
    return sig[SIG_U:SIG_U + 6], sig[SIG_D:SIG_D + 6]


# The continuous-time loops: controller and plant on the true state. Each writes ẋ into
# dx and the signals into sig (SIGNALS floats: u_cmd, u_applied, D, D̂ at the SIG_*
# offsets of .control); the angles' sines and cosines are computed once for both, and
# work has work_size(p) floats.

@njit(cache=True, error_model="numpy")
def evaluate_pd_into(t, x, p, dx, sig, work):
    """PD attitude (81) + position (73); ``D̂`` is NaN on the attitude axes (no observer)."""
    trig = euler_trig(x[Q:Q + 3])
    control_pd_into(t, x, x, p, trig, dx, sig, work)
    plant_into(t, x, trig, sig, SIG_U_CMD, p, dx, sig, work)


@njit(cache=True, error_model="numpy")
def evaluate_model_based_into(t, x, p, dx, sig, work):
    """Model-based attitude (18) + observer (12) + position (73)."""
    trig = euler_trig(x[Q:Q + 3])
    control_model_based_into(t, x, x, p, trig, dx, sig, work)
    plant_into(t, x, trig, sig, SIG_U_CMD, p, dx, sig, work)


@njit(cache=True, error_model="numpy")
def evaluate_nn_full_state_into(t, x, p, dx, sig, work):
    """Full-state NN attitude (24), (26), (29) + position (73)."""
    trig = euler_trig(x[Q:Q + 3])
    control_nn_full_state_into(t, x, x, p, trig, dx, sig, work)
    plant_into(t, x, trig, sig, SIG_U_CMD, p, dx, sig, work)


@njit(cache=True, error_model="numpy")
def evaluate_nn_output_feedback_into(t, x, p, dx, sig, work):
    """Output-feedback NN attitude (42)–(50) + position (73).

    The attitude controller is handed the angles and its own states, never the rates
    (:func:`fwmav.closed_loop.control.control_nn_output_feedback_into`).
    """
    trig = euler_trig(x[Q:Q + 3])
    control_nn_output_feedback_into(t, x, x, p, trig, dx, sig, work)
    plant_into(t, x, trig, sig, SIG_U_CMD, p, dx, sig, work)


# The right-hand sides handed to the integrators: two allocations per evaluation, the
# returned ẋ and one buffer for the signals (discarded) and the scratch. They are
# compiled (or loaded from numba's cache) on first use by rhs() and held_rhs(), so a
# process pays only for the loops it runs.

def _rhs_pd(t, x, p):
    dx = np.zeros_like(x)
    buf = np.empty(SIGNALS + work_size(p))
    evaluate_pd_into(t, x, p, dx, buf, buf[SIGNALS:])
    return dx


def _rhs_model_based(t, x, p):
    dx = np.zeros_like(x)
    buf = np.empty(SIGNALS + work_size(p))
    evaluate_model_based_into(t, x, p, dx, buf, buf[SIGNALS:])
    return dx


def _rhs_nn_full_state(t, x, p):
    dx = np.zeros_like(x)
    buf = np.empty(SIGNALS + work_size(p))
    evaluate_nn_full_state_into(t, x, p, dx, buf, buf[SIGNALS:])
    return dx


def _rhs_nn_output_feedback(t, x, p):
    dx = np.zeros_like(x)
    buf = np.empty(SIGNALS + work_size(p))
    evaluate_nn_output_feedback_into(t, x, p, dx, buf, buf[SIGNALS:])
    return dx


def _rhs_held(t, x, p):
    dx = np.zeros_like(x)
    buf = np.empty(SIGNALS + plant_work_size(p))
    plant_into(t, x, euler_trig(x[Q:Q + 3]), p, P_HOLD, p, dx, buf, buf[SIGNALS:])
    return dx


_RHS = (_rhs_pd, _rhs_model_based, _rhs_nn_full_state, _rhs_nn_output_feedback)


@functools.cache
def rhs(kind):
    """The compiled continuous-time loop ``kind`` (:mod:`.layout` code), ``f(t, x, p) -> ẋ``."""
    return cfunc(RHS_SIGNATURE, cache=True, error_model="numpy")(_RHS[kind])


@functools.cache
def held_rhs():
    """The compiled plant under the command held in ``p[P_HOLD:P_HOLD+6]``, controller
    states frozen: ``f(t, x, p) -> ẋ`` for the sampled-data runs (:mod:`.sampled`)."""
    return cfunc(RHS_SIGNATURE, cache=True, error_model="numpy")(_rhs_held)


@cfunc(GUARD_SIGNATURE, cache=True)
def guard(t, x, p):
    """Stop a run whose pitch nears the singularity of ``T`` or whose plant state blows up."""
    if abs(x[Q + 1]) >= p[P_PITCH_LIMIT]:
        return PITCH_SINGULAR
    for i in range(PLANT_SIZE):
        if abs(x[i]) > p[P_STATE_LIMIT]:
            return BLOW_UP
    return 0


@njit(cache=True, error_model="numpy")
def evaluate_into(kind, t, x, p, dx, sig, work):
    """Dispatch to ``evaluate_<kind>_into`` by the integer code of :mod:`.layout`."""
    if kind == PD:
        evaluate_pd_into(t, x, p, dx, sig, work)
    elif kind == MODEL_BASED:
        evaluate_model_based_into(t, x, p, dx, sig, work)
    elif kind == NN_FULL_STATE:
        evaluate_nn_full_state_into(t, x, p, dx, sig, work)
    else:
        evaluate_nn_output_feedback_into(t, x, p, dx, sig, work)


@njit(cache=True, error_model="numpy")
def evaluate(kind, t, x, p, dx):
    """The continuous-time loop ``kind`` at ``(t, x)``: write ``ẋ`` into ``dx``.

    Returns ``(u_cmd, u_applied, D, D̂)``; ``D̂`` is NaN on the attitude axes of PD.
    """
    sig = np.empty(SIGNALS)
    evaluate_into(kind, t, x, p, dx, sig, np.empty(work_size(p)))
    return (sig[SIG_U_CMD:SIG_U_CMD + 6], sig[SIG_U:SIG_U + 6], sig[SIG_D:SIG_D + 6],
            sig[SIG_D_HAT:SIG_D_HAT + 6])


# The loops as first-class functions for the signal recorder: numba caches a compiled
# function that takes a cfunc (typed by its signature) but not one that takes a
# dispatcher, and one recorder then serves every loop.
EVALUATE_SIGNATURE = types.void(types.float64, types.float64[::1], types.float64[::1],
                                types.float64[::1], types.float64[::1], types.float64[::1])


def _evaluate_pd(t, x, p, dx, sig, work):
    evaluate_pd_into(t, x, p, dx, sig, work)


def _evaluate_model_based(t, x, p, dx, sig, work):
    evaluate_model_based_into(t, x, p, dx, sig, work)


def _evaluate_nn_full_state(t, x, p, dx, sig, work):
    evaluate_nn_full_state_into(t, x, p, dx, sig, work)


def _evaluate_nn_output_feedback(t, x, p, dx, sig, work):
    evaluate_nn_output_feedback_into(t, x, p, dx, sig, work)


_EVALUATE = (_evaluate_pd, _evaluate_model_based, _evaluate_nn_full_state,
             _evaluate_nn_output_feedback)


@functools.cache
def evaluate_compiled(kind):
    """``evaluate_<kind>_into`` as a compiled first-class function (signature
    :data:`EVALUATE_SIGNATURE`), compiled or loaded from numba's cache on first use."""
    return cfunc(EVALUATE_SIGNATURE, cache=True, error_model="numpy")(_EVALUATE[kind])


def signals(kind, t, states, p):
    """Commanded and applied inputs, disturbances and estimates at each sample.

    Four arrays of shape ``(len(t), 6)``, NaN where the state is not finite. Only the
    loop ``kind`` is compiled.
    """
    return _signals(evaluate_compiled(kind), t, np.ascontiguousarray(states), p)


@njit(cache=True, error_model="numpy")
def _signals(evaluate_into_kind, t, states, p):
    n = t.shape[0]
    out = np.full((n, SIGNALS), np.nan)
    dx = np.zeros(states.shape[1])
    sig = np.empty(SIGNALS)
    work = np.empty(work_size(p))
    for i in range(n):
        if np.all(np.isfinite(states[i])):
            evaluate_into_kind(t[i], states[i], p, dx, sig, work)
            for j in range(SIGNALS):
                out[i, j] = sig[j]
    return (out[:, SIG_U_CMD:SIG_U_CMD + 6].copy(), out[:, SIG_U:SIG_U + 6].copy(),
            out[:, SIG_D:SIG_D + 6].copy(), out[:, SIG_D_HAT:SIG_D_HAT + 6].copy())
