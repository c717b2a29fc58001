"""Plant + observers + controllers as one right-hand side ``ẋ = f(t, x, p)``.

For each attitude controller one function, ``evaluate_<kind>``, composes the
references (78)–(79), the disturbances (80), the attitude controller (81, 18,
24 or 46 with its observers and adaptive law), the position controller (73)
with its observer (69) and the vehicle (eqs. 5, 63). The compiled right-hand
sides handed to the integrator (:data:`RHS`) and the recorded signals
(:func:`signals`) both call it, so what is plotted is exactly what was
integrated.
"""
import numpy as np
from numba import cfunc, njit

from ..controllers.model_based import model_based_attitude
from ..controllers.nn_full_state import nn_full_state_attitude
from ..controllers.nn_output_feedback import nn_output_feedback_attitude
from ..controllers.pd import pd_attitude
from ..controllers.position import position_control
from ..disturbances import disturbance
from ..engine.integrate import GUARD_SIGNATURE, RHS_SIGNATURE
from ..references import sinusoid
from ..vehicle.attitude import attitude_acceleration
from ..vehicle.position import position_acceleration
from .layout import (DQ, DQT, HGO, MODEL_BASED, NN_FULL_STATE, NN_OUTPUT_FEEDBACK, OBS_R, OBS_T,
                     P_CENTRES, P_DISTURBANCE, P_EPSILON, P_GAMMA, P_GRAVITY, P_INERTIA,
                     P_INERTIA0, P_K1, P_K2, P_K3, P_K4, P_KOBS_R, P_KOBS_T, P_LAMBDA, P_MASS,
                     P_MASS0, P_NODES, P_PITCH_LIMIT, P_REFERENCE, P_SIGMA, P_STATE_LIMIT,
                     P_WIDTH, PD, PLANT_SIZE, Q, QT, weights_offset)

# reasons the guard stops a run (the integrator reports GUARD_BASE + reason)
PITCH_SINGULAR = 1     # |pitch| reached the limit: T(q) of eq. (1) is singular at ±90°
BLOW_UP = 2            # a plant state left the plausible range


@njit(cache=True)
def _mat(p, offset):
    return p[offset:offset + 9].reshape((3, 3))


@njit(cache=True)
def _inputs(t, p):
    """References (78)–(79) with two derivatives, and the disturbances (80), at ``t``."""
    ref, dref, ddref = sinusoid(t, p[P_REFERENCE:P_REFERENCE + 24].reshape((4, 6)))
    d = disturbance(t, p[P_DISTURBANCE:P_DISTURBANCE + 24].reshape((4, 6)))
    return ref, dref, ddref, d


@njit(cache=True)
def _network(p, x, w0):
    nodes = int(p[P_NODES])
    centres = p[P_CENTRES:P_CENTRES + 12 * nodes].reshape((nodes, 12))
    return centres, x[w0:w0 + 3 * nodes].reshape((nodes, 3))


@njit(cache=True)
def _close_loop(t, x, p, u_r, ref, dref, ddref, d, dx, d_hat):
    """Position controller (73) + observer (69), then the plant (4)–(5), (62)–(63)."""
    q, dq = x[Q:Q + 3], x[DQ:DQ + 3]
    qt, dqt = x[QT:QT + 3], x[DQT:DQT + 3]
    u_t, dzt, dht = position_control(qt, dqt, ref[3:], dref[3:], ddref[3:], x[OBS_T:OBS_T + 3], q,
                                     p[P_MASS0], p[P_GRAVITY], _mat(p, P_K3), _mat(p, P_K4),
                                     _mat(p, P_KOBS_T))
    dx[OBS_T:OBS_T + 3] = dzt
    d_hat[3:] = dht
    dx[Q:Q + 3] = dq                                                             # (4)
    dx[DQ:DQ + 3] = attitude_acceleration(_mat(p, P_INERTIA), q, dq, u_r, d[:3])  # (5)
    dx[QT:QT + 3] = dqt                                                          # (62)
    dx[DQT:DQT + 3] = position_acceleration(p[P_MASS], p[P_GRAVITY], q, u_t, d[3:])  # (63)
    u = np.empty(6)
    u[:3] = u_r
    u[3:] = u_t
    return u, d, d_hat


