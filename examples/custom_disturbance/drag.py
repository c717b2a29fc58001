"""Wind and linear aerodynamic damping as a disturbance model of time and the plant state.

    D_t = −c_v (ẋ_t − w),      D_r = −c_ω x_r2                                   (drag)

with a steady wind ``w`` (m/s, inertial frame), a translational drag coefficient ``c_v``
(N s/m) and a rotational one ``c_ω`` (N m s/rad). fwmav adds them to the scenario's
sinusoids (80), steps and gusts. A scenario names it in ``[disturbance.model]``:

    [disturbance.model]
    component = "drag.py:LinearDrag"
    translational = 1e-3
    rotational = 1e-7
    wind = [0.5, 0.0, 0.0]
"""
from pydantic import Field

from fwmav.components import Disturbance, Param, compiled
from fwmav.schema import Positive, Table, Vector


class DragTable(Table):
    """The keys of ``[disturbance.model]`` besides ``component``."""
    translational: Positive = Field(description="N s/m, translational drag coefficient c_v")
    rotational: Positive = Field(description="N m s/rad, rotational drag coefficient c_w")
    wind: Vector = Field(0.0, description="m/s, steady wind w in the inertial frame")


@compiled
def drag(t, x, trig, translational, rotational, wind):
    """Torques and forces of the drag on the true plant state ``x`` (12)."""
    force = (-translational * (x[9] - wind[0]), -translational * (x[10] - wind[1]),
             -translational * (x[11] - wind[2]))
    torque = (-rotational * x[3], -rotational * x[4], -rotational * x[5])
    return torque, force


class LinearDrag(Disturbance):
    """Steady wind with linear translational and rotational drag."""
    name = "linear-drag"
    Table = DragTable
    parameters = {"translational": Param((), "translational drag coefficient", "N s/m"),
                  "rotational": Param((), "rotational drag coefficient", "N m s/rad"),
                  "wind": Param(3, "steady wind, inertial frame", "m/s")}
    update = drag
