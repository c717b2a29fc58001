"""The controllers of a closed loop: measurement in, commanded torques and forces out.

For each attitude controller one function, ``control_<kind>_into(t, y, x, p, trig, dx,
sig, work)``, composes the references (78)–(79), the attitude controller (81, 18,
24 or 46 with its observers and adaptive law) and the position controller (73) with its
observer (69). It reads the measured plant state ``y`` (angles, rates, position,
velocity; the true state in the paper's continuous-time loop, a sampled, noisy, delayed
one in sampled-data runs) and the controller's own states in ``x``; it writes the rates
of the controller states into ``dx`` and the commanded inputs and the disturbance
estimates into the flat signal array ``sig`` (offsets ``SIG_*`` below).

``trig`` holds the sines and cosines of the measured angles
(:func:`fwmav.vehicle.kinematics.euler_trig`), computed once by the caller, and
``work`` is scratch of :func:`control_work_size` floats (the RBF basis), so that one
evaluation on the hot path allocates nothing here: the controllers compute on tuples
(:mod:`fwmav.linalg3`) read from ``y``, ``x`` and ``p``. :func:`control` is the same
with fresh arrays.
"""
import numpy as np
from numba import njit

from ..controllers.model_based import model_based_attitude_t
from ..controllers.nn_full_state import nn_attitude_law_t
from ..controllers.nn_output_feedback import nn_output_feedback_attitude_t
from ..controllers.pd import pd_attitude_t
from ..controllers.position import position_control_t
from ..linalg3 import load3, load33, store3, view2
from ..references import sinusoid_axes
from ..vehicle.kinematics import euler_trig
from .layout import (DQ, DQT, HGO, MODEL_BASED, NN_FULL_STATE, NN_OUTPUT_FEEDBACK, OBS_R, OBS_T,
                     P_CENTRES, P_EPSILON, P_GAMMA, P_GRAVITY, P_INERTIA0, P_INERTIA_C, P_K1,
                     P_K2, P_K3, P_K4, P_KOBS_R, P_KOBS_T, P_LAMBDA, P_MASS0, P_NODES, P_REFERENCE,
                     P_SIGMA, P_WEIGHT_R, P_WEIGHT_T, P_WIDTH, PD, Q, QT, weights_offset)


# The signals of one evaluation, side by side in one flat array ``sig`` (written with
# store3 at these offsets, so that no row views are made on the hot path).
SIG_U_CMD = 0      # commanded inputs u_c (6): torques, then forces
SIG_U = 6          # applied inputs u_a (6), after the actuators (fwmav.closed_loop.dynamics)
SIG_D = 12         # true disturbance D (6)
SIG_D_HAT = 18     # disturbance estimates D̂ (6); NaN on the attitude axes of PD
SIGNALS = 24


@njit(cache=True, error_model="numpy")
def control_work_size(p):
    """Floats of scratch that ``control_<kind>_into`` needs: the RBF basis ``S(Z)``."""
    return max(1, int(p[P_NODES]))


@njit(cache=True, error_model="numpy", inline="always")
def reference(t, p, axis):
    """References (78)–(79) of the axes ``axis, axis+1, axis+2`` (0: attitude, 3: position).

    Value, rate and acceleration, three 3-tuples.
    """
    return sinusoid_axes(t, p, P_REFERENCE, axis)


@njit(cache=True, error_model="numpy", inline="always")
def _position(t, y, x, p, trig, dx, sig):
    """Position controller (73) + observer (69): the forces, their ``D̂_t`` and ``dx[OBS_T]``."""
    xd, dxd, ddxd = reference(t, p, 3)
    force, dz, dh = position_control_t(
        load3(y, QT), load3(y, DQT), xd, dxd, ddxd, load3(x, OBS_T), trig, p[P_MASS0],
        p[P_GRAVITY], load33(p, P_K3), load33(p, P_K4), load33(p, P_KOBS_T), load33(p, P_WEIGHT_T))
    store3(sig, force, SIG_U_CMD + 3)
    store3(dx, dz, OBS_T)
    store3(sig, dh, SIG_D_HAT + 3)


@njit(cache=True, error_model="numpy", inline="always")
def _network(p, x, dx, w0):
    """RBF centres (nodes, 12), weights ``Ŵ`` (nodes, 3) in ``x`` and their rates in ``dx``."""
    nodes = int(p[P_NODES])
    return view2(p, P_CENTRES, nodes, 12), view2(x, w0, nodes, 3), view2(dx, w0, nodes, 3)


@njit(cache=True, error_model="numpy", inline="always")
def control_pd_into(t, y, x, p, trig, dx, sig, work):
    """PD attitude (81) + position (73); ``D̂`` is NaN on the attitude axes (no observer)."""
    qd, dqd, _ = reference(t, p, 0)
    store3(sig, pd_attitude_t(load3(y, Q), load3(y, DQ), qd, dqd, load33(p, P_K1),
                              load33(p, P_K2)), SIG_U_CMD)
    store3(sig, (np.nan, np.nan, np.nan), SIG_D_HAT)
    _position(t, y, x, p, trig, dx, sig)


