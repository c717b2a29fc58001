"""What every loop's controllers share: the references and the signals of an evaluation.

The controllers are components (:mod:`fwmav.components`); the loop that calls them is
composed for them (:mod:`.compose`). Here: the references (78)–(79) they receive, and
the flat signal array ``sig`` of one evaluation (offsets ``SIG_*``).
"""
from numba import njit

from ..references import sinusoid_axes
from .layout import P_REFERENCE, P_WORK


# The signals of one evaluation, side by side in one flat array ``sig`` (written with
# store3 at these offsets, so that no row views are made on the hot path).
SIG_U_CMD = 0      # commanded inputs u_c (6): torques, then forces
SIG_U = 6          # applied inputs u_a (6), after the actuators (fwmav.closed_loop.dynamics)
SIG_D = 12         # true disturbance D (6)
SIG_D_HAT = 18     # disturbance estimates D̂ (6); NaN where a controller has no observer
SIG_REF = 24       # the references the controllers tracked (6): attitude (78), or the one a
                   # position controller that steers the thrust set; position (79)
SIGNALS = 30


@njit(cache=True, error_model="numpy")
def control_work_size(p):
    """Floats of scratch that the components need (the most any one declares)."""
    return max(1, int(p[P_WORK]))


@njit(cache=True, error_model="numpy", inline="always")
def reference(t, p, axis):
    """References (78)–(79) of the axes ``axis, axis+1, axis+2`` (0: attitude, 3: position).

    Value, rate and acceleration, three 3-tuples.
    """
    return sinusoid_axes(t, p, P_REFERENCE, axis)
