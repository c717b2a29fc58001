"""PD attitude control, eq. (81) (paper Sec. V.A).

    u_pd = −K_p e_r1 − K_d ė_r1,     ė_r1 = x_r2 − ẋ_r1d              (81)

The paper pairs it with the model-based position controller (73) and gives the
attitude loop no disturbance observer.
"""
import numpy as np
from numba import njit

from ..linalg3 import mv, neg, rows, sub


@njit(cache=True, error_model="numpy")
def pd_attitude_t(x1, x2, x1d, dx1d, kp, kd):
    """Torque of eq. (81) as a tuple (``kp``, ``kd`` matrix tuples)."""
    return sub(neg(mv(kp, sub(x1, x1d))), mv(kd, sub(x2, dx1d)))


@njit(cache=True, error_model="numpy")
def pd_attitude(x1, x2, x1d, dx1d, kp, kd):
    """Torque of eq. (81) from the angles ``x1``, their rates ``x2`` and the reference."""
    return np.array(pd_attitude_t(x1, x2, x1d, dx1d, rows(kp), rows(kd)))


# ---- the component: (81) as a scenario names it (``controller = "pd"``) ----------------

from ..components import AttitudeController, Param, compiled  # noqa: E402
from ..linalg3 import load3  # noqa: E402
from ..schema import scenario as _schema  # noqa: E402


@compiled
def pd_update(t, y, trig, ref, Kp, Kd):
    """(81) on the measured angles and rates; no disturbance estimate (NaN)."""
    qd, dqd, _ = ref
    torque = pd_attitude_t(load3(y, 0), load3(y, 3), qd, dqd, rows(Kp), rows(Kd))
    return torque, (np.nan, np.nan, np.nan)


class PD(AttitudeController):
    """PD attitude control (81), no observer."""
    name = "pd"
    equation = "(81)"
    Table = _schema.PD
    parameters = {"Kp": Param((3, 3), "proportional gain K_p of (81)", "N m/rad"),
                  "Kd": Param((3, 3), "derivative gain K_d of (81)", "N m s/rad")}
    update = pd_update
