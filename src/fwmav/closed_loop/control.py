"""The loop's share of the controllers: the references and the position controller.

The attitude controller is a component (:mod:`fwmav.components`); the loop that calls
it is composed for it (:mod:`.compose`). What every loop shares is here: the
references (78)–(79) and the model-based position controller (73) with its observer
(69), and the flat signal array ``sig`` of one evaluation (offsets ``SIG_*``).
"""
from numba import njit

from ..controllers.position import position_control_t
from ..linalg3 import load3, load33, store3
from ..references import sinusoid_axes
from .layout import (DQT, OBS_T, P_ATTITUDE_WORK, P_GRAVITY, P_K3, P_K4, P_KOBS_T, P_MASS0,
                     P_REFERENCE, P_WEIGHT_T, QT)


# The signals of one evaluation, side by side in one flat array ``sig`` (written with
# store3 at these offsets, so that no row views are made on the hot path).
SIG_U_CMD = 0      # commanded inputs u_c (6): torques, then forces
SIG_U = 6          # applied inputs u_a (6), after the actuators (fwmav.closed_loop.dynamics)
SIG_D = 12         # true disturbance D (6)
SIG_D_HAT = 18     # disturbance estimates D̂ (6); NaN where a controller has no observer
SIGNALS = 24


@njit(cache=True, error_model="numpy")
def control_work_size(p):
    """Floats of scratch that the controllers need (what the attitude controller declares)."""
    return max(1, int(p[P_ATTITUDE_WORK]))


@njit(cache=True, error_model="numpy", inline="always")
def reference(t, p, axis):
    """References (78)–(79) of the axes ``axis, axis+1, axis+2`` (0: attitude, 3: position).

    Value, rate and acceleration, three 3-tuples.
    """
    return sinusoid_axes(t, p, P_REFERENCE, axis)


@njit(cache=True, error_model="numpy", inline="always")
def position_into(t, y, x, p, trig, dx, sig):
    """Position controller (73) + observer (69): the forces, their ``D̂_t`` and ``dx[OBS_T]``."""
    xd, dxd, ddxd = reference(t, p, 3)
    force, dz, dh = position_control_t(
        load3(y, QT), load3(y, DQT), xd, dxd, ddxd, load3(x, OBS_T), trig, p[P_MASS0],
        p[P_GRAVITY], load33(p, P_K3), load33(p, P_K4), load33(p, P_KOBS_T), load33(p, P_WEIGHT_T))
    store3(sig, force, SIG_U_CMD + 3)
    store3(dx, dz, OBS_T)
    store3(sig, dh, SIG_D_HAT + 3)