@njit(cache=True)
def evaluate_pd(t, x, p, dx):
    """PD attitude (81) + position (73): write ``ẋ`` into ``dx``, return ``(u, D, D̂)``.

    ``D̂`` is NaN on the attitude axes: the PD loop has no observer.
    """
    ref, dref, ddref, d = _inputs(t, p)
    u_r = pd_attitude(x[Q:Q + 3], x[DQ:DQ + 3], ref[:3], dref[:3], _mat(p, P_K1), _mat(p, P_K2))
    return _close_loop(t, x, p, u_r, ref, dref, ddref, d, dx, np.full(6, np.nan))


@njit(cache=True)
def evaluate_model_based(t, x, p, dx):
    """Model-based attitude (18) + observer (12) + position (73); see :func:`evaluate_pd`."""
    ref, dref, ddref, d = _inputs(t, p)
    d_hat = np.empty(6)
    u_r, dz, d_hat[:3] = model_based_attitude(
        x[Q:Q + 3], x[DQ:DQ + 3], ref[:3], dref[:3], ddref[:3], x[OBS_R:OBS_R + 3],
        _mat(p, P_INERTIA), _mat(p, P_K1), _mat(p, P_K2), _mat(p, P_KOBS_R))
    dx[OBS_R:OBS_R + 3] = dz
    return _close_loop(t, x, p, u_r, ref, dref, ddref, d, dx, d_hat)


@njit(cache=True)
def evaluate_nn_full_state(t, x, p, dx):
    """Full-state NN attitude (24), (26), (29) + position (73); see :func:`evaluate_pd`."""
    ref, dref, ddref, d = _inputs(t, p)
    w0 = weights_offset(NN_FULL_STATE)
    centres, w = _network(p, x, w0)
    d_hat = np.empty(6)
    u_r, dz, dw, d_hat[:3] = nn_full_state_attitude(
        x[Q:Q + 3], x[DQ:DQ + 3], ref[:3], dref[:3], ddref[:3], x[OBS_R:OBS_R + 3], w,
        _mat(p, P_INERTIA0), _mat(p, P_K1), _mat(p, P_K2), _mat(p, P_KOBS_R), centres,
        p[P_WIDTH], p[P_GAMMA:P_GAMMA + 3], p[P_SIGMA:P_SIGMA + 3])
    dx[OBS_R:OBS_R + 3] = dz
    dx[w0:w0 + dw.size] = dw.ravel()
    return _close_loop(t, x, p, u_r, ref, dref, ddref, d, dx, d_hat)


@njit(cache=True)
def evaluate_nn_output_feedback(t, x, p, dx):
    """Output-feedback NN attitude (42)–(50) + position (73); see :func:`evaluate_pd`.

    The attitude controller is handed the angles ``x[Q:Q+3]`` and its own states,
    never the rates ``x[DQ:DQ+3]``.
    """
    ref, dref, ddref, d = _inputs(t, p)
    w0 = weights_offset(NN_OUTPUT_FEEDBACK)
    centres, w = _network(p, x, w0)
    d_hat = np.empty(6)
    u_r, dz, dw, d_hat[:3], dpi1, dxhat2 = nn_output_feedback_attitude(
        x[Q:Q + 3], ref[:3], dref[:3], ddref[:3], x[OBS_R:OBS_R + 3], x[HGO:HGO + 3],
        x[HGO + 3:HGO + 6], w, _mat(p, P_INERTIA0), _mat(p, P_K1), _mat(p, P_K2),
        _mat(p, P_KOBS_R), centres, p[P_WIDTH], p[P_GAMMA:P_GAMMA + 3],
        p[P_SIGMA:P_SIGMA + 3], p[P_EPSILON], p[P_LAMBDA])
    dx[OBS_R:OBS_R + 3] = dz
    dx[HGO:HGO + 3] = dpi1
    dx[HGO + 3:HGO + 6] = dxhat2
    dx[w0:w0 + dw.size] = dw.ravel()
    return _close_loop(t, x, p, u_r, ref, dref, ddref, d, dx, d_hat)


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
    """Inputs, disturbances and estimates at each sample: three arrays of shape (len(t), 6)."""
    n = t.shape[0]
    u = np.full((n, 6), np.nan)
    d = np.full((n, 6), np.nan)
    d_hat = np.full((n, 6), np.nan)
    dx = np.zeros(states.shape[1])
    for i in range(n):
        if np.all(np.isfinite(states[i])):
            u[i], d[i], d_hat[i] = evaluate(kind, t[i], states[i], p, dx)
    return u, d, d_hat
