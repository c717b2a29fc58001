"""A plant whose effectors lag: the wrench follows the applied inputs through a first-order lag.

The paper's plant (``rigid-body``) applies the torques and forces that leave the actuators
at once. Real effectors do not: a wing's stroke amplitude, say, follows its drive through
the motor's dynamics. This plant makes the wrench ``w`` a state of its own,

    τ ẇ = u − w,

with one time constant ``τ`` for every axis, and applies ``w`` to the rigid body. Its state is
integrated with the body's and recorded as ``plant.wrench[0]`` … ``plant.wrench[5]``. It
starts at the hover wrench: no torque, and the force that holds the vehicle's weight.

Named in a scenario as::

    [plant]
    model = "motor_lag.py:MotorLag"
    time_constant = 0.005     # s
"""
from pydantic import Field

from fwmav.components import Param, Plant, State, compiled
from fwmav.schema import Positive, Table


class LagTable(Table):
    """The keys of ``[plant]`` besides ``model``."""
    time_constant: Positive = Field(0.005, description="s, time constant of the lag")


@compiled
def lagged_wrench(t, x, trig, u, wrench, wrench_rate, time_constant):
    """``τ ẇ = u − w``; the wrench applied is the lagged one."""
    for i in range(6):
        wrench_rate[i] = (u[i] - wrench[i]) / time_constant
    return (wrench[0], wrench[1], wrench[2]), (wrench[3], wrench[4], wrench[5])


class MotorLag(Plant):
    """The rigid body with effectors that lag the applied inputs."""
    name = "motor-lag"
    Table = LagTable
    states = {"wrench": State(6, "the applied wrench: torques, forces", "N m, N")}
    parameters = {"time_constant": Param((), "time constant of the lag", "s")}
    update = lagged_wrench

    @classmethod
    def initial(cls, table, context, values):
        v = context.vehicle
        return {"wrench": [0.0, 0.0, 0.0, 0.0, 0.0, -v.mass * v.gravity]}
