"""The plant of every closed loop, its guard, and the recorder of a loop's signals.

The vehicle is the actuators, then the plant's effectors that turn the applied inputs
into a wrench (both components, :mod:`fwmav.components`; the paper's apply them as they
are), then the rigid body under that wrench and the disturbances (80)
(:func:`body_into`, eqs. 5, 63). A loop composed for its components (:mod:`.compose`)
calls them after the controllers; the compiled right-hand
side handed to the integrator and the recorded signals (:func:`signals`) both call that
loop, so what is plotted is exactly what was integrated. In sampled-data runs the plant
is driven by the held command instead (the loop's ``held_rhs``, :mod:`.sampled`).
"""
import numpy as np
from numba import cfunc, njit, types

from ..disturbances import disturbance_into, taylor_disturbance_into
from ..engine.common import GUARD_SIGNATURE
from ..linalg3 import inv3, load3, load33, mv, store3, sub
from ..status import GUARD_BASE, Outcome
from ..vehicle.attitude import attitude_acceleration_t
from ..vehicle.kinematics import euler_rate_matrix_dot_t, euler_rate_matrix_t
from ..vehicle.position import position_acceleration_t
from .control import SIG_D, SIGNALS, control_work_size, reference
from .layout import (DQ, DQT, P_DISTURBANCE, P_FAULT, P_GRAVITY, P_GUSTS, P_PLANT_OUTPUTS,
                     P_INERTIA, P_MASS, P_PITCH_LIMIT, P_POSITION_ERROR_LIMIT, P_STATE_LIMIT,
                     P_STEP_SIZE, P_STEP_TIME, P_TAYLOR, P_TAYLOR_ORDER, P_TAYLOR_T0,
                     PLANT_SIZE, Q, QT, gust_offset)

# reasons the guard stops a run (the integrator reports GUARD_BASE + reason; fwmav.status)
PITCH_SINGULAR = Outcome.PITCH_LIMIT - GUARD_BASE   # |pitch| reached the limit: T(q) of (1)
                                                   # is singular at ±90°
BLOW_UP = Outcome.STATE_LIMIT - GUARD_BASE          # a plant state left the plausible range
CONTROLLER_DIVERGED = Outcome.CONTROLLER_DIVERGED - GUARD_BASE   # a controller state became
                                                   # non-finite (sampled-data runs)
LOST = Outcome.POSITION_ERROR_LIMIT - GUARD_BASE   # the position left its reference (79)
LAW_FAILED = Outcome.COMPONENT_ERROR - GUARD_BASE   # a component's law raised (.faults)


@njit(cache=True, error_model="numpy")
def plant_work_size(p):
    """Floats of scratch of :func:`body_into` and of the Taylor coefficients of the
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
def body_into(t, x, trig, p, dx, sig, work, added, torque, force):
    """The rigid body under the wrench ``(torque, force)`` of the plant (body frame) and
    the disturbance: write the rates of the 12 body states into ``dx``.

    The attitude (4)–(5) and position (62)–(63) dynamics; the disturbance is the
    scenario's (80) plus ``added = (torques, forces)`` of the disturbance model, written
    into ``sig`` at ``SIG_D``. ``trig`` holds the sines and cosines of the angles
    ``x[Q:Q+3]``; ``work`` has :func:`plant_work_size` floats.
    """
    disturbance_at_into(t, p, sig[SIG_D:SIG_D + 6], work)
    for i in range(3):
        sig[SIG_D + i] += added[0][i]
        sig[SIG_D + 3 + i] += added[1][i]
    dq = load3(x, DQ)
    d_r, d_t = load3(sig, SIG_D), load3(sig, SIG_D + 3)
    store3(dx, dq, Q)                                                            # (4)
    store3(dx, attitude_acceleration_t(load33(p, P_INERTIA), trig, dq, torque, d_r), DQ)  # (5)
    store3(dx, load3(x, DQT), QT)                                                # (62)
    store3(dx, position_acceleration_t(p[P_MASS], p[P_GRAVITY], trig, force, d_t), DQT)  # (63)


@njit(cache=True, error_model="numpy", inline="always")
def disturbance_total_into(t, p, sig, work, added):
    """The disturbance the body feels, the scenario's (80) plus ``added = (torques, forces)``
    of the disturbance model, into ``sig`` at ``SIG_D`` (as :func:`body_into` does): for a
    plant that moves the body itself (``Plant.moves_body``), which receives it."""
    disturbance_at_into(t, p, sig[SIG_D:SIG_D + 6], work)
    for i in range(3):
        sig[SIG_D + i] += added[0][i]
        sig[SIG_D + 3 + i] += added[1][i]


@njit(cache=True, error_model="numpy", inline="always")
def body_motion_into(x, trig, dx, angular, linear):
    """The rates of the 12 body states into ``dx`` from the body's angular acceleration
    ``angular`` (ω̇, body axes) and the inertial acceleration ``linear`` (q̈_t) that a plant
    moving the body gives: q̇_r, q̈_r = T⁻¹ (ω̇ − Ṫ q̇_r) (from ω = T q̇_r, eq. 1), q̇_t, q̈_t."""
    dq = load3(x, DQ)
    t = euler_rate_matrix_t(trig)
    store3(dx, dq, Q)
    store3(dx, mv(inv3(t), sub(angular, mv(euler_rate_matrix_dot_t(trig, dq), dq))), DQ)
    store3(dx, load3(x, DQT), QT)
    store3(dx, linear, DQT)


@cfunc(GUARD_SIGNATURE, cache=True)
def guard(t, x, p):
    """Stop a run in which a component's law failed (:mod:`.faults`), whose pitch nears the
    singularity of ``T``, whose plant state blows up, or whose position leaves its
    reference (79) by more than the scenario's limit."""
    if p[P_FAULT + 1] != 0.0:
        return LAW_FAILED
    if abs(x[Q + 1]) >= p[P_PITCH_LIMIT]:
        return PITCH_SINGULAR
    for i in range(PLANT_SIZE):
        if abs(x[i]) > p[P_STATE_LIMIT]:
            return BLOW_UP
    limit = p[P_POSITION_ERROR_LIMIT]
    if limit < np.inf:
        r = reference(t, p, 3)[0]
        e0, e1, e2 = x[QT] - r[0], x[QT + 1] - r[1], x[QT + 2] - r[2]
        if e0 * e0 + e1 * e1 + e2 * e2 > limit * limit:
            return LOST
    return 0