@njit(cache=True, error_model="numpy", inline="always")
def control_model_based_into(t, y, x, p, trig, dx, sig, work):
    """Model-based attitude (18) + observer (12) + position (73); see :func:`control_pd_into`."""
    qd, dqd, ddqd = reference(t, p, 0)
    torque, dz, dh = model_based_attitude_t(
        load3(y, Q), load3(y, DQ), qd, dqd, ddqd, load3(x, OBS_R), trig, load33(p, P_INERTIA_C),
        load33(p, P_K1), load33(p, P_K2), load33(p, P_KOBS_R), load33(p, P_WEIGHT_R))
    store3(sig, torque, SIG_U_CMD)
    store3(dx, dz, OBS_R)
    store3(sig, dh, SIG_D_HAT)
    _position(t, y, x, p, trig, dx, sig)


@njit(cache=True, error_model="numpy", inline="always")
def control_nn_full_state_into(t, y, x, p, trig, dx, sig, work):
    """Full-state NN attitude (24), (26), (29) + position (73); see :func:`control_pd_into`."""
    qd, dqd, ddqd = reference(t, p, 0)
    centres, w, dw = _network(p, x, dx, weights_offset(NN_FULL_STATE))
    torque, dz, dh = nn_attitude_law_t(
        load3(y, Q), load3(y, DQ), qd, dqd, ddqd, load3(x, OBS_R), w, trig,
        load33(p, P_INERTIA0), load33(p, P_K1), load33(p, P_K2), load33(p, P_KOBS_R), centres,
        p[P_WIDTH], load3(p, P_GAMMA), load3(p, P_SIGMA), load33(p, P_WEIGHT_R), dw, work)
    store3(sig, torque, SIG_U_CMD)
    store3(dx, dz, OBS_R)
    store3(sig, dh, SIG_D_HAT)
    _position(t, y, x, p, trig, dx, sig)


@njit(cache=True, error_model="numpy", inline="always")
def control_nn_output_feedback_into(t, y, x, p, trig, dx, sig, work):
    """Output-feedback NN attitude (42)–(50) + position (73); see :func:`control_pd_into`.

    The attitude controller is handed the measured angles ``y[Q:Q+3]`` (and their
    sines and cosines) and its own states, never the rates ``y[DQ:DQ+3]``.
    """
    qd, dqd, ddqd = reference(t, p, 0)
    centres, w, dw = _network(p, x, dx, weights_offset(NN_OUTPUT_FEEDBACK))
    torque, dz, dh, dpi1, dxhat2 = nn_output_feedback_attitude_t(
        load3(y, Q), qd, dqd, ddqd, load3(x, OBS_R), load3(x, HGO), load3(x, HGO + 3), w, trig,
        load33(p, P_INERTIA0), load33(p, P_K1), load33(p, P_K2), load33(p, P_KOBS_R), centres,
        p[P_WIDTH], load3(p, P_GAMMA), load3(p, P_SIGMA), p[P_EPSILON], p[P_LAMBDA],
        load33(p, P_WEIGHT_R), dw, work)
    store3(sig, torque, SIG_U_CMD)
    store3(dx, dz, OBS_R)
    store3(sig, dh, SIG_D_HAT)
    store3(dx, dpi1, HGO)
    store3(dx, dxhat2, HGO + 3)
    _position(t, y, x, p, trig, dx, sig)


@njit(cache=True, error_model="numpy")
def control_into(kind, t, y, x, p, trig, dx, sig, work):
    """Dispatch to ``control_<kind>_into`` by the integer code of :mod:`.layout`.

    ``trig = euler_trig(y[Q:Q+3])``; the commanded inputs and the disturbance estimates
    go to ``sig[SIG_U_CMD:+6]`` and ``sig[SIG_D_HAT:+6]``; ``work`` has
    :func:`control_work_size` floats.
    """
    if kind == PD:
        control_pd_into(t, y, x, p, trig, dx, sig, work)
    elif kind == MODEL_BASED:
        control_model_based_into(t, y, x, p, trig, dx, sig, work)
    elif kind == NN_FULL_STATE:
        control_nn_full_state_into(t, y, x, p, trig, dx, sig, work)
    else:
        control_nn_output_feedback_into(t, y, x, p, trig, dx, sig, work)


@njit(cache=True, error_model="numpy")
def control(kind, t, y, x, p, dx):
    """Commanded inputs ``u`` and disturbance estimates ``D̂`` (6,) of controller ``kind``.

    Writes the rates of the controller states into ``dx``; ``D̂`` is NaN on the attitude
    axes of the PD controller (no observer there).
    """
    sig = np.empty(SIGNALS)
    control_into(kind, t, y, x, p, euler_trig(y[Q:Q + 3]), dx, sig,
                 np.empty(control_work_size(p)))
    return sig[SIG_U_CMD:SIG_U_CMD + 6], sig[SIG_D_HAT:SIG_D_HAT + 6]
