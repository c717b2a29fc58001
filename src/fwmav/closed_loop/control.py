"""The controllers of a closed loop: measurement in, commanded torques and forces out.

For each attitude controller one function, ``control_<kind>(t, y, x, p, dx)``,
composes the references (78)–(79), the attitude controller (81, 18, 24 or 46 with
its observers and adaptive law) and the position controller (73) with its observer
(69). It reads the measured plant state ``y`` (angles, rates, position, velocity;
the true state in the paper's continuous-time loop, a sampled, noisy, delayed one in
sampled-data runs) and the controller's own states in ``x``; it writes the rates of
the controller states into ``dx`` and returns the commanded inputs and the
disturbance estimates.
"""
import numpy as np
from numba import njit

from ..controllers.model_based import model_based_attitude
from ..controllers.nn_full_state import nn_full_state_attitude
from ..controllers.nn_output_feedback import nn_output_feedback_attitude
from ..controllers.pd import pd_attitude
from ..controllers.position import position_control
from ..references import sinusoid
from .layout import (DQ, DQT, HGO, MODEL_BASED, NN_FULL_STATE, NN_OUTPUT_FEEDBACK, OBS_R, OBS_T,
                     P_CENTRES, P_EPSILON, P_GAMMA, P_GRAVITY, P_INERTIA0, P_INERTIA_C, P_K1,
                     P_K2, P_K3, P_K4, P_KOBS_R, P_KOBS_T, P_LAMBDA, P_MASS0, P_NODES, P_REFERENCE,
                     P_SIGMA, P_WEIGHT_R, P_WEIGHT_T, P_WIDTH, PD, Q, QT, weights_offset)


@njit(cache=True)
def _mat(p, offset):
    return p[offset:offset + 9].reshape((3, 3))


@njit(cache=True)
def reference(t, p):
    """References (78)–(79) and their first two derivatives at ``t``."""
    return sinusoid(t, p[P_REFERENCE:P_REFERENCE + 24].reshape((4, 6)))


@njit(cache=True)
def _network(p, x, w0):
    nodes = int(p[P_NODES])
    centres = p[P_CENTRES:P_CENTRES + 12 * nodes].reshape((nodes, 12))
    return centres, x[w0:w0 + 3 * nodes].reshape((nodes, 3))


@njit(cache=True)
def _position(y, x, p, ref, dref, ddref, dx, u, d_hat):
    """Position controller (73) + observer (69): fill ``u[3:]``, ``d_hat[3:]``, ``dx[OBS_T]``."""
    u[3:], dx[OBS_T:OBS_T + 3], d_hat[3:] = position_control(
        y[QT:QT + 3], y[DQT:DQT + 3], ref[3:], dref[3:], ddref[3:], x[OBS_T:OBS_T + 3],
        y[Q:Q + 3], p[P_MASS0], p[P_GRAVITY], _mat(p, P_K3), _mat(p, P_K4), _mat(p, P_KOBS_T),
        _mat(p, P_WEIGHT_T))
    return u, d_hat


@njit(cache=True)
def control_pd(t, y, x, p, dx):
    """PD attitude (81) + position (73); returns ``(u, D̂)``, ``D̂`` NaN on the attitude axes."""
    ref, dref, ddref = reference(t, p)
    u = np.empty(6)
    u[:3] = pd_attitude(y[Q:Q + 3], y[DQ:DQ + 3], ref[:3], dref[:3], _mat(p, P_K1), _mat(p, P_K2))
    return _position(y, x, p, ref, dref, ddref, dx, u, np.full(6, np.nan))


@njit(cache=True)
def control_model_based(t, y, x, p, dx):
    """Model-based attitude (18) + observer (12) + position (73); see :func:`control_pd`."""
    ref, dref, ddref = reference(t, p)
    u = np.empty(6)
    d_hat = np.empty(6)
    u[:3], dx[OBS_R:OBS_R + 3], d_hat[:3] = model_based_attitude(
        y[Q:Q + 3], y[DQ:DQ + 3], ref[:3], dref[:3], ddref[:3], x[OBS_R:OBS_R + 3],
        _mat(p, P_INERTIA_C), _mat(p, P_K1), _mat(p, P_K2), _mat(p, P_KOBS_R),
        _mat(p, P_WEIGHT_R))
    return _position(y, x, p, ref, dref, ddref, dx, u, d_hat)


@njit(cache=True)
def control_nn_full_state(t, y, x, p, dx):
    """Full-state NN attitude (24), (26), (29) + position (73); see :func:`control_pd`."""
    ref, dref, ddref = reference(t, p)
    w0 = weights_offset(NN_FULL_STATE)
    centres, w = _network(p, x, w0)
    u = np.empty(6)
    d_hat = np.empty(6)
    u[:3], dx[OBS_R:OBS_R + 3], dw, d_hat[:3] = nn_full_state_attitude(
        y[Q:Q + 3], y[DQ:DQ + 3], ref[:3], dref[:3], ddref[:3], x[OBS_R:OBS_R + 3], w,
        _mat(p, P_INERTIA0), _mat(p, P_K1), _mat(p, P_K2), _mat(p, P_KOBS_R), centres,
        p[P_WIDTH], p[P_GAMMA:P_GAMMA + 3], p[P_SIGMA:P_SIGMA + 3], _mat(p, P_WEIGHT_R))
    dx[w0:w0 + dw.size] = dw.ravel()
    return _position(y, x, p, ref, dref, ddref, dx, u, d_hat)


@njit(cache=True)
def control_nn_output_feedback(t, y, x, p, dx):
    """Output-feedback NN attitude (42)–(50) + position (73); see :func:`control_pd`.

    The attitude controller is handed the measured angles ``y[Q:Q+3]`` and its own
    states, never the rates ``y[DQ:DQ+3]``.
    """
    ref, dref, ddref = reference(t, p)
    w0 = weights_offset(NN_OUTPUT_FEEDBACK)
    centres, w = _network(p, x, w0)
    u = np.empty(6)
    d_hat = np.empty(6)
    u[:3], dx[OBS_R:OBS_R + 3], dw, d_hat[:3], dx[HGO:HGO + 3], dx[HGO + 3:HGO + 6] = \
        nn_output_feedback_attitude(
            y[Q:Q + 3], ref[:3], dref[:3], ddref[:3], x[OBS_R:OBS_R + 3], x[HGO:HGO + 3],
            x[HGO + 3:HGO + 6], w, _mat(p, P_INERTIA0), _mat(p, P_K1), _mat(p, P_K2),
            _mat(p, P_KOBS_R), centres, p[P_WIDTH], p[P_GAMMA:P_GAMMA + 3],
            p[P_SIGMA:P_SIGMA + 3], p[P_EPSILON], p[P_LAMBDA], _mat(p, P_WEIGHT_R))
    dx[w0:w0 + dw.size] = dw.ravel()
    return _position(y, x, p, ref, dref, ddref, dx, u, d_hat)


@njit(cache=True)
def control(kind, t, y, x, p, dx):
    """Dispatch to ``control_<kind>`` by the integer code of :mod:`.layout`."""
    if kind == PD:
        return control_pd(t, y, x, p, dx)
    if kind == MODEL_BASED:
        return control_model_based(t, y, x, p, dx)
    if kind == NN_FULL_STATE:
        return control_nn_full_state(t, y, x, p, dx)
    return control_nn_output_feedback(t, y, x, p, dx)