# The loops as first-class functions (cfuncs, :mod:`.compose`): numba caches a compiled
# function that takes a cfunc (typed by its signature) but not one that takes a
# dispatcher, so one recorder and one sampled-data driver serve every loop.
# evaluate(t, x, p, dx, sig, work): the continuous-time loop, ẋ into dx, signals into sig;
# plant(t, x, p, dx, sig, work): the plant under the command in sig (EVALUATE_SIGNATURE);
# control(t, y, x, p, dx, sig, work): the controllers on the measurement y.
_V = types.float64[::1]
EVALUATE_SIGNATURE = types.void(types.float64, _V, _V, _V, _V, _V)
CONTROL_SIGNATURE = types.void(types.float64, _V, _V, _V, _V, _V, _V)
# sense(t, x, state, noise, p, y): the sensors on the (delayed) plant state x, with their own
# states in the closed-loop state ``state``; the measurement into y
SENSE_SIGNATURE = types.void(types.float64, _V, _V, _V, _V, _V)


def signals(evaluate, t, states, p):
    """The signals of the loop at each sample: ``(len(t), SIGNALS + outputs)``, NaN where the
    state is not finite (commanded and applied inputs, disturbances, estimates and
    references at the offsets ``SIG_*`` of :mod:`.control`, then the plant's recorded
    outputs).

    ``evaluate`` is a loop's compiled evaluation (signature :data:`EVALUATE_SIGNATURE`,
    :func:`fwmav.closed_loop.compose.compose`).
    """
    return _signals(evaluate, t, np.ascontiguousarray(states), p)


@njit(cache=True, error_model="numpy", inline="always")
def record_plant_outputs(p, work, row):
    """The plant's recorded outputs (``p[P_PLANT_OUTPUTS]``: where in the scratch, how many)
    from ``work`` after an evaluation, into ``row[SIGNALS:]``."""
    at, count = int(p[P_PLANT_OUTPUTS]), int(p[P_PLANT_OUTPUTS + 1])
    for j in range(count):
        row[SIGNALS + j] = work[at + j]


@njit(cache=True, error_model="numpy")
def _signals(evaluate, t, states, p):
    n = t.shape[0]
    out = np.full((n, SIGNALS + int(p[P_PLANT_OUTPUTS + 1])), np.nan)
    dx = np.zeros(states.shape[1])
    sig = np.empty(SIGNALS)
    work = np.empty(work_size(p))
    for i in range(n):
        if np.all(np.isfinite(states[i])):
            evaluate(t[i], states[i], p, dx, sig, work)
            for j in range(SIGNALS):
                out[i, j] = sig[j]
            record_plant_outputs(p, work, out[i])
    return out
