"""Controllers whose command comes from outside the loop: a learning agent's policy.

A sampled-data loop (:mod:`fwmav.closed_loop.sampled`) reads the outputs of a controller
written in plain Python from ``p[P_EXTERNAL:]``, where it is written once per sample. The
two classes here are such controllers with no law of their own: whoever drives the loop
writes their command there, sample by sample. :mod:`fwmav.envs` does so with the action of
a gymnasium agent. Run by :func:`fwmav.simulate`, they hold their ``command`` (the table's),
an open loop.

A scenario names them by reference::

    [attitude]
    controller = "fwmav.controllers.external:ExternalAttitude"
    command = [0.0, 0.0, 0.0]       # N m, held until the first sample is written

    [position]
    controller = "fwmav.controllers.external:ExternalPosition"
    command = [0.0, 0.0, -0.1221]   # N, body frame

They run in sampled-data scenarios only (``[control] sample_rate``), as every controller in
plain Python. The six commands are the inputs the actuators receive: torques, then forces,
or whatever the plant takes in their place (the wing kinematics of the flapping plant with
``[plant] commands = "kinematics"``, :mod:`fwmav.vehicle.flapping.plant`).
"""
import math

from pydantic import Field

from ..components import AttitudeController, Param, PositionController
from ..schema import Table
from ..schema.base import Vector


class Command(Table):
    """``[attitude]`` or ``[position]`` of an external controller (besides ``controller``)."""
    command: Vector = Field(0.0, description="the command held until one is written from "
                                             "outside: N m (attitude) or N (position, body "
                                             "frame), or what the plant takes instead")


_NONE = (math.nan, math.nan, math.nan)


def hold(t, y, trig, ref, command):
    """The command written from outside (here: the one held), no disturbance estimate."""
    return (command[0], command[1], command[2]), _NONE


class ExternalAttitude(AttitudeController):
    """The torques (the first three commands) written from outside the loop."""
    name = "external"
    Table = Command
    parameters = {"command": Param(3, "the command held until one is written", "N m")}
    update = staticmethod(hold)


class ExternalPosition(PositionController):
    """The forces (the last three commands) written from outside the loop."""
    name = "external"
    Table = Command
    parameters = {"command": Param(3, "the command held until one is written", "N")}
    update = staticmethod(hold)


#: How a scenario names them.
ATTITUDE = "fwmav.controllers.external:ExternalAttitude"
POSITION = "fwmav.controllers.external:ExternalPosition"
