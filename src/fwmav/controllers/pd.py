"""PD attitude control, eq. (81) (paper Sec. V.A).

    u_pd = −K_p e_r1 − K_d ė_r1,     ė_r1 = x_r2 − ẋ_r1d              (81)

The paper pairs it with the model-based position controller (73) and gives the
attitude loop no disturbance observer.
"""
from numba import njit

from ..linalg3 import mv


@njit(cache=True)
def pd_attitude(x1, x2, x1d, dx1d, kp, kd):
    """Torque of eq. (81) from the angles ``x1``, their rates ``x2`` and the reference."""
    return -mv(kp, x1 - x1d) - mv(kd, x2 - dx1d)
